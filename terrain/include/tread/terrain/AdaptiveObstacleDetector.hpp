#pragma once
/// @file AdaptiveObstacleDetector.hpp
/// The terrain-adaptive obstacle detection (the paper, Sec. V): the basic detector's stepHeight / incline
/// grid and ground planes, with the thresholds of the terrain class the terrain-class map holds at each cell
/// (Table I).

#include <optional>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "tread/terrain/BasicObstacleDetector.hpp"
#include "tread/terrain/TerrainClass.hpp"
#include "tread/terrain/TerrainClassMap.hpp"

namespace tread {

class AdaptiveObstacleDetector {
 public:
  /// @throw std::invalid_argument for parameters outside their ranges.
  explicit AdaptiveObstacleDetector(const TerrainParams& params = {},
                                    const TerrainThresholds& thresholds = {});

  /// The basic detector's per-scan fast path (organize, measures, grid update).
  void process(std::span<const DatasetPoint> points, const std::optional<Attitude>& attitude,
               const Eigen::Isometry3f& levelled_to_grid = Eigen::Isometry3f::Identity()) {
    basic_.process(points, attitude, levelled_to_grid);
  }
  /// Per input point of the last scan: pointObstacleRule() under the thresholds of the terrain class at the
  /// point (map in the same grid frame; a cell the map has not classified takes thresholds.unknown).
  /// @param classes optional: receives each point's terrain class (kNoTerrainClass where none).
  /// @param scores optional: receives each point's margin (pointObstacleRule): negative exactly where it is an
  ///   obstacle (NaN where unknown).
  void pointObstacles(const Eigen::Isometry3f& levelled_to_grid, const TerrainClassMap& map,
                      std::vector<PointObstacle>& out, std::vector<uint8_t>* classes = nullptr,
                      std::vector<float>* scores = nullptr) const;

  const BasicObstacleDetector& basic() const { return basic_; }
  const TerrainThresholds& thresholds() const { return thresholds_; }

 private:
  BasicObstacleDetector basic_;
  TerrainThresholds thresholds_;
};

}  // namespace tread
