#pragma once
/// @file BasicObstacleDetector.hpp
/// The per-scan fast path of the basic obstacle detection (the terrain-adaptive obstacle detection paper,
/// Sec. III): organize the scan, compute stepHeight and incline, update the rolling obstacle grid.

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "tread/core/Attitude.hpp"
#include "tread/io/PointDatasets.hpp"
#include "tread/terrain/GeometricMeasures.hpp"
#include "tread/terrain/OrganizedScan.hpp"
#include "tread/terrain/ScanOrganizer.hpp"
#include "tread/terrain/StepObstacleGrid.hpp"
#include "tread/terrain/TerrainParams.hpp"

namespace tread {

/// What the detector says about one input point.
enum class PointObstacle : int8_t {
  Unknown = -1,  ///< no measure: invalid point, no ring, or its cell fell outside the grid
  Free = 0,
  Obstacle = 1  ///< its grid cell is an obstacle
};

/// Organizer, measures and grid in one; holds the buffers of the last scan, so a scan allocates nothing once
/// warm.
class BasicObstacleDetector {
 public:
  /// @throw std::invalid_argument for parameters outside their ranges (the organizer, measures and grid).
  explicit BasicObstacleDetector(const TerrainParams& params = {});

  /// Processes one turn.
  /// @param points the scan in the sensor frame (in firing order for RingSource::FiringOrder).
  /// @param attitude the robot's roll and pitch (std::nullopt: level).
  /// @param levelled_to_grid the levelled sensor frame in the grid frame (yaw, translation); the grid is
  ///   first centred on its translation.
  void process(std::span<const DatasetPoint> points, const std::optional<Attitude>& attitude,
               const Eigen::Isometry3f& levelled_to_grid = Eigen::Isometry3f::Identity());

  /// Per input point of the last scan: the obstacle state of its grid cell (a point that lost its cell to
  /// another takes that cell's). @param levelled_to_grid the pose given to process().
  void pointObstacles(const Eigen::Isometry3f& levelled_to_grid, std::vector<PointObstacle>& out) const;

  const OrganizedScan& scan() const { return scan_; }
  const TerrainMeasures& measures() const { return measures_; }
  const StepObstacleGrid& grid() const { return grid_; }
  /// Points of the last scan that fell outside the grid window.
  size_t outsideGrid() const { return outside_; }

 private:
  ScanOrganizer organizer_;
  GeometricMeasures measures_fn_;
  StepObstacleGrid grid_;
  OrganizedScan scan_;
  TerrainMeasures measures_;
  size_t outside_ = 0;
};

}  // namespace tread
