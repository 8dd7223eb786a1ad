#include "tread/terrain/TraversabilityLabels.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

#include "tread/terrain/TraversabilityFeatures.hpp"

namespace tread {
namespace {

bool contains(const std::vector<int>& ids, int id) {
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

int64_t bucketKey(int64_t bx, int64_t by) {
  return (bx << 32) ^ (by & 0xFFFFFFFFll);
}

/// Points of one kind in square buckets of the query radius: a query looks at the 3 x 3 buckets around it.
class HorizontalBuckets {
 public:
  HorizontalBuckets(double radius, const std::vector<Eigen::Vector3f>& points)
      : radius_(radius), points_(points) {}
  void add(int32_t i) { buckets_[keyOf(points_[static_cast<size_t>(i)])].push_back(i); }
  /// Whether a point of this kind lies within the radius of q (horizontally) and passes `accept`.
  template <typename Accept>
  bool anyNear(const Eigen::Vector3f& q, Accept&& accept) const {
    const int64_t bx = cellOf(q.x()), by = cellOf(q.y());
    const double r2 = radius_ * radius_;
    for (int64_t y = by - 1; y <= by + 1; ++y)
      for (int64_t x = bx - 1; x <= bx + 1; ++x) {
        const auto it = buckets_.find(bucketKey(x, y));
        if (it == buckets_.end()) continue;
        for (int32_t j : it->second) {
          const Eigen::Vector3f& p = points_[static_cast<size_t>(j)];
          const double dx = p.x() - q.x(), dy = p.y() - q.y();
          if (dx * dx + dy * dy <= r2 && accept(p)) return true;
        }
      }
    return false;
  }

 private:
  int64_t cellOf(float v) const { return static_cast<int64_t>(std::floor(v / radius_)); }
  int64_t keyOf(const Eigen::Vector3f& p) const { return bucketKey(cellOf(p.x()), cellOf(p.y())); }
  double radius_;
  const std::vector<Eigen::Vector3f>& points_;
  std::unordered_map<int64_t, std::vector<int32_t>> buckets_;
};

struct SlopeSums {
  uint32_t n = 0;
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  Eigen::Matrix3d ss = Eigen::Matrix3d::Zero();
};

}  // namespace

Expected<TraversabilityLabels> deriveTraversabilityLabels(std::span<const DatasetPoint> points,
                                                          const Eigen::Isometry3d& sensor_to_grid,
                                                          std::span<const int32_t> labels,
                                                          const TraversabilityLabelRule& rule,
                                                          const std::string& file) {
  if (labels.size() != points.size())
    return Status::badInput(file + ": " + std::to_string(labels.size()) + " labels for " +
                            std::to_string(points.size()) + " points");
  for (double v : {rule.obstacle_band, rule.obstacle_clearance, rule.kerb_band, rule.slope_cell})
    if (!(v > 0.0) || !std::isfinite(v))
      return Status::badInput(file + ": the label rule's bands and cells must be positive and finite");
  if (!(rule.slope_limit >= 0.0 && rule.slope_limit <= std::numbers::pi / 2) || !(rule.min_normal_spread >= 0.0) ||
      !std::isfinite(rule.min_normal_spread))
    return Status::badInput(file + ": the label rule's slope limit must be in [0, pi/2] and its spread >= 0");
  if (!sensor_to_grid.matrix().allFinite())
    return Status::badInput(file + ": the sensor pose is not finite");
  const size_t n = points.size();
  enum Kind : uint8_t { kIgnored, kGround, kObstacle };
  std::vector<Eigen::Vector3f> q(n);
  std::vector<uint8_t> kind(n, kIgnored);
  // Relative to the sensor, in double: positions far from the origin lose nothing to float.
  const Eigen::Matrix3d rot = sensor_to_grid.linear();
  HorizontalBuckets obstacles(rule.obstacle_band, q), road(rule.kerb_band, q), sidewalk(rule.kerb_band, q);
  std::unordered_map<int64_t, SlopeSums> slope_cells;

  const auto slopeKey = [&](const Eigen::Vector3f& p) {
    return bucketKey(static_cast<int64_t>(std::floor(p.x() / rule.slope_cell)),
                     static_cast<int64_t>(std::floor(p.y() / rule.slope_cell)));
  };
  for (size_t i = 0; i < n; ++i) {
    if (!points[i].xyz.allFinite()) continue;
    const int id = labels[i] & 0xFFFF;
    if (contains(rule.ignored, id)) continue;
    q[i] = (rot * points[i].xyz.cast<double>()).cast<float>();
    const auto idx = static_cast<int32_t>(i);
    if (!contains(rule.ground, id)) {
      kind[i] = kObstacle;
      obstacles.add(idx);
      continue;
    }
    kind[i] = kGround;
    if (contains(rule.road_side, id)) road.add(idx);
    if (contains(rule.sidewalk_side, id)) sidewalk.add(idx);
    SlopeSums& c = slope_cells[slopeKey(q[i])];
    const Eigen::Vector3d r = q[i].cast<double>();
    ++c.n;
    c.s += r;
    c.ss.noalias() += r * r.transpose();
  }
  const double cos_limit = std::cos(rule.slope_limit);
  TraversabilityLabels out;
  out.level.assign(n, TraversabilityLevel::Unknown);
  out.kerb_band.assign(n, 0);
  for (size_t i = 0; i < n; ++i) {
    if (kind[i] == kIgnored) {
      ++out.unknown;
      continue;
    }
    if (kind[i] == kObstacle) {
      out.level[i] = TraversabilityLevel::Obstacle;
      ++out.obstacle;
      continue;
    }
    const Eigen::Vector3f& p = q[i];
    const int id = labels[i] & 0xFFFF;
    const bool near_obstacle = obstacles.anyNear(
        p, [&](const Eigen::Vector3f& o) { return o.z() - p.z() <= rule.obstacle_clearance; });
    const auto any = [](const Eigen::Vector3f&) { return true; };
    const bool kerb = (contains(rule.road_side, id) && sidewalk.anyNear(p, any)) ||
                      (contains(rule.sidewalk_side, id) && road.anyNear(p, any));
    const SlopeSums& c = slope_cells[slopeKey(p)];
    const Eigen::Vector3d normal = upwardNormalOfSums(c.n, c.s, c.ss, rule.min_normal_spread);
    const bool steep = normal.z() > 0 && normal.z() < cos_limit;
    out.kerb_band[i] = kerb;
    out.risky_near_obstacle += near_obstacle;
    out.risky_kerb += kerb;
    out.risky_slope += steep;
    if (near_obstacle || kerb || steep) {
      out.level[i] = TraversabilityLevel::Risky;
      ++out.risky;
    } else {
      out.level[i] = TraversabilityLevel::Safe;
      ++out.safe;
    }
  }
  return out;
}

}  // namespace tread
