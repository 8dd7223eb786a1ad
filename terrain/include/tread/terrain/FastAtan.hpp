#pragma once
/// @file FastAtan.hpp
/// atan2 by an odd minimax polynomial: the measures need one per point (incline) and the organizer one per
/// input point (azimuth); libm's atan2f took 38 % of the measures' time. Error below 1e-5 rad (tested), far
/// below the 0.17 deg column width and the incline's meaning.

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tread {

/// atan(t) for t in [0, 1]; max error 1.7e-6 rad in exact arithmetic (the classic 11th-order odd polynomial).
inline float atanUnit(float t) {
  const float t2 = t * t;
  const float p =
      0.99997726f +
      t2 * (-0.33262347f + t2 * (0.19354346f + t2 * (-0.11643287f + t2 * (0.05265332f + t2 * -0.01172120f))));
  return t * p;
}

/// atan2(y, x) in [-pi, pi] for finite y and x (0 for y = x = 0; +pi for y = +-0, x < 0).
inline float fastAtan2(float y, float x) {
  const float ax = std::abs(x), ay = std::abs(y);
  const float hi = std::max(ax, ay);
  if (hi == 0.0f) return 0.0f;
  float r = atanUnit(std::min(ax, ay) / hi);
  if (ay > ax) r = std::numbers::pi_v<float> / 2 - r;
  if (x < 0.0f) r = std::numbers::pi_v<float> - r;
  return y < 0.0f ? -r : r;
}

/// The angle in [0, pi/2] of a rise `dz` >= 0 over a run `run` >= 0 (atan2(dz, run)); 0 for 0 over 0.
inline float riseAngle(float dz, float run) {
  const float hi = std::max(dz, run);
  if (hi == 0.0f) return 0.0f;
  const float r = atanUnit(std::min(dz, run) / hi);
  return dz > run ? std::numbers::pi_v<float> / 2 - r : r;
}

}  // namespace tread
