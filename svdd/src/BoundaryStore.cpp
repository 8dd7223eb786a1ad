#include "tread/svdd/BoundaryStore.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <vector>

#include "tread/io/AtomicFile.hpp"

namespace tread {

namespace fs = std::filesystem;

namespace {

constexpr const char* kCurrent = "current";
constexpr const char* kStagingPrefix = ".staging-";
constexpr const char* kPointerPrefix = ".current-";
constexpr const char* kRemovedPrefix = ".removed-";
constexpr int kMaxKeyLength = 64;

std::string versionName(int n) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "v%06d", n);
  return buf;
}

/// The number of "v000123" (six digits at least: v1000000 follows v999999), or -1 for anything else.
int versionNumber(const std::string& name) {
  if (name.size() < 7 || name.size() > 10 || name[0] != 'v') return -1;
  if (!std::all_of(name.begin() + 1, name.end(), [](char c) { return c >= '0' && c <= '9'; })) return -1;
  return std::stoi(name.substr(1));
}

/// Staging folders (".staging-<pid>-<random>") and pointer symlinks not yet renamed (".current-<pid>-...")
/// whose writer is gone are garbage of a killed run.
bool isStaleTemporary(const std::string& name) {
  std::string rest;
  for (const char* prefix : {kStagingPrefix, kPointerPrefix})
    if (name.rfind(prefix, 0) == 0) rest = name.substr(std::string(prefix).size());
  if (rest.empty()) return false;
  const size_t dash = rest.find('-');
  if (dash == std::string::npos || dash == 0) return false;
  const long pid = std::strtol(rest.substr(0, dash).c_str(), nullptr, 10);
  if (pid <= 0) return false;
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

void removeStaleTemporaries(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (isStaleTemporary(name)) fs::remove_all(e.path(), ec);
  }
}

int highestVersion(const fs::path& dir) {
  int best = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    best = std::max(best, versionNumber(e.path().filename()));
  return best;
}

Status syncFolderTree(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file())
      if (Status s = syncPath(e.path().string()); !s) return s;
  if (ec) return Status::ioError(dir.string() + ": cannot list: " + ec.message());
  return syncPath(dir.string());
}

/// Renames the staging folder to the next free version number. rename(2) onto a non-empty folder fails
/// (EEXIST / ENOTEMPTY), so a concurrent writer that took the number first makes us try the next one.
Expected<fs::path> claimVersion(const fs::path& combo, const fs::path& staging) {
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const fs::path target = combo / versionName(highestVersion(combo) + 1);
    if (::rename(staging.c_str(), target.c_str()) == 0) return target;
    if (errno != EEXIST && errno != ENOTEMPTY)
      return Status::ioError(target.string() +
                             ": cannot rename the staged version into place: " + std::strerror(errno));
  }
  return Status::ioError(combo.string() + ": no free version number after 1000 attempts");
}

/// Points `current` at `version`: a new symlink renamed over the old one (rename(2) is atomic).
Status swapCurrent(const fs::path& combo, const std::string& version) {
  std::random_device rd;
  const fs::path tmp = combo / (kPointerPrefix + std::to_string(::getpid()) + "-" + std::to_string(rd()));
  if (::symlink(version.c_str(), tmp.c_str()) != 0)
    return Status::ioError(tmp.string() + ": cannot create the pointer: " + std::strerror(errno));
  const fs::path current = combo / kCurrent;
  if (::rename(tmp.c_str(), current.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    return Status::ioError(current.string() + ": cannot swap the pointer: " + why);
  }
  return syncPath(combo.string());
}

}  // namespace

std::string BoundaryKey::str() const {
  return robot + "/" + sensor + "/" + terrain;
}

Status checkBoundaryKeyPart(const std::string& part, const std::string& what) {
  const bool chars_ok = std::all_of(part.begin(), part.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
           c == '_' || c == '-';
  });
  if (part.empty() || static_cast<int>(part.size()) > kMaxKeyLength || !chars_ok || part[0] == '.')
    return Status::badInput(what + " key '" + part +
                            "' cannot name a boundary folder: use 1-64 of A-Z a-z 0-9 . _ - (not starting "
                            "with '.')");
  return Status::ok();
}

Status checkBoundaryKey(const BoundaryKey& key) {
  for (const auto& [part, what] :
       {std::pair{&key.robot, "robot"}, {&key.sensor, "sensor"}, {&key.terrain, "terrain"}})
    if (Status s = checkBoundaryKeyPart(*part, what); !s) return s;
  return Status::ok();
}

Expected<BoundaryStore> BoundaryStore::open(const std::string& root, bool create) {
  std::error_code ec;
  const fs::file_status st = fs::status(root, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st)) return Status::badInput(root + ": the boundary store is not a folder");
    return BoundaryStore(root);
  }
  if (!create) return Status::notFound(root + ": no such boundary store");
  fs::create_directories(root, ec);
  if (ec) return fileSystemError(root + ": cannot create the boundary store", ec.value());
  return BoundaryStore(root);
}

