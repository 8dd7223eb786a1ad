#pragma once
/// @file StepObstacleGrid.hpp
/// The rolling obstacle grid of the basic detection (the terrain-adaptive obstacle detection paper,
/// Sec. III-C): a fixed-resolution window around the robot whose cells take the largest stepHeight and
/// incline of their points; a cell is an obstacle iff stepHeight > maxStepHeight and incline > maxIncline.

#include <cstddef>
#include <cstdint>
#include <numbers>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "tread/core/RollingGrid.hpp"
#include "tread/terrain/GeometricMeasures.hpp"

namespace tread {

/// Parameters of the grid. Defaults: the paper's planner map (0.1 m, 600 x 600, Sec. V) and its street
/// thresholds (maxStepHeight 0.05 m, maxIncline 20.5 deg; Sec. III-C and Table I).
struct StepGridParams {
  double resolution = 0.1;                               ///< cell side [m]
  int size = 600;                                        ///< cells per side (the window is size x size)
  double max_step_height = 0.05;                         ///< maxStepHeight [m]
  double max_incline = 20.5 * std::numbers::pi / 180.0;  ///< maxIncline [rad]
};

/// One cell: the largest measures of the points of the newest scan that saw it.
struct StepGridCell {
  float step_height = 0.0f;  ///< [m]
  float incline = 0.0f;      ///< [rad]
  uint32_t scan = 0;         ///< the update that wrote it; 0 = never seen (unknown)
};

/// A size x size window of cells in the grid (odometry) frame that rolls with the robot (core/RollingGrid: a
/// circular buffer addressed by the global cell index modulo size, as grid_map's), so moving the window
/// clears only the strips that leave it.
class StepObstacleGrid {
 public:
  /// @throw std::invalid_argument for a resolution or size outside TerrainConfigFile's ranges.
  explicit StepObstacleGrid(const StepGridParams& params = {});

  /// Centres the window on `centre` (grid frame, [m]); cells that leave it are cleared to unknown. A
  /// non-finite centre leaves the window where it is.
  void moveTo(const Eigen::Vector2d& centre);
  /// Writes one scan's measures. A cell this scan hits takes the largest step height and incline of its
  /// points in this scan (what earlier scans wrote there is replaced: the newest look at a cell decides it,
  /// so a car that drove off leaves no obstacle behind); cells it does not hit keep their values.
  /// @param measures levelled points and their measures. @param levelled_to_grid the levelled sensor frame in
  ///   the grid frame (odometry yaw and translation; identity: the grid is the levelled sensor frame).
  /// @return the points that fell outside the window.
  size_t update(const TerrainMeasures& measures, const Eigen::Isometry3f& levelled_to_grid);

  /// The cell holding a grid-frame point, or std::nullopt outside the window.
  std::optional<StepGridCell> cellAt(const Eigen::Vector2d& xy) const;
  /// True iff the cell at xy was seen and stepHeight > maxStepHeight and incline > maxIncline.
  bool isObstacle(const Eigen::Vector2d& xy) const;
  /// The obstacle rule for one cell.
  bool isObstacle(const StepGridCell& cell) const;
  /// The rule with other thresholds (the terrain-adaptive detector's; compared as floats, like the grid's).
  static bool isObstacle(const StepGridCell& cell, float max_step_height, float max_incline) {
    return cell.scan != 0 && cell.step_height > max_step_height && cell.incline > max_incline;
  }
  /// Cells seen and cells that are obstacles, over the window (O(size^2), for reports and tests).
  size_t seenCount() const;
  size_t obstacleCount() const;

  const StepGridParams& params() const { return params_; }
  /// Global index of the window's lowest cell (x, y).
  Eigen::Vector2i origin() const { return grid_.origin(); }

 private:
  StepGridParams params_;
  double inv_resolution_ = 0.0;
  float max_step_height_ = 0.0f, max_incline_ = 0.0f;
  RollingGrid<StepGridCell> grid_;  ///< the window (core/RollingGrid: circular buffer)
  uint32_t scan_ = 0;
};

}  // namespace tread
