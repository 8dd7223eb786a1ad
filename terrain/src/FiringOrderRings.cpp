#include "tread/terrain/FiringOrderRings.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "tread/terrain/FastAtan.hpp"

namespace tread {

int FiringOrderRings::assign(std::span<const float> azimuth, std::span<int> ring) const {
  constexpr float kTurn = 2.0f * std::numbers::pi_v<float>;
  int turn = 0;
  size_t in_turn = 0;
  float prev = 0.0f;
  bool have_prev = false;
  const size_t n = std::min(azimuth.size(), ring.size());
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(azimuth[i])) {
      ring[i] = -1;
      continue;
    }
    // Azimuth counted in [0, 2 pi) from the turn's start at azimuth 0 (KITTI turns run counter-clockwise from
    // straight ahead): only the step from the end of one turn to the start of the next drops by ~2 pi.
    const float az = azimuth[i] < 0.0f ? azimuth[i] + kTurn : azimuth[i];
    if (have_prev && prev - az > params_.ring_end_drop && in_turn >= params_.min_ring_points) {
      ++turn;
      in_turn = 0;
    }
    ring[i] = turn < params_.max_rings ? turn : -1;
    prev = az;
    have_prev = true;
    ++in_turn;
  }
  return have_prev ? turn + 1 : 0;
}

int FiringOrderRings::assign(std::span<DatasetPoint> points) const {
  std::vector<float> azimuth(points.size());
  std::vector<int> ring(points.size());
  for (size_t i = 0; i < points.size(); ++i)
    azimuth[i] = points[i].xyz.allFinite() ? fastAtan2(points[i].xyz.y(), points[i].xyz.x())
                                           : std::numeric_limits<float>::quiet_NaN();
  const int turns = assign(azimuth, ring);
  for (size_t i = 0; i < points.size(); ++i) points[i].ring = ring[i];
  return turns;
}

}  // namespace tread
