#include "tread/runtime/FootprintCollector.hpp"

#include "tread/core/Polygon.hpp"
#include "tread/runtime/FixedMaterialSource.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace tread {
namespace {

// A jump between two odometry poses longer than this is a glitch or a reset, not motion: it is tested at its
// end pose only, instead of at thousands of interpolated poses.
constexpr int kMaxSubSteps = 2000;

double wrapAngle(double a) {
  return std::remainder(a, 2.0 * std::numbers::pi);
}

}  // namespace

FootprintCollector::FootprintCollector(FootprintCollectorConfig config,
                                       std::shared_ptr<const MaterialSource> material)
    : config_(std::move(config)), material_(std::move(material)) {
  if (config_.footprint.size() < 3)
    throw std::invalid_argument("FootprintCollector: the footprint needs at least three points");
  if (!(config_.margin >= 0.0) || !(config_.horizon > 0.0) || !(config_.max_step > 0.0) ||
      !(config_.max_yaw_step > 0.0) || !(config_.cell > 0.0) || config_.max_pending == 0)
    throw std::invalid_argument("FootprintCollector: margin must be >= 0, the other parameters > 0");
  if (!material_) material_ = fixedMaterial(0);
  box_min_ = box_max_ = config_.footprint.front();
  for (const auto& p : config_.footprint) {
    box_min_ = box_min_.cwiseMin(p);
    box_max_ = box_max_.cwiseMax(p);
  }
}

bool FootprintCollector::coversBase(const Eigen::Vector2d& p) const {
  // The footprint shrunk by margin is its erosion by a disc: the points inside the polygon whose distance to
  // the boundary is at least margin. That is exact for convex and non-convex polygons alike (no offset
  // polygon to construct, and no self-intersections where a concave corner would fold an offset polygon).
  if (!polygonContains(config_.footprint, p)) return false;
  return config_.margin <= 0.0 || distanceToPolygonEdges(config_.footprint, p) >= config_.margin;
}

int64_t FootprintCollector::cellKey(double x, double y) const {
  return cellKeyOf(static_cast<int64_t>(std::floor(x / config_.cell)),
                   static_cast<int64_t>(std::floor(y / config_.cell)));
}

void FootprintCollector::addScan(const ScanResult& r, uint32_t source) {
  if (!r.has_pose || !r.has_features) {
    ++stats_.scans_without_pose;
    return;
  }
  ++stats_.scans;
  const BeamFeatures& f = r.features;
  const size_t n = std::min(static_cast<size_t>(f.size()), r.point_odom.size());
  for (size_t b = 0; b < n && b <= std::numeric_limits<uint16_t>::max(); ++b) {
    const Eigen::Vector3f& p = r.point_odom[b];
    if (!f.valid[b] || !std::isfinite(p.x()) || !std::isfinite(p.y())) continue;
    ++stats_.beams_hit;
    if (queue_.size() >= config_.max_pending) {
      expire(-std::numeric_limits<double>::infinity());  // collected ones first
      // Still full: refuse the new point, not the oldest. The oldest were seen farthest back along the path,
      // so they are the next to be driven over; dropping them would lose every sample of a slow drive.
      if (queue_.size() >= config_.max_pending) {
        ++stats_.dropped_capacity;
        continue;
      }
    }
    Pending q;
    Sample& s = q.sample;
    s.stamp_ns = r.stamp_ns;
    s.source = source;
    s.bin = static_cast<uint16_t>(b);
    s.d_valid = f.d_valid[b];
    s.features = sampleFeatures(f, b);
    s.x = p.x();
    s.y = p.y();
    q.travelled = r.travelled;
    q.cell = cellKey(p.x(), p.y());
    buckets_[q.cell].push_back(front_id_ + queue_.size());
    queue_.push_back(q);
  }
  stats_.pending = queue_.size();
}

