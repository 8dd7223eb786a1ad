#include "tread/io/StagedFolder.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>

#include "tread/io/AtomicFile.hpp"

namespace tread {

namespace fs = std::filesystem;

fs::path withoutTrailingSeparator(fs::path path) {
  while (!path.has_filename() && path.has_parent_path() && path != path.parent_path())
    path = path.parent_path();
  return path;
}

void removeStaleStagingFolders(const std::string& parent, const std::string& name) {
  const std::string prefix = "." + name + ".partial-";
  std::error_code ec;
  for (auto it = fs::directory_iterator(parent, ec); !ec && it != fs::directory_iterator();
       it.increment(ec)) {
    const std::string entry = it->path().filename().string();
    if (entry.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string pid_text = entry.substr(prefix.size());
    if (pid_text.empty() || pid_text.find_first_not_of("0123456789") != std::string::npos) continue;
    const long pid = std::strtol(pid_text.c_str(), nullptr, 10);
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      std::error_code rm;
      fs::remove_all(it->path(), rm);
    }
  }
}

Expected<std::unique_ptr<StagedFolder>> StagedFolder::create(const std::string& path) {
  std::error_code ec;
  const fs::path target = withoutTrailingSeparator(fs::absolute(path, ec));
  if (fs::exists(fs::symlink_status(target, ec)))
    return Status::badInput(path + ": already exists; refusing to overwrite it");
  const fs::path parent = target.parent_path();
  if (!fs::is_directory(parent, ec)) return Status::notFound(path + ": parent folder does not exist");
  std::unique_ptr<StagedFolder> f(new StagedFolder());
  f->path_ = target.string();
  const std::string name = target.filename().string();
  f->staging_ = (parent / ("." + name + ".partial-" + std::to_string(::getpid()))).string();
  removeStaleStagingFolders(parent.string(), name);
  fs::remove_all(f->staging_, ec);
  if (!fs::create_directory(f->staging_, ec)) {
    f->committed_ = true;  // nothing to remove
    return fileSystemError(f->staging_ + ": cannot create temporary folder", ec.value());
  }
  return f;
}

StagedFolder::~StagedFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

Status StagedFolder::commit() {
  if (committed_) return Status::ok();
  std::error_code ec;
  if (fs::exists(fs::symlink_status(path_, ec)))
    return Status::badInput(path_ + ": appeared while it was being written; refusing to overwrite it");
  fs::rename(staging_, path_, ec);
  if (ec) return Status::ioError(path_ + ": cannot move the finished folder into place: " + ec.message());
  committed_ = true;
  return Status::ok();
}

}  // namespace tread
