#pragma once
/// @file CalibrationPlot.hpp
/// Per-beam floor height before and after calibration as a PNG image (the SVDD paper's Figs. 5 and 7).

#include <cstdint>
#include <span>
#include <vector>

#include "tread/core/SensorModel.hpp"
#include "tread/core/Status.hpp"

namespace tread {

/// Draws per-beam mean floor heights against the beam angle: before in red, after in blue, zero in grey.
class CalibrationPlot {
 public:
  /// @param width, height image size in pixels (at least 200 x 150).
  CalibrationPlot(int width = 900, int height = 500) : width_(width), height_(height) {}

  /// @param sensor beam angles for the x axis. @param before, after per-bin heights [m]; NaN bins are not
  /// drawn.
  /// @return the PNG bytes, or BadInput on mismatched sizes / Internal if encoding fails.
  Expected<std::vector<uint8_t>> render(const SensorModel& sensor, std::span<const double> before,
                                        std::span<const double> after) const;

 private:
  int width_;
  int height_;
};

}  // namespace tread
