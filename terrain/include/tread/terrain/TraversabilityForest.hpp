#pragma once
/// @file TraversabilityForest.hpp
/// The safe / risky / obstacle random forest of the geometric and visual paper (Sec. III-C): an OpenCV
/// cv::ml::RTrees classifier of a point's TraversabilityFeatures into the three levels, and its model file
/// (validated on load, the terrain forest's format with its own magic; doc/terrain3d.md).

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "tread/core/Labels.hpp"
#include "tread/core/Status.hpp"
#include "tread/terrain/TerrainForest.hpp"
#include "tread/terrain/TraversabilityFeatures.hpp"

namespace tread {

inline constexpr int kTraversabilityLevelCount = 3;  ///< safe, risky, obstacle
/// Votes of the trees per level (indexed by TraversabilityLevel).
using LevelVotes = std::array<int, kTraversabilityLevelCount>;

/// "safe", "risky", "obstacle", "unknown".
const char* traversabilityLevelName(TraversabilityLevel l);

/// The level with the most votes; a tie goes to the more severe level (obstacle over risky over safe).
TraversabilityLevel mostVotedLevel(const LevelVotes& votes);

class TraversabilityForest {
 public:
  TraversabilityForest();
  ~TraversabilityForest();
  TraversabilityForest(TraversabilityForest&&) noexcept;
  TraversabilityForest& operator=(TraversabilityForest&&) noexcept;

  /// Trains on point-major feature rows (the columns of traversabilityFeatureNames(semantic_classes)) with
  /// one level per row (Safe, Risky or Obstacle). Deterministic. Parameters as the terrain forest's (the
  /// defaults: 6 trees, no depth limit, 2 variables per split, 100 samples to split).
  /// @return BadInput for no rows, a row count that does not fit `labels`, an Unknown label, a non-finite
  ///   feature, fewer than two levels, or parameters out of range.
  static Expected<TraversabilityForest> train(std::span<const float> rows, int semantic_classes,
                                              std::span<const TraversabilityLevel> labels,
                                              const ForestParams& params = {});

  /// The level of every point: the level with the most votes (a tie goes to the more severe level);
  /// Unknown where the point has no features. @param votes optional, the votes per point.
  /// @return BadInput when the features have another column count than the forest.
  [[nodiscard]] Status predict(const TraversabilityFeatures& features, std::vector<TraversabilityLevel>& out,
                               std::vector<LevelVotes>* votes = nullptr) const;

  int trees() const;
  /// The camera channel's class count: the columns beyond the geometric and terrain ones.
  int semanticClasses() const;
  int columns() const;
  int depth() const;

  /// Writes the model file atomically. @return BadInput / IoError naming the path.
  Status save(const std::string& path) const;
  /// Reads and validates a model file. @return BadInput naming the file for a file that is not such a
  ///   model, another format version, a truncated or altered payload, features other than
  ///   traversabilityFeatureNames(k) for some k, or a model OpenCV cannot read; NotFound when absent.
  static Expected<TraversabilityForest> load(const std::string& path);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tread
