#include "tread/terrain/GeometricMeasures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "tread/terrain/FastAtan.hpp"

namespace tread {
namespace {

/// The largest reach a cell can record (TerrainMeasures::reach is one byte).
constexpr int kMaxReach = 255;

/// The point and its up to four neighbours: the lowest and the highest of them.
struct ZExtremes {
  Eigen::Vector3f low, high;
  int count = 0;  ///< neighbours added

  explicit ZExtremes(const Eigen::Vector3f& p) : low(p), high(p) {}
  void add(const Eigen::Vector3f& q) {
    ++count;
    if (q.z() < low.z()) low = q;
    if (q.z() > high.z()) high = q;
  }
};

/// The reach along the ring K_ij of a point (doc/terrain3d.md, "Scaled K"): K columns at horizontal range
/// rho span about K rho dphi, and the search must be able to span reach_margin * x, so
/// K_ij = clamp(ceil(reach_margin * x / (rho dphi)), K, cap).
class ReachRule {
 public:
  ReachRule(const MeasureParams& p, int columns)
      // Two searches along a ring of C columns meet after C / 2 columns each.
      : cap_(std::min(p.max_along_ring_reach, (columns - 1) / 2)),
        fixed_(std::min(p.along_ring_reach, cap_)),
        scale_(p.scale_along_ring_reach),
        columns_at_1m_(
            static_cast<float>(p.reach_margin * p.min_distance * columns / (2.0 * std::numbers::pi))) {
    // Beyond rho = columns_at_1m / K the scaled reach is K itself: no square root or division there.
    const float near =
        fixed_ > 0 ? columns_at_1m_ / static_cast<float>(fixed_) : std::numeric_limits<float>::infinity();
    near2_ = near * near;
  }

  int at(const Eigen::Vector3f& p) const {
    if (!scale_) return fixed_;
    const float rho2 = p.x() * p.x() + p.y() * p.y();
    if (!(rho2 < near2_)) return fixed_;
    const float rho = std::sqrt(rho2);
    // ceil(columns_at_1m / rho), guarded against rho -> 0.
    if (!(rho * static_cast<float>(cap_) > columns_at_1m_)) return cap_;
    return std::clamp(static_cast<int>(std::ceil(columns_at_1m_ / rho)), fixed_, cap_);
  }

 private:
  int cap_, fixed_;
  bool scale_;
  float columns_at_1m_;
  float near2_ = 0.0f;
};

/// Along the ring from column c one way: the first point farther than x (an empty cell, NaN, never is),
/// within `reach` columns; the ring is a closed turn. @return the cells looked at.
int searchAlong(const Eigen::Vector3f* row, int columns, int c, int dir, int reach, float x2, ZExtremes& z) {
  const Eigen::Vector3f p = row[c];
  int q = c;
  for (int k = 1; k <= reach; ++k) {
    q += dir;
    if (q >= columns) q -= columns;
    if (q < 0) q += columns;
    if ((row[q] - p).squaredNorm() > x2) {
      z.add(row[q]);
      return k;
    }
  }
  return reach;
}

/// Across the rings from ring j one way in column c (rings do not wrap). @return the cells looked at.
int searchAcross(const TerrainMeasures& m, int j, int c, int dir, int reach, float x2, ZExtremes& z) {
  const size_t columns = static_cast<size_t>(m.columns);
  const Eigen::Vector3f p = m.point[static_cast<size_t>(j) * columns + static_cast<size_t>(c)];
  for (int l = 1; l <= reach; ++l) {
    const int jj = j + dir * l;
    if (jj < 0 || jj >= m.rings) return l - 1;
    const Eigen::Vector3f& q = m.point[static_cast<size_t>(jj) * columns + static_cast<size_t>(c)];
    if ((q - p).squaredNorm() > x2) {
      z.add(q);
      return l;
    }
  }
  return reach;
}

}  // namespace

void TerrainMeasures::reset(int ring_count, int column_count) {
  rings = ring_count;
  columns = column_count;
  const size_t n = static_cast<size_t>(rings) * static_cast<size_t>(columns);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  point.resize(n);
  step_height.assign(n, nan);
  incline.assign(n, nan);
  neighbours.assign(n, 0);
  reach.assign(n, 0);
  valid = 0;
  comparisons = 0;
  max_comparisons = 0;
}

GeometricMeasures::GeometricMeasures(const MeasureParams& params)
    : params_(params), smoother_(std::max(params.smoothing_half_window, 0)) {
  if (params_.along_ring_reach < 0 || params_.along_ring_reach > kMaxReach || params_.across_ring_reach < 0 ||
      params_.smoothing_half_window < 0 || !(params_.min_distance > 0.0) || !(params_.reach_margin > 0.0) ||
      params_.max_along_ring_reach < params_.along_ring_reach || params_.max_along_ring_reach > kMaxReach)
    throw std::invalid_argument("GeometricMeasures: parameter outside its range (doc/terrain3d.md)");
}

void GeometricMeasures::compute(const OrganizedScan& scan, const std::optional<Attitude>& attitude,
                                TerrainMeasures& out) const {
  out.reset(scan.rings, scan.columns);
  const Eigen::Matrix3f rotation =
      attitude ? attitude->rotation().cast<float>() : Eigen::Matrix3f::Identity().eval();
  // Sec. III-B: average along the ring first, then level by the IMU's roll and pitch (a rotation commutes
  // with the average, so the two are one pass).
  smoother_.smooth(scan.point, scan.rings, scan.columns, rotation, out.point);
  for (int ring = 0; ring < scan.rings; ++ring) measureRing(ring, out);
}

void GeometricMeasures::measureRing(int ring, TerrainMeasures& out) const {
  const int columns = out.columns;
  const size_t row_start = static_cast<size_t>(ring) * static_cast<size_t>(columns);
  const Eigen::Vector3f* row = out.point.data() + row_start;
  const float x2 = static_cast<float>(params_.min_distance * params_.min_distance);
  const ReachRule reach(params_, columns);
  int comparisons_ring = 0;
  for (int c = 0; c < columns; ++c) {
    const Eigen::Vector3f p = row[c];
    if (!(p.x() == p.x())) continue;  // empty cell (NaN)
    const int k = reach.at(p);
    ZExtremes z(p);
    // Sec. III-B: along the ring both ways (P_(i+-k)j), across the rings both ways (P_i(j+-l)).
    const int looked = searchAlong(row, columns, c, 1, k, x2, z) +
                       searchAlong(row, columns, c, -1, k, x2, z) +
                       searchAcross(out, ring, c, 1, params_.across_ring_reach, x2, z) +
                       searchAcross(out, ring, c, -1, params_.across_ring_reach, x2, z);
    const size_t cell = row_start + static_cast<size_t>(c);
    const Eigen::Vector3f d = z.high - z.low;
    out.step_height[cell] = d.z();
    // The pair with the largest z difference; its line's angle to the xy-plane. 0 when no neighbour was
    // found.
    out.incline[cell] = z.count > 0 ? riseAngle(d.z(), std::sqrt(d.x() * d.x() + d.y() * d.y())) : 0.0f;
    out.neighbours[cell] = static_cast<uint8_t>(z.count);
    out.reach[cell] = static_cast<uint8_t>(k);
    ++out.valid;
    out.comparisons += static_cast<size_t>(looked);
    comparisons_ring = std::max(comparisons_ring, looked);
  }
  out.max_comparisons = std::max(out.max_comparisons, comparisons_ring);
}

}  // namespace tread
