#include "tread/svdd/BoundaryTightness.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tread {
namespace {

// The chosen cell's parameters are written beside the table, both through the YAML emitter.
bool nearlyEqual(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b));
}

bool sameFeatures(const BoundaryModelEntry& a, const BoundaryModelEntry& b) {
  if (a.scales.size() != b.scales.size()) return false;
  for (size_t k = 0; k < a.scales.size(); ++k)
    if (a.scales[k].name != b.scales[k].name || a.scales[k].transform != b.scales[k].transform) return false;
  return true;
}

std::optional<size_t> tightestOfKind(const std::vector<BoundaryManifest>& manifests, BoundaryKind kind) {
  std::optional<size_t> best;
  double best_volume = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < manifests.size(); ++i) {
    const BoundaryModelEntry& e = manifests[i].entry(kind);
    if (!e.present || !sameFeatures(e, manifests.front().entry(kind))) return std::nullopt;
    const double v = acceptedVolume(e);
    if (!std::isfinite(v)) return std::nullopt;
    if (v < best_volume) {
      best_volume = v;
      best = i;
    }
  }
  return best;
}

}  // namespace

double acceptedVolume(const BoundaryModelEntry& entry) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!entry.present || entry.box_lower.size() != entry.scales.size() ||
      entry.box_upper.size() != entry.scales.size())
    return nan;
  double fraction = nan;
  for (const SvddCvCell& cell : entry.cv)
    if (nearlyEqual(cell.gamma, entry.gamma) && nearlyEqual(cell.nu, entry.nu)) fraction = cell.volume;
  if (!std::isfinite(fraction)) return nan;
  // The box is in scaled units (t(x) / scale), so each side spans (upper - lower) * scale of t(x).
  double volume = fraction;
  for (size_t k = 0; k < entry.scales.size(); ++k)
    volume *= (entry.box_upper[k] - entry.box_lower[k]) * entry.scales[k].scale;
  return volume;
}

std::optional<size_t> tightestBoundary(const std::vector<BoundaryManifest>& manifests) {
  if (manifests.empty()) return std::nullopt;
  if (auto m = tightestOfKind(manifests, BoundaryKind::Moving)) return m;
  return tightestOfKind(manifests, BoundaryKind::SingleScan);
}

}  // namespace tread
