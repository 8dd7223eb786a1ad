#include "tread/terrain/OrganizedScan.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace tread {

void OrganizedScan::reset(int ring_count, int column_count) {
  rings = ring_count;
  columns = column_count;
  const size_t n = static_cast<size_t>(rings) * static_cast<size_t>(columns);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  point.assign(n, Eigen::Vector3f(nan, nan, nan));
  intensity.assign(n, nan);
  source.assign(n, -1);
  cell_of_point.clear();
  counts = OrganizeCounts{};
}

double OrganizedScan::azimuthIncrement() const {
  return 2.0 * std::numbers::pi / columns;
}

int OrganizedScan::columnOf(float azimuth) const {
  if (!std::isfinite(azimuth)) return -1;
  const auto c = static_cast<int>(std::floor((azimuth + std::numbers::pi_v<float>)*(
      static_cast<float>(columns) / (2.0f * std::numbers::pi_v<float>))));
  // atan2 returns exactly +pi for points straight behind with y = +0: that is column 0 of the next turn.
  if (c >= columns) return c - columns;
  return c < 0 ? c + columns : c;
}

double OrganizedScan::columnAzimuth(int column) const {
  return -std::numbers::pi + (column + 0.5) * azimuthIncrement();
}

}  // namespace tread
