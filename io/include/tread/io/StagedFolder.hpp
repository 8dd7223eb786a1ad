#pragma once
/// @file StagedFolder.hpp
/// An output folder written in a hidden staging folder beside it (`.<name>.partial-<pid>`) and renamed into
/// place when complete: a reader sees the whole folder or nothing, and a run killed halfway leaves only a
/// staging folder that the next writer of the same name removes (its process is gone).

#include <filesystem>
#include <memory>
#include <string>

#include "tread/core/Status.hpp"

namespace tread {

/// `path` without the separators it ends in ("out/bag/" is the folder "out/bag"; "/" stays "/").
std::filesystem::path withoutTrailingSeparator(std::filesystem::path path);

/// Removes the staging folders `.<name>.partial-<pid>` in `parent` whose process is gone (a writer killed
/// halfway); those of running processes stay. StagedFolder::create calls it for its own name; a writer that
/// stages a second folder of its own (simulate's truth) calls it for that name.
void removeStaleStagingFolders(const std::string& parent, const std::string& name);

class StagedFolder {
 public:
  /// @param path the folder to create; it must not exist. @return BadInput when it exists or the file
  ///   system refuses (read-only, full); NotFound for a missing parent; IoError otherwise.
  static Expected<std::unique_ptr<StagedFolder>> create(const std::string& path);
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;
  /// Removes the staging folder unless committed.
  ~StagedFolder();

  /// The staging folder to write into.
  const std::string& dir() const { return staging_; }
  /// The final path.
  const std::string& path() const { return path_; }
  /// Renames the staging folder into place. @return BadInput when the path appeared meanwhile; IoError.
  [[nodiscard]] Status commit();
  bool committed() const { return committed_; }

 private:
  StagedFolder() = default;
  std::string path_, staging_;
  bool committed_ = false;
};

}  // namespace tread
