#pragma once
/// @file TraversabilityTraining.hpp
/// Training sets for the safe / risky / obstacle forest and its sector-wise spatial cross-validation within
/// one labelled scan (doc/terrain3d.md, "Safe / risky / obstacle"): the terrain forest of each fold, and so
/// the terrain-class probabilities among the inputs, never saw the sector it scores.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "tread/core/Labels.hpp"
#include "tread/core/Status.hpp"
#include "tread/io/PointDatasets.hpp"
#include "tread/terrain/ClassConfusion.hpp"
#include "tread/terrain/TerrainTraining.hpp"
#include "tread/terrain/TraversabilityFeatures.hpp"
#include "tread/terrain/TraversabilityForest.hpp"
#include "tread/terrain/TraversabilityLabels.hpp"

namespace tread {

/// Counts per level: counts[truth][predicted] over Safe, Risky, Obstacle.
struct LevelConfusion : ClassConfusion<kTraversabilityLevelCount> {
  std::string text() const;
};

/// A training set: point-major rows and one level per row.
struct TraversabilityTrainingSet {
  int semantic_classes = 0;
  std::vector<float> rows;
  std::vector<TraversabilityLevel> labels;
  size_t size() const { return labels.size(); }
};

/// Appends the points that have features, a known level and take[i] != 0, and sets the set's semantic class
/// count from the features' columns. @throw std::invalid_argument when `levels` or `take` do not hold one entry
/// per point, or the set already holds rows of another width.
void appendTrainingPoints(const TraversabilityFeatures& features, std::span<const TraversabilityLevel> levels,
                          const std::vector<uint8_t>& take, TraversabilityTrainingSet& set);
/// Keeps a uniform random subset of `max_samples` rows when the set holds more (seeded, the same on every
/// platform); rows keep their order.
void subsampleTrainingSet(TraversabilityTrainingSet& set, size_t max_samples, uint64_t seed);

/// One labelled scan.
struct LabelledScan {
  std::span<const DatasetPoint> points;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< sensor pose in the grid (odometry) frame
  double stamp_s = 0.0;
  std::span<const int32_t> labels;  ///< SemanticKITTI labels, one per point
  std::string label_file;          ///< for messages
};

struct TraversabilityCrossValidationParams {
  int sectors = 8;
  size_t max_training_points = 20000;  ///< per fold (subsampled, seeded): a sixth of a KITTI scan's points
  uint64_t seed = 1;
  ForestParams forest;                 ///< both forests' parameters
  ClassMapParams map;
  TraversabilityParams features;
  TraversabilityLabelRule rule;
};

struct TraversabilityCrossValidationResult {
  LevelConfusion confusion;  ///< per point with a derived level and features
  TraversabilityLabels truth;
  std::vector<TraversabilityLevel> predicted;  ///< per point of the scan (Unknown: no features)
  std::vector<LevelVotes> votes;               ///< per point of the scan (all 0: no features)
  int64_t labelled_without_features = 0;
  size_t train_points_min = 0;  ///< smallest training set over the folds (after subsampling)
};

/// Sector-wise spatial cross-validation of the level forest within one scan: sectors of the azimuth around
/// the scan's sensor position; fold k trains the terrain forest on the other sectors' labelled cell
/// features (none: no terrain map, uniform probabilities), runs the terrain map over the scan, computes the
/// level features with that map, trains the level forest on the other sectors' points and predicts sector
/// k's.
/// @return BadInput for fewer than two sectors, labels that do not fit, or a fold without two levels.
Expected<TraversabilityCrossValidationResult> traversabilitySectorCrossValidation(
    const LabelledScan& scan, std::span<const LabelledCellFeature> terrain_features,
    const TraversabilityCrossValidationParams& params = {});

}  // namespace tread
