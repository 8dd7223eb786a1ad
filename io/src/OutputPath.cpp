#include "tread/io/OutputPath.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "tread/core/AsciiCase.hpp"
#include "tread/core/InputFile.hpp"
#include "tread/io/Bag.hpp"
#include "tread/io/StagedFolder.hpp"

namespace tread {

namespace fs = std::filesystem;

namespace {

/// A file's identity: the same file under any name (link, hard link, "a/../b") has the same one.
struct FileId {
  dev_t dev = 0;
  ino_t ino = 0;
  bool operator==(const FileId&) const = default;
};

/// stat (links followed). @return false when the path cannot be examined; errno says why.
bool identify(const std::string& path, FileId& id, mode_t* mode = nullptr) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return false;
  id = {st.st_dev, st.st_ino};
  if (mode) *mode = st.st_mode;
  return true;
}

/// One file an input names, with the input it belongs to (for messages).
struct InputFileId {
  FileId id;
  std::string path;         ///< the file (the input itself or a file below it)
  std::string option;       ///< the input's option
  std::string input;        ///< the input's path
  bool bag_folder = false;  ///< the input is a bag folder (InputKind::FileOrBag naming a folder)
  bool folder = false;      ///< the input is a folder (a bag, a dataset, a truth folder, a store)
};

/// Makes an empty file in `folder` and removes it. An unnamed one (O_TMPFILE) first, which a run killed at
/// any moment cannot leave behind; a file system without those gets a named one, removed at once.
/// @return BadInput naming the output option and the folder when no file can be made there.
Status probeCreate(const std::string& name, const fs::path& folder) {
  int fd = ::open(folder.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0600);
  int err = errno;
  if (fd >= 0) {
    ::close(fd);
    return Status::ok();
  }
  std::string probe = (folder / ".tread-probe-XXXXXX").string();
  if (err == EOPNOTSUPP || err == EISDIR || err == EINVAL) {
    fd = ::mkstemp(probe.data());
    err = errno;
  }
  if (fd < 0)
    return Status::badInput(name + ": cannot create a file in folder " + folder.string() + " (" +
                            std::strerror(err) + ")");
  ::close(fd);
  ::unlink(probe.c_str());
  return Status::ok();
}

}  // namespace

PathCheck& PathCheck::input(std::string option, std::string path, InputKind kind) {
  inputs_.push_back({std::move(option), std::move(path), static_cast<int>(kind), false, ""});
  return *this;
}

PathCheck& PathCheck::impliedInput(std::string what, std::string path) {
  inputs_.push_back({std::move(what), std::move(path), static_cast<int>(InputKind::File), true, ""});
  return *this;
}

PathCheck& PathCheck::output(std::string option, std::string path, OutputKind kind, std::string if_exists) {
  outputs_.push_back(
      {std::move(option), std::move(path), static_cast<int>(kind), false, std::move(if_exists)});
  return *this;
}

PathCheck& PathCheck::extension(std::string option, std::string path, std::string extension,
                                std::string format) {
  extensions_.push_back({std::move(option), std::move(path), std::move(extension), std::move(format)});
  return *this;
}

Status PathCheck::checkExtensions() const {
  for (const Extension& e : extensions_) {
    if (e.path.empty()) continue;
    const std::string name = asciiLowerCase(std::filesystem::path(e.path).filename().string());
    if (name.size() <= e.extension.size() || !name.ends_with(asciiLowerCase(e.extension)))
      return Status::badInput(e.option + " " + e.path + ": writes " + e.format +
                              ", so its name must end in " + e.extension);
  }
  return Status::ok();
}

