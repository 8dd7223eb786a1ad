#include "tread/io/AtomicFile.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "tread/core/InputFile.hpp"

namespace tread {

namespace {

namespace fs = std::filesystem;

/// Errors that are the user's to fix (a full disk, a file-size limit, a read-only or missing folder): exit 2
/// with the message, not an internal error.
bool userFixable(int err) {
  return err == ENOSPC || err == EFBIG || err == EDQUOT || err == EROFS || err == EACCES || err == EPERM ||
         err == ENOENT || err == ENOTDIR || err == EISDIR || err == ENAMETOOLONG || err == ELOOP;
}

/// Removes the named temporaries of `target` left by writers that were killed (their process is gone), so
/// that killed runs do not pile up beside the output. Names: ".<file>.tmp<pid>_<random>".
void removeStaleTemporaries(const fs::path& dir, const std::string& file) {
  const std::string prefix = "." + file + ".tmp";
  std::error_code ec;
  for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    const size_t underscore = rest.find('_');
    if (underscore == 0 || underscore == std::string::npos ||
        rest.find_first_not_of("0123456789") != underscore)
      continue;
    const long pid = std::strtol(rest.substr(0, underscore).c_str(), nullptr, 10);
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      std::error_code rm;
      fs::remove(it->path(), rm);
    }
  }
}

}  // namespace

Status fileSystemError(const std::string& message, int err) {
  const std::string m = message + ": " + std::strerror(err);
  return userFixable(err) ? Status::badInput(m) : Status::ioError(m);
}

AtomicFileWriter::~AtomicFileWriter() {
  abandon();
}

AtomicFileWriter::AtomicFileWriter(AtomicFileWriter&& other) noexcept {
  *this = std::move(other);
}

AtomicFileWriter& AtomicFileWriter::operator=(AtomicFileWriter&& other) noexcept {
  if (this != &other) {
    abandon();  // a writer still open here is dropped, as its destructor would
    path_ = std::move(other.path_);
    tmp_ = std::move(other.tmp_);
    file_ = other.file_;
    anonymous_ = other.anonymous_;
    write_errno_ = other.write_errno_;
    other.file_ = nullptr;
  }
  return *this;
}

void AtomicFileWriter::abandon() {
  if (!file_) return;
  std::fclose(file_);
  file_ = nullptr;
  std::error_code ec;
  if (!anonymous_) fs::remove(tmp_, ec);
}

Expected<AtomicFileWriter> AtomicFileWriter::create(const std::string& path) {
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::exists(dir, ec)) return Status::badInput(path + ": folder " + dir.string() + " does not exist");
  if (!fs::is_directory(dir, ec)) return Status::badInput(path + ": " + dir.string() + " is not a folder");
  // The rename would swap a device node, a FIFO or a socket (or fail on a folder) for a regular file.
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    return Status::badInput(path + ": exists and is not a regular file (give a new path)");
  removeStaleTemporaries(dir, target.filename().string());
  std::random_device rd;
  AtomicFileWriter w;
  w.path_ = path;
  // Appended, not a chain of operator+ from a literal: g++ 12 warns falsely on that (-Wrestrict).
  std::string name = ".";
  name.append(target.filename().string()).append(".tmp").append(std::to_string(getpid()));
  name.append("_").append(std::to_string(rd()));
  w.tmp_ = (dir / name).string();
  // An anonymous file (O_TMPFILE) has no name until commit(): a writer killed by SIGKILL or SIGXFSZ leaves
  // nothing behind. It is linked by /proc/self/fd, so without /proc the named temporary is used.
  int fd = -1;
  if (::access("/proc/self/fd", X_OK) == 0) fd = ::open(dir.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0644);
  w.anonymous_ = fd >= 0;
  if (fd < 0) fd = ::open(w.tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return fileSystemError(path + ": cannot create a file in " + dir.string(), errno);
  w.file_ = ::fdopen(fd, "wb");
  if (!w.file_) {
    ::close(fd);
    if (!w.anonymous_) fs::remove(w.tmp_, ec);
    return Status::ioError(path + ": cannot open temporary file");
  }
  return w;
}

bool AtomicFileWriter::write(const void* data, size_t size) {
  if (!file_) return false;
  if (std::fwrite(data, 1, size, file_) == size) return true;
  if (write_errno_ == 0) write_errno_ = errno;
  return false;
}

Status AtomicFileWriter::commit() {
  if (!file_) return Status::ioError(path_ + ": not open for writing");
  // ferror: an earlier short write must not be renamed into place as a whole file.
  const bool ok = std::fflush(file_) == 0 && std::ferror(file_) == 0 && ::fsync(fileno(file_)) == 0;
  const int why = write_errno_ != 0 ? write_errno_ : errno;
  std::error_code ec;
  bool named = !anonymous_;
  if (ok && anonymous_) {
    // Give the anonymous file its temporary name; the rename below then replaces the target atomically.
    const std::string proc = "/proc/self/fd/" + std::to_string(fileno(file_));
    named = ::linkat(AT_FDCWD, proc.c_str(), AT_FDCWD, tmp_.c_str(), AT_SYMLINK_FOLLOW) == 0;
    if (!named) {
      const int err = errno;
      std::fclose(file_);
      file_ = nullptr;
      return fileSystemError(path_ + ": cannot link the written file", err);
    }
  }
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok || !closed) {
    if (named) fs::remove(tmp_, ec);
    return fileSystemError(path_ + ": write failed", ok ? errno : why);
  }
  fs::rename(tmp_, path_, ec);
  if (ec) {
    const std::string msg = ec.message();
    const int err = ec.value();
    fs::remove(tmp_, ec);
    return userFixable(err) || err == EBUSY ? Status::badInput(path_ + ": cannot rename into place: " + msg)
                                            : Status::ioError(path_ + ": cannot rename into place: " + msg);
  }
  return Status::ok();
}

Status writeFileAtomic(const std::string& path, std::span<const uint8_t> bytes) {
  auto w = AtomicFileWriter::create(path);
  if (!w) return w.status();
  if (!w->write(bytes.data(), bytes.size())) {
    const Status failed = w->commit();  // reports the error and removes the temporary
    return failed ? Status::ioError(path + ": write failed") : failed;
  }
  return w->commit();
}

Status writeFileAtomic(const std::string& path, const std::string& text) {
  return writeFileAtomic(
      path, std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

Status syncPath(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return Status::ioError(path + ": cannot open to sync: " + std::strerror(errno));
  const bool synced = ::fsync(fd) == 0;
  const int sync_errno = errno;
  ::close(fd);
  if (!synced) return Status::ioError(path + ": cannot sync: " + std::strerror(sync_errno));
  return Status::ok();
}

Expected<std::string> readFile(const std::string& path, uint64_t max_bytes) {
  // One rule for every input (core/InputFile): a folder, FIFO, device or link loop is BadInput by name.
  return readInputFile(path, max_bytes);
}

}  // namespace tread
