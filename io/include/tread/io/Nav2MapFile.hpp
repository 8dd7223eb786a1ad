#pragma once
/// @file Nav2MapFile.hpp
/// A map as nav2's map_server loads it (doc/formats.md, "nav2 map"): a trinary PGM and its YAML, with
/// nav2's thresholds applied to the planner values (0 safe, risky_value risky, 100 obstacle, -1 unknown).

#include <cstdint>
#include <string>

#include "tread/core/OccupancyRaster.hpp"
#include "tread/core/Status.hpp"

namespace tread {

/// The YAML's thresholds (nav2 map_server defaults) and the file names.
struct Nav2MapOptions {
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
};

/// Writes `<stem>.pgm` and `<stem>.yaml` atomically (each file complete or absent), as nav2's map_saver
/// does: PGM binary P5, 8 bit, row 0 = the largest y; trinary pixels 0 (occupied), 254 (free), 205 (unknown,
/// and risky values between the thresholds). YAML: image (the PGM's file name, relative), mode trinary,
/// resolution, origin [x, y, 0] of the lower-left pixel, negate 0, occupied_thresh, free_thresh.
/// @return BadInput for an empty raster or one whose values do not match its size; IoError on write failure.
[[nodiscard]] Status writeNav2Map(const std::string& stem, const OccupancyRaster& raster,
                                  const Nav2MapOptions& options = {});

/// map_saver's trinary pixel of a planner value: 254 for 0 .. rint(100 free_thresh), 0 for
/// rint(100 occupied_thresh) .. 100, else 205 (unknown -1 included).
uint8_t nav2TrinaryPixel(int8_t value, const Nav2MapOptions& options);

}  // namespace tread