Status PathCheck::check() const {
  // 1. Each input is what its option expects. An absent input is left to its loader, whose message knows
  // what the file is for ("no such bag").
  for (const Entry& in : inputs_) {
    if (in.path.empty() || in.implied) continue;
    const auto kind = static_cast<InputKind>(in.kind);
    struct stat st {};
    if (::stat(in.path.c_str(), &st) != 0) {
      if (errno == ENOENT) continue;
      return checkInputFile(in.path).withContext(in.option);
    }
    const bool dir = S_ISDIR(st.st_mode);
    if (kind == InputKind::Folder && !dir)
      return Status::badInput(in.option + " " + in.path + ": is " +
                              (S_ISREG(st.st_mode) ? std::string("a file") : fileTypeText(st.st_mode)) +
                              ", not a folder");
    if (kind == InputKind::File && dir)
      return Status::badInput(in.option + " " + in.path + ": is a folder, not a file");
    if (!dir && !S_ISREG(st.st_mode))
      return Status::badInput(in.option + " " + in.path + ": is " + fileTypeText(st.st_mode) +
                              ", not a regular file");
  }
  if (outputs_.empty()) return checkExtensions();

  // 2. Every file the inputs name, by identity; folders with every file below them.
  std::vector<InputFileId> files;
  for (const Entry& in : inputs_) {
    if (in.path.empty()) continue;
    FileId id;
    mode_t mode = 0;
    if (!identify(in.path, id, &mode)) continue;
    const bool bag_or_file = static_cast<InputKind>(in.kind) == InputKind::FileOrBag;
    files.push_back({id, in.path, in.option, in.path, bag_or_file && S_ISDIR(mode), S_ISDIR(mode)});
    std::string folder = S_ISDIR(mode) ? in.path : std::string();
    // A bag named by one of its storage files (`--bag B/B_0.db3`) is still the bag folder B: metadata.yaml
    // and the truth beside the file are as much the input as the file. Messages name the input as given.
    std::error_code ec;
    if (bag_or_file && !S_ISDIR(mode)) {
      const fs::path bag = bagPathOf(in.path);  // the bag folder of a storage file, links resolved
      FileId bid;
      if (fs::is_directory(bag, ec) && identify(bag.string(), bid)) {
        files.push_back({bid, bag.string(), in.option, in.path, true, true});
        folder = bag.string();
      }
    }
    if (folder.empty()) continue;
    for (auto it = fs::recursive_directory_iterator(folder, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      FileId fid;
      if (identify(it->path().string(), fid)) files.push_back({fid, it->path().string(), in.option, in.path});
    }
  }

  for (size_t k = 0; k < outputs_.size(); ++k) {
    const Entry& out = outputs_[k];
    if (out.path.empty()) continue;
    const auto kind = static_cast<OutputKind>(out.kind);
    const std::string name = out.option + " " + out.path;
    FileId id;
    mode_t mode = 0;
    const bool exists = identify(out.path, id, &mode);
    if (!exists && errno != ENOENT) {
      const Status s = checkInputFile(out.path);
      return Status::badInput(out.option + " " +
                              (s.isOk() ? out.path + ": cannot be examined" : s.message()));
    }
    if (exists) {
      // The atomic rename would swap a device node, FIFO or socket for a regular file (and cannot replace
      // a folder): said first, as it holds whatever else the path is.
      if (kind == OutputKind::File && !S_ISREG(mode))
        return Status::badInput(name + ": exists and is " + fileTypeText(mode) +
                                ", not a regular file (give a new path)");
      for (const InputFileId& f : files)
        if (f.id == id) {
          if (f.path == f.input)
            return Status::badInput(name + ": is the input " + f.option + " " + f.input +
                                    " (give a new path)");
          return Status::badInput(name + ": is " + f.path + " inside the input " + f.option + " " + f.input +
                                  " (give a new path)");
        }
      // Not an input, but there although it is to be made new: refused before any work (StagedFolder would
      // refuse a folder too, but only once the run is over).
      if (kind != OutputKind::File)
        return Status::badInput(name + ": already exists; refusing to overwrite it (" +
                                (out.if_exists.empty() ? std::string("give a new path") : out.if_exists) +
                                ")");
    }
    // 3. Not inside an input folder: a bag written into the input bag, a file among its storage files, a
    // "frame" among a dataset's frames, a file in a truth folder or a boundary store. A reader of the folder
    // takes every file below it for its own.
    std::error_code ec;
    const fs::path absolute = fs::absolute(out.path, ec).lexically_normal();
    for (fs::path up = absolute.parent_path(); !up.empty(); up = up.parent_path()) {
      FileId uid;
      if (identify(up.string(), uid))
        for (const InputFileId& f : files)
          if (f.folder && f.id == uid)
            return Status::badInput(name + ": is inside the input " +
                                    (f.bag_folder ? std::string("bag folder ") : std::string("folder ")) +
                                    f.option + " " + f.input + " (write it elsewhere)");
      // A new bag inside any bag folder (one with a metadata.yaml) nests one bag in another, input or not
      // (`simulate --out B/sub`).
      std::error_code mec;
      if (kind == OutputKind::NewFolder && fs::exists(fs::symlink_status(up / "metadata.yaml", mec)))
        return Status::badInput(name + ": is inside the bag folder " + up.string() + " (write it elsewhere)");
      if (up == up.parent_path()) break;
    }
    // 4. Not another output of the same run.
    const std::string canonical = fs::weakly_canonical(absolute, ec).string();
    for (size_t j = 0; j < k; ++j) {
      const Entry& other = outputs_[j];
      if (other.path.empty()) continue;
      FileId oid;
      const bool same_file = exists && identify(other.path, oid) && oid == id;
      std::error_code oec;
      const bool same_path =
          fs::weakly_canonical(fs::absolute(other.path, oec).lexically_normal(), oec).string() == canonical;
      if (same_file || same_path)
        return Status::badInput(name + ": is also " + other.option + " " + other.path +
                                " (each output needs its own path)");
    }
    // 5. A folder to go into, writable. A new folder "OUT/" is OUT, which goes into OUT's parent (a file's
    // path ending in "/" names no file, and its writer refuses it).
    const fs::path named =
        kind == OutputKind::NewFolder ? withoutTrailingSeparator(out.path) : fs::path(out.path);
    fs::path parent = named.parent_path();
    if (parent.empty()) parent = ".";
    struct stat pst {};
    if (::stat(parent.c_str(), &pst) != 0)
      return Status::badInput(name + ": folder " + parent.string() + " does not exist");
    if (!S_ISDIR(pst.st_mode)) return Status::badInput(name + ": " + parent.string() + " is not a folder");
    if (::access(parent.c_str(), W_OK | X_OK) != 0)
      return Status::badInput(name + ": folder " + parent.string() + " is not writable (" +
                              std::strerror(errno) + ")");
    // access() answers from the permission bits, which root passes and a file system that makes no files
    // (/proc, /sys) does not keep: make and remove an empty file there, as the output's writer will.
    if (Status s = probeCreate(name, parent); !s) return s;
  }
  // 6. Each output that has one format is named for it (last: an output that is an input says that first).
  return checkExtensions();
}

}  // namespace tread