void FootprintCollector::onPose(int64_t, const Eigen::Vector3d& pose, double travelled) {
  if (!pose.allFinite() || !std::isfinite(travelled)) {
    ++stats_.poses_not_finite;
    return;
  }
  if (!have_pose_) {
    have_pose_ = true;
    first_travelled_ = travelled;
    last_pose_ = pose;
    last_travelled_ = travelled;
    expire(travelled);
    testPose(pose.x(), pose.y(), pose.z(), travelled);
    return;
  }
  const Eigen::Vector2d dxy = pose.head<2>() - last_pose_.head<2>();
  const double dyaw = wrapAngle(pose.z() - last_pose_.z());
  const double need = std::max(dxy.norm() / config_.max_step, std::abs(dyaw) / config_.max_yaw_step);
  int steps = std::max(1, static_cast<int>(std::ceil(need)));
  if (steps > kMaxSubSteps) steps = 1;
  expire(travelled);
  for (int k = 1; k <= steps; ++k) {
    const double u = static_cast<double>(k) / steps;
    testPose(last_pose_.x() + u * dxy.x(), last_pose_.y() + u * dxy.y(), last_pose_.z() + u * dyaw,
             last_travelled_ + u * (travelled - last_travelled_));
  }
  last_pose_ = pose;
  last_travelled_ = travelled;
  stats_.distance = travelled - first_travelled_;
  stats_.pending = queue_.size();
}

void FootprintCollector::testPose(double x, double y, double yaw, double travelled) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  // Bounding box of the rotated footprint box in the odometry frame.
  const double hx = 0.5 * (box_max_.x() - box_min_.x()), hy = 0.5 * (box_max_.y() - box_min_.y());
  const Eigen::Vector2d mid = 0.5 * (box_min_ + box_max_);
  const double cx = x + c * mid.x() - s * mid.y(), cy = y + s * mid.x() + c * mid.y();
  const double ex = std::abs(c) * hx + std::abs(s) * hy, ey = std::abs(s) * hx + std::abs(c) * hy;
  const auto x0 = static_cast<int64_t>(std::floor((cx - ex) / config_.cell));
  const auto x1 = static_cast<int64_t>(std::floor((cx + ex) / config_.cell));
  const auto y0 = static_cast<int64_t>(std::floor((cy - ey) / config_.cell));
  const auto y1 = static_cast<int64_t>(std::floor((cy + ey) / config_.cell));
  std::vector<uint64_t>& hits = hits_;
  hits.clear();
  for (int64_t ix = x0; ix <= x1; ++ix)
    for (int64_t iy = y0; iy <= y1; ++iy) {
      auto it = buckets_.find(cellKeyOf(ix, iy));
      if (it == buckets_.end()) continue;
      for (uint64_t id : it->second) {
        const Pending& q = queue_[static_cast<size_t>(id - front_id_)];
        if (travelled - q.travelled > config_.horizon) continue;
        // Into the base frame at this pose: R^T (p - t).
        const double px = q.sample.x - x, py = q.sample.y - y;
        if (coversBase({c * px + s * py, -s * px + c * py})) hits.push_back(id);
      }
    }
  for (uint64_t id : hits) collect(id);
}

void FootprintCollector::collect(uint64_t id) {
  Pending& q = queue_[static_cast<size_t>(id - front_id_)];
  q.done = true;
  removeFromBucket(q.cell, id);
  const int m = material_->materialAt(q.sample.x, q.sample.y).material;
  if (m < 0 || m > std::numeric_limits<uint8_t>::max()) {
    ++stats_.dropped_no_material;
    return;
  }
  q.sample.material = static_cast<uint8_t>(m);
  samples_.push_back(q.sample);
  ++stats_.samples;
  stats_.samples_with_d += q.sample.d_valid;
}

void FootprintCollector::removeFromBucket(int64_t key, uint64_t id) {
  auto it = buckets_.find(key);
  if (it == buckets_.end()) return;
  auto& ids = it->second;
  auto pos = std::find(ids.begin(), ids.end(), id);
  if (pos != ids.end()) {
    *pos = ids.back();
    ids.pop_back();
  }
  // Empty buckets go, so the grid holds only cells with pending points (bounded memory).
  if (ids.empty()) buckets_.erase(it);
}

void FootprintCollector::expire(double travelled) {
  while (!queue_.empty() && (queue_.front().done || travelled - queue_.front().travelled > config_.horizon))
    stats_.expired += dropFront();
}

int FootprintCollector::dropFront() {
  const Pending& q = queue_.front();
  const bool pending = !q.done;
  if (pending) removeFromBucket(q.cell, front_id_);
  queue_.pop_front();
  ++front_id_;
  return pending ? 1 : 0;
}

void FootprintCollector::finish() {
  while (!queue_.empty()) stats_.expired += dropFront();
  stats_.pending = 0;
  std::sort(samples_.begin(), samples_.end(), [](const Sample& a, const Sample& b) {
    if (a.source != b.source) return a.source < b.source;
    if (a.stamp_ns != b.stamp_ns) return a.stamp_ns < b.stamp_ns;
    return a.bin < b.bin;
  });
}

}  // namespace tread
