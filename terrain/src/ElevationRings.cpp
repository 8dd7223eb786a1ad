#include "tread/terrain/ElevationRings.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tread {

ElevationRings::ElevationRings(std::vector<double> elevations, double tolerance) {
  for (size_t r = 0; r < elevations.size(); ++r) sorted_.emplace_back(elevations[r], static_cast<int>(r));
  std::sort(sorted_.begin(), sorted_.end());
  double smallest_gap = std::numeric_limits<double>::infinity();
  for (size_t k = 1; k < sorted_.size(); ++k)
    smallest_gap = std::min(smallest_gap, sorted_[k].first - sorted_[k - 1].first);
  // A single ring accepts any elevation unless told otherwise.
  tolerance_ = tolerance > 0.0 ? tolerance : 0.5 * smallest_gap;
}

int ElevationRings::ringOf(const Eigen::Vector3f& xyz) const {
  if (sorted_.empty() || !xyz.allFinite()) return -1;
  const double el = std::atan2(static_cast<double>(xyz.z()), std::hypot(xyz.x(), xyz.y()));
  auto it = std::lower_bound(sorted_.begin(), sorted_.end(), std::make_pair(el, -1));
  double best = std::numeric_limits<double>::infinity();
  int ring = -1;
  for (auto c : {it, it == sorted_.begin() ? it : it - 1}) {
    if (c == sorted_.end()) continue;
    const double d = std::abs(c->first - el);
    if (d < best) {
      best = d;
      ring = c->second;
    }
  }
  return best <= tolerance_ ? ring : -1;
}

void ElevationRings::assign(std::span<DatasetPoint> points) const {
  for (DatasetPoint& p : points) p.ring = ringOf(p.xyz);
}

}  // namespace tread