std::string BoundaryStore::combinationDir(const BoundaryKey& key) const {
  return (fs::path(root_) / key.robot / key.sensor / key.terrain).string();
}

Expected<std::string> BoundaryStore::publish(const BoundaryKey& key, const FileWriter& write) const {
  if (Status s = checkBoundaryKey(key); !s) return s;
  const fs::path combo = combinationDir(key);
  std::error_code ec;
  // The first boundary of a robot, sensor or terrain creates its folders: each new entry is synced into its
  // parent, or a power cut after a successful train could lose the whole combination, `current` with it.
  std::vector<fs::path> created;
  for (fs::path p = combo; !p.empty() && p != fs::path(root_) && !fs::exists(p, ec); p = p.parent_path())
    created.push_back(p);
  fs::create_directories(combo, ec);
  if (ec || !fs::is_directory(combo, ec))
    return Status::ioError(combo.string() + ": cannot create the combination folder");
  for (const fs::path& p : created)
    if (Status s = syncPath(p.parent_path().string()); !s) return s;
  removeStaleTemporaries(combo);
  std::random_device rd;
  const fs::path staging = combo / (kStagingPrefix + std::to_string(::getpid()) + "-" + std::to_string(rd()));
  fs::create_directory(staging, ec);
  if (ec) return Status::ioError(staging.string() + ": cannot create the staging folder: " + ec.message());
  Status written = write(staging.string());
  if (written) written = syncFolderTree(staging);
  if (!written) {
    fs::remove_all(staging, ec);
    return written;
  }
  auto version = claimVersion(combo, staging);
  if (!version) {
    fs::remove_all(staging, ec);
    return version.status();
  }
  if (Status s = syncPath(combo.string()); !s) return s;
  if (Status s = swapCurrent(combo, version->filename().string()); !s) return s;
  return version->string();
}

Expected<std::string> BoundaryStore::currentDir(const BoundaryKey& key) const {
  const fs::path current = fs::path(combinationDir(key)) / kCurrent;
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(current, ec);
  if (!fs::exists(st)) return Status::notFound("no boundary for " + key.str() + " in the store " + root_);
  const fs::path target = fs::is_symlink(st) ? fs::read_symlink(current, ec) : fs::path();
  if (!fs::is_symlink(st) || ec)
    return Status::badInput(
        current.string() +
        ": is not a link to a version folder (a damaged store: remove the combination with "
        "tread boundaries remove, or train it again)");
  if (versionNumber(target.string()) < 0)
    return Status::badInput(current.string() + ": points at '" + target.string() +
                            "', not a version folder of the store");
  return (fs::path(combinationDir(key)) / target).string();
}

std::vector<BoundaryKey> BoundaryStore::list() const {
  std::vector<BoundaryKey> keys;
  std::error_code ec;
  for (const auto& robot : fs::directory_iterator(root_, ec)) {
    if (!robot.is_directory()) continue;
    for (const auto& sensor : fs::directory_iterator(robot.path(), ec)) {
      if (!sensor.is_directory()) continue;
      for (const auto& terrain : fs::directory_iterator(sensor.path(), ec)) {
        BoundaryKey k{robot.path().filename().string(), sensor.path().filename().string(),
                      terrain.path().filename().string()};
        // Every combination with a `current` entry, a damaged one too: its users report it by name.
        if (terrain.is_directory() && k.terrain[0] != '.' &&
            fs::exists(fs::symlink_status(terrain.path() / kCurrent, ec)))
          keys.push_back(std::move(k));
      }
    }
  }
  std::sort(keys.begin(), keys.end(),
            [](const BoundaryKey& a, const BoundaryKey& b) { return a.str() < b.str(); });
  return keys;
}

std::vector<BoundaryVersion> BoundaryStore::versions(const BoundaryKey& key) const {
  std::vector<std::pair<int, BoundaryVersion>> found;
  auto current = currentDir(key);
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(combinationDir(key), ec)) {
    const std::string name = e.path().filename().string();
    const int n = versionNumber(name);
    if (n < 0 || !e.is_directory()) continue;
    found.push_back({n, {name, e.path().string(), current && fs::path(*current).filename() == name}});
  }
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<BoundaryVersion> out;
  for (auto& [n, v] : found) out.push_back(std::move(v));
  return out;
}

Status BoundaryStore::remove(const BoundaryKey& key) const {
  if (Status s = checkBoundaryKey(key); !s) return s;
  const fs::path combo = combinationDir(key);
  std::error_code ec;
  if (!fs::is_directory(combo, ec))
    return Status::notFound("no boundary for " + key.str() + " in the store " + root_);
  std::random_device rd;
  const fs::path aside = combo.parent_path() / (kRemovedPrefix + key.terrain + "-" + std::to_string(rd()));
  if (::rename(combo.c_str(), aside.c_str()) != 0)
    return Status::ioError(combo.string() + ": cannot remove: " + std::strerror(errno));
  fs::remove_all(aside, ec);
  if (ec)
    return Status::ioError(aside.string() + ": removed from the store, but cannot delete: " + ec.message());
  return syncPath(combo.parent_path().string());
}

}  // namespace tread
