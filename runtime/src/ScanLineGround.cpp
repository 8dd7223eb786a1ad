#include "tread/runtime/ScanLineGround.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tread {

namespace {

/// The beam's height less its floor material's offset (none when `offsets` is empty): what the line is
/// fitted to.
float fitHeight(const BeamPoints& p, std::span<const float> offsets, int k) {
  const float z = p.point[static_cast<size_t>(k)].z();
  return offsets.size() == static_cast<size_t>(p.size()) ? z - offsets[static_cast<size_t>(k)] : z;
}

}  // namespace

bool ScanLineGround::refit(const BeamPoints& p, std::span<const float> offsets, double band) {
  // Normal equations of z = a + b y.
  double n = 0.0, sy = 0.0, sz = 0.0, syy = 0.0, syz = 0.0;
  for (int k = 0; k < p.size(); ++k) {
    if (!p.valid[static_cast<size_t>(k)]) continue;
    const Eigen::Vector3f& q = p.point[static_cast<size_t>(k)];
    const double y = q.y(), z = fitHeight(p, offsets, k);
    if (!std::isfinite(y) || !std::isfinite(z) || !(std::abs(z - a_ - b_ * y) < band)) continue;
    n += 1.0;
    sy += y;
    sz += z;
    syy += y * y;
    syz += y * z;
  }
  used_ = static_cast<int>(n);
  const double det = n * syy - sy * sy;
  if (used_ < params_.min_beams || !(det > 1e-12 * n * n)) return false;
  b_ = (n * syz - sy * sz) / det;
  a_ = (sz - b_ * sy) / n;
  return true;
}

bool ScanLineGround::heightsAboveLine(const BeamPoints& p, std::vector<float>& heights,
                                      std::span<const float> floor_offsets) {
  heights.assign(static_cast<size_t>(p.size()), std::numeric_limits<float>::quiet_NaN());
  a_ = b_ = 0.0;
  if (!refit(p, floor_offsets, params_.search_band)) return false;
  for (int it = 0; it < params_.iterations; ++it) {
    // Robust deviation of the beams in the fit: 1.4826 x the median absolute deviation from the line.
    deviations_.clear();
    for (int k = 0; k < p.size(); ++k) {
      if (!p.valid[static_cast<size_t>(k)]) continue;
      const Eigen::Vector3f& q = p.point[static_cast<size_t>(k)];
      const float d = std::abs(fitHeight(p, floor_offsets, k) - static_cast<float>(a_ + b_ * q.y()));
      if (d < params_.search_band) deviations_.push_back(d);
    }
    if (deviations_.empty()) return false;
    const auto mid = deviations_.begin() + static_cast<std::ptrdiff_t>(deviations_.size() / 2);
    std::nth_element(deviations_.begin(), mid, deviations_.end());
    const double sigma = std::max(1.4826 * *mid, params_.min_deviation);
    if (!refit(p, floor_offsets, params_.trim_deviations * sigma)) return false;
  }
  for (int k = 0; k < p.size(); ++k) {
    if (!p.valid[static_cast<size_t>(k)]) continue;
    const Eigen::Vector3f& q = p.point[static_cast<size_t>(k)];
    heights[static_cast<size_t>(k)] = q.z() - static_cast<float>(a_ + b_ * q.y());
  }
  return true;
}

}  // namespace tread
