#pragma once
/// @file BoundaryStore.hpp
/// The boundary store: one folder per robot / sensor / terrain combination, each holding complete versioned
/// subfolders and a `current` pointer (doc/svdd.md, "Boundary store").
///
///     STORE/<robot>/<sensor>/<terrain>/v000001/   boundary.yaml, moving.svm, single_scan.svm
///     STORE/<robot>/<sensor>/<terrain>/v000002/
///     STORE/<robot>/<sensor>/<terrain>/current -> v000002
///
/// A version is written in a staging folder beside the versions, every file and the folder are fsynced, the
/// staging folder is renamed to the next free version number (rename(2) refuses a non-empty target, so two
/// writers never share a number), and `current` is swapped by renaming a fresh symlink over it (atomic), then
/// the combination folder is fsynced; folders a first publish creates are synced into their parents too. A
/// kill at any moment leaves the previous `current` whole; of two concurrent writers the later swap wins,
/// whole.

#include <functional>
#include <string>
#include <vector>

#include "tread/core/Status.hpp"

namespace tread {

/// Which boundary: the robot YAML's `name`, the sensor description's `id` and the terrain name.
struct BoundaryKey {
  std::string robot;
  std::string sensor;
  std::string terrain;

  /// "robot/sensor/terrain".
  std::string str() const;
  bool operator==(const BoundaryKey&) const = default;
};

/// Checks that a key part can name a folder: 1-64 characters of [A-Za-z0-9._-], not starting with '.'.
/// @param what "robot", "sensor" or "terrain", for the message. @return BadInput naming the part.
Status checkBoundaryKeyPart(const std::string& part, const std::string& what);
/// checkBoundaryKeyPart of the robot, sensor and terrain parts. @return the first BadInput.
Status checkBoundaryKey(const BoundaryKey& key);

/// One stored version of a combination.
struct BoundaryVersion {
  std::string name;  ///< "v000003"
  std::string dir;   ///< its folder
  bool current = false;
};

/// A store folder. Cheap to copy (it holds only the root path).
class BoundaryStore {
 public:
  /// Writes every file of a new version into the folder it is given.
  using FileWriter = std::function<Status(const std::string& staging_dir)>;

  /// Opens a store. @param create make the folder if it is absent.
  /// @return BadInput when the path is a file or another non-folder; NotFound when absent and !create.
  static Expected<BoundaryStore> open(const std::string& root, bool create);

  /// Writes a new version of `key` and makes it current.
  /// @return the new version's folder; BadInput for a bad key; what `write` returns (nothing is published);
  ///   IoError naming the path when the disk refuses. Stale staging folders of dead writers are removed.
  Expected<std::string> publish(const BoundaryKey& key, const FileWriter& write) const;
  /// The folder of the current version. @return NotFound naming the combination when there is none.
  Expected<std::string> currentDir(const BoundaryKey& key) const;
  /// Combinations that have a `current` entry, sorted; a damaged one too (currentDir says what is wrong).
  std::vector<BoundaryKey> list() const;
  /// Every complete version of a combination, oldest first.
  std::vector<BoundaryVersion> versions(const BoundaryKey& key) const;
  /// Removes a whole combination (renamed aside first, so a reader never sees half of it).
  /// @return NotFound when it does not exist.
  [[nodiscard]] Status remove(const BoundaryKey& key) const;

  const std::string& root() const { return root_; }
  /// The combination's folder (whether or not it exists).
  std::string combinationDir(const BoundaryKey& key) const;

 private:
  explicit BoundaryStore(std::string root) : root_(std::move(root)) {}
  std::string root_;
};

}  // namespace tread
