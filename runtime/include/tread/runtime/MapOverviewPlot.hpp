#pragma once
/// @file MapOverviewPlot.hpp
/// An overview PNG of a drive's final map: the cells by level (unknown grey, safe white, risky amber),
/// obstacles coloured by the kind of evidence (classified beams red, drops blue, both magenta), the
/// trajectory in green, and a legend inside the image.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "tread/core/OccupancyRaster.hpp"
#include "tread/core/Status.hpp"

namespace tread {

/// Writes the overview atomically. @param path the PNG. @param map the global map (evidence filled).
/// @param trajectory robot positions in the map frame [m]. @param risky_value the map's risky value.
/// @return BadInput for an empty map; IoError on write failure.
[[nodiscard]] Status writeMapOverview(const std::string& path, const OccupancyRaster& map,
                                      const std::vector<Eigen::Vector2d>& trajectory, int risky_value);

}  // namespace tread
