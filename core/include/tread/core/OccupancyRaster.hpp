#pragma once
/// @file OccupancyRaster.hpp
/// A finished occupancy picture of an area, in nav_msgs/OccupancyGrid's layout: row-major, row 0 at the
/// lowest y, origin = the lower-left corner of cell (0, 0). What the obstacle grid hands to the planner
/// message, the nav2 map files and the overview image.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace tread {

/// Cell values as the planner reads them (nav_msgs/OccupancyGrid): -1 unknown, 0 safe, `risky_value`
/// risky, 100 obstacle.
inline constexpr int8_t kOccupancyUnknown = -1;
inline constexpr int8_t kOccupancySafe = 0;
inline constexpr int8_t kOccupancyObstacle = 100;

struct OccupancyRaster {
  double resolution = 0.05;               ///< [m / cell]
  double origin_x = 0.0, origin_y = 0.0;  ///< lower-left corner of cell (0, 0) in the map frame [m]
  int width = 0, height = 0;              ///< cells along x, along y
  std::vector<int8_t> values;             ///< width * height, row-major from the lowest y
  /// Per cell, what kind of evidence made it occupied (ObstacleGrid: 0 none, 1 classified beams, 2 drops,
  /// 3 both); empty when not known.
  std::vector<uint8_t> evidence;

  int8_t at(int col, int row) const { return values[static_cast<size_t>(row) * width + col]; }
};

}  // namespace tread
