#include "tread/io/StagedFolder.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>

namespace tread {

namespace fs = std::filesystem;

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
  fs::path target = fs::absolute(path, ec);
  while (!target.has_filename() && target.has_parent_path() && target != target.parent_path())
    target = target.parent_path();  // "out/bag/" -> "out/bag"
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
    const std::string why = f->staging_ + ": cannot create temporary folder: " + ec.message();
    // A read-only or full file system is the user's to fix, not an internal error.
    const int err = ec.value();
    f->committed_ = true;  // nothing to remove
    return err == EACCES || err == EPERM || err == EROFS || err == ENOSPC || err == EDQUOT
               ? Status::badInput(why)
               : Status::ioError(why);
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
