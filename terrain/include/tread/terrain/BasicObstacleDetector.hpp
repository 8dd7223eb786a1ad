#pragma once
/// @file BasicObstacleDetector.hpp
/// The per-scan fast path of the basic obstacle detection (the terrain-adaptive obstacle detection paper,
/// Sec. III): organize the scan, compute stepHeight and incline, update the rolling obstacle grid; and the
/// ground planes of the concentric zone model (ConcentricZoneGround), which decide each point with the grid.

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "tread/core/Attitude.hpp"
#include "tread/io/PointDatasets.hpp"
#include "tread/terrain/ConcentricZoneGround.hpp"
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
  Obstacle = 1  ///< pointObstacleRule() says so
};

/// One point's state and its margin: negative exactly where it is an obstacle, NaN where unknown.
struct PointDecision {
  PointObstacle state = PointObstacle::Unknown;
  float margin = 0.0f;
};

/// The per-point obstacle rule (doc/terrain3d.md, "Ground planes"). With T_s, T_i the thresholds (maxStepHeight,
/// maxIncline) and H the ground planes' thickness, a point of height h above its ground plane is an obstacle iff
///   h > max(H, T_s)                            (it is off the ground by the ground model, and the robot cannot
///                                               step onto it), or
///   its cell is a step obstacle and h > T_s    (the paper's grid rule, for the points above the step's foot),
///   or its cell is a step obstacle and h < -max(H, T_s)   (the bottom of a hole or a drop-off).
/// Without a plane (h NaN) the cell decides alone, as in the paper; without a cell (outside the window) the
/// plane decides alone. The margin is the smaller of the two rules' margins, each (limit - value) / limit.
/// @param height h [m]: NaN without a plane, +infinity in a tilted bin.
/// @param cell the point's grid cell, or nullptr (outside the window or never seen).
/// @param thickness H [m]; 0 when the ground planes are off (then h is NaN everywhere).
PointDecision pointObstacleRule(float height, const StepGridCell* cell, float max_step_height, float max_incline,
                                float thickness);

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

  /// Per input point of the last scan: pointObstacleRule() with the grid's thresholds (a point that lost its
  /// organized cell to another is placed by that cell's point). @param levelled_to_grid the pose given to
  /// process().
  void pointObstacles(const Eigen::Isometry3f& levelled_to_grid, std::vector<PointObstacle>& out) const;
  /// One input point's grid cell (nullopt: no organized cell, outside the window or never seen).
  std::optional<StepGridCell> cellOfPoint(size_t point, const Eigen::Isometry3f& levelled_to_grid) const;
  /// The grid cell at a grid-frame position (nullopt: outside the window or never seen).
  std::optional<StepGridCell> seenCellAt(const Eigen::Vector2d& xy) const;
  /// Per input point of the last scan: its height above its ground plane [m] (ConcentricZoneGround::fit; NaN
  /// everywhere when the ground planes are off).
  const std::vector<float>& groundHeights() const { return ground_height_; }
  /// The ground planes' thickness H given to pointObstacleRule(), 0 when they are off.
  float groundThickness() const { return ground_thickness_; }
  const ConcentricZoneGround& ground() const { return ground_; }

  const OrganizedScan& scan() const { return scan_; }
  const TerrainMeasures& measures() const { return measures_; }
  const StepObstacleGrid& grid() const { return grid_; }
  /// Points of the last scan that fell outside the grid window.
  size_t outsideGrid() const { return outside_; }

 private:
  ScanOrganizer organizer_;
  GeometricMeasures measures_fn_;
  StepObstacleGrid grid_;
  ConcentricZoneGround ground_;
  float ground_thickness_ = 0.0f;
  OrganizedScan scan_;
  TerrainMeasures measures_;
  std::vector<float> ground_height_;
  size_t outside_ = 0;
};

}  // namespace tread
