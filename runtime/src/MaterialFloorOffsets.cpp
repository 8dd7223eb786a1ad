#include "tread/runtime/MaterialFloorOffsets.hpp"

#include <algorithm>
#include <cmath>

namespace tread {
namespace {

constexpr double kMaxGapS = 0.5;  ///< [s] the longest gap between a material's scans that decays its mean

}  // namespace

double MaterialFloorOffsets::offsetOf(int material) const {
  const auto it = means_.find(material);
  return it == means_.end() || !(it->second.weight > 0.0) ? 0.0 : it->second.sum / it->second.weight;
}

void MaterialFloorOffsets::offsetsOf(std::span<const int16_t> materials, std::vector<float>& out) const {
  out.assign(materials.size(), 0.0f);
  if (!(params_.time_constant_s > 0.0)) return;
  for (size_t b = 0; b < materials.size(); ++b) out[b] = static_cast<float>(offsetOf(materials[b]));
}

void MaterialFloorOffsets::update(int64_t stamp_ns, const BeamPoints& points, std::span<const float> heights,
                                  std::span<const int16_t> materials, std::span<const float> beam_offsets,
                                  double line_slope) {
  if (!(params_.time_constant_s > 0.0)) return;
  for (auto& [m, v] : scan_heights_) v.clear();
  const size_t n =
      std::min({heights.size(), materials.size(), beam_offsets.size(), static_cast<size_t>(points.size())});
  for (size_t b = 0; b < n; ++b) {
    if (!points.valid[b] || !std::isfinite(heights[b])) continue;
    // A floor beam of material m lies off_m above the corrected line (MaterialFloorOffsets.hpp).
    if (std::abs(heights[b] - beam_offsets[b]) < params_.floor_band)
      // Less the scan's cross slope (its roll error): a material seen on one side only in a turn would
      // take it for its own offset. The level (the pitch error) stays: it averages out over the scans.
      scan_heights_[materials[b]].push_back(points.point[b].z() -
                                            static_cast<float>(line_slope * points.point[b].y()));
  }
  for (auto& [m, z] : scan_heights_) {
    if (static_cast<int>(z.size()) < params_.min_beams) continue;
    const auto mid = z.begin() + static_cast<std::ptrdiff_t>(z.size() / 2);
    std::nth_element(z.begin(), mid, z.end());
    RunningMean& r = means_[m];
    // Decay by the time since this material's last scan, at most kMaxGap: a material out of view for a
    // while keeps what it was learned to read rather than starting over from one scan.
    const double dt =
        r.weight > 0.0 ? std::clamp(1e-9 * static_cast<double>(stamp_ns - r.last_ns), 0.0, kMaxGapS) : 0.0;
    const double keep = std::exp(-dt / params_.time_constant_s);
    // Weighted by its beams: a scan that sees a sliver of a material (a strip along a wall, where wall
    // bases pass for floor) says less than one that sees a whole floor (the median's variance ~ 1 / n).
    const auto n_beams = static_cast<double>(z.size());
    r.sum = keep * r.sum + n_beams * *mid;
    r.weight = keep * r.weight + n_beams;
    r.last_ns = stamp_ns;
  }
}

}  // namespace tread
