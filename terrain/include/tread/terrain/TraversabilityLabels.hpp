#pragma once
/// @file TraversabilityLabels.hpp
/// Safe / risky / obstacle labels derived from semantic point classes and the geometry (doc/terrain3d.md,
/// "Derived labels"). No shared data set carries the geometric and visual paper's three labels; this rule
/// derives them from SemanticKITTI's classes, and the kerb band between road and sidewalk with them.

#include <cstdint>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "tread/core/Labels.hpp"
#include "tread/core/Status.hpp"
#include "tread/io/PointDatasets.hpp"

namespace tread {

/// The rule. Class ids are the lower 16 bits of a label. Defaults: data/label_maps/semantickitti.yaml's
/// ground and ignored classes (every other class is an obstacle) and its road / sidewalk classes.
struct TraversabilityLabelRule {
  std::vector<int> ground{40, 44, 48, 60, 72};  ///< road, parking, sidewalk, lane-marking, terrain
  std::vector<int> ignored{0, 1, 49};           ///< unlabeled, outlier, other-ground: no label
  std::vector<int> road_side{40, 44, 60};       ///< one side of the kerb band: road, parking, lane-marking
  std::vector<int> sidewalk_side{48};           ///< the other side: sidewalk
  double obstacle_band = 0.5;       ///< ground this close (horizontally) to an obstacle point is risky [m]
  double obstacle_clearance = 2.0;  ///< ... when that point is at most this far above the ground point [m]
  double kerb_band = 0.25;          ///< a road-side point this close to a sidewalk point, and back [m]
  double slope_limit = 15.0 * std::numbers::pi / 180.0;  ///< ground on a steeper cell is risky [rad]
  double slope_cell = 0.2;                               ///< cell of that slope (PCA of its ground points) [m]
  double min_normal_spread = 0.01;  ///< a cell's ground points thinner than this across give no slope [m]
};

/// The derived labels of one frame.
struct TraversabilityLabels {
  std::vector<TraversabilityLevel> level;  ///< per point; Unknown for ignored classes and invalid points
  std::vector<uint8_t> kerb_band;          ///< per point: 1 inside the kerb band
  int64_t safe = 0, risky = 0, obstacle = 0, unknown = 0;
  int64_t risky_near_obstacle = 0, risky_kerb = 0, risky_slope = 0;  ///< why (a point may have several)
};

/// Derives the labels: obstacle = every class that is neither ground nor ignored; risky = ground within
/// `obstacle_band` of an obstacle point (not higher than `obstacle_clearance` above it), or in the kerb band,
/// or on a cell whose ground points slope beyond `slope_limit`; safe = the rest of the ground.
/// @param points sensor frame. @param sensor_to_grid the sensor pose in a z-up frame. @param labels one per
///   point. @param file names the label file in messages.
/// @return BadInput naming the file for a label count that is not the point count, or a rule whose bands are
///   not positive and finite.
Expected<TraversabilityLabels> deriveTraversabilityLabels(std::span<const DatasetPoint> points,
                                                          const Eigen::Isometry3d& sensor_to_grid,
                                                          std::span<const int32_t> labels,
                                                          const TraversabilityLabelRule& rule,
                                                          const std::string& file);

}  // namespace tread
