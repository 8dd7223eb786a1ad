#include "tread/core/PoseTrack.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace tread {

Eigen::Isometry2d PlanarPose::transform() const {
  Eigen::Isometry2d t = Eigen::Isometry2d::Identity();
  t.linear() = Eigen::Rotation2Dd(yaw).toRotationMatrix();
  t.translation() = Eigen::Vector2d(x, y);
  return t;
}

bool isFinitePose(const PlanarPose& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw);
}

PlanarPose interpolatePose(const PlanarPose& a, const PlanarPose& b, double u) {
  const double dyaw = std::remainder(b.yaw - a.yaw, 2.0 * std::numbers::pi);
  return PlanarPose{
      a.stamp_ns + static_cast<int64_t>(std::llround(u * static_cast<double>(b.stamp_ns - a.stamp_ns))),
      a.x + u * (b.x - a.x), a.y + u * (b.y - a.y), std::remainder(a.yaw + u * dyaw, 2.0 * std::numbers::pi)};
}

PoseTrack::PoseTrack(int64_t window_ns, size_t max_poses)
    : window_ns_(std::max<int64_t>(window_ns, 0)), max_poses_(std::max<size_t>(max_poses, 2)) {}

PoseTrack PoseTrack::unbounded() {
  return PoseTrack(std::numeric_limits<int64_t>::max(), std::numeric_limits<size_t>::max());
}

void PoseTrack::add(const PlanarPose& p) {
  if (!isFinitePose(p)) {
    ++dropped_not_finite_;
    return;
  }
  if (!poses_.empty() && p.stamp_ns < poses_.back().stamp_ns) {
    ++dropped_out_of_order_;
    return;
  }
  const double d = poses_.empty() ? 0.0 : std::hypot(p.x - poses_.back().x, p.y - poses_.back().y);
  cumulative_.push_back(poses_.empty() ? 0.0 : cumulative_.back() + d);
  poses_.push_back(p);
  expire();
}

void PoseTrack::expire() {
  // Keep two poses at least, so that the newest segment can still be interpolated and extrapolated.
  const int64_t newest = poses_.back().stamp_ns;
  while (poses_.size() > 2 && (poses_.size() > max_poses_ || newest - poses_[1].stamp_ns > window_ns_)) {
    poses_.pop_front();
    cumulative_.pop_front();
    ++expired_;
  }
}

namespace {
size_t upperIndex(const std::deque<PlanarPose>& poses, int64_t t) {
  auto it = std::upper_bound(poses.begin(), poses.end(), t,
                             [](int64_t v, const PlanarPose& p) { return v < p.stamp_ns; });
  return static_cast<size_t>(it - poses.begin());
}

PlanarPose interpolate(const PlanarPose& a, const PlanarPose& b, int64_t t) {
  const double span = static_cast<double>(b.stamp_ns - a.stamp_ns);
  PlanarPose p = interpolatePose(a, b, span > 0 ? static_cast<double>(t - a.stamp_ns) / span : 0.0);
  p.stamp_ns = t;  // exact, not rounded through u
  return p;
}
}  // namespace

std::optional<PlanarPose> PoseTrack::at(int64_t t, int64_t max_extrapolation_ns) const {
  if (poses_.empty()) return std::nullopt;
  if (t < poses_.front().stamp_ns - max_extrapolation_ns || t > poses_.back().stamp_ns + max_extrapolation_ns)
    return std::nullopt;
  if (t <= poses_.front().stamp_ns)
    return PlanarPose{t, poses_.front().x, poses_.front().y, poses_.front().yaw};
  if (t >= poses_.back().stamp_ns) return PlanarPose{t, poses_.back().x, poses_.back().y, poses_.back().yaw};
  const size_t j = upperIndex(poses_, t);
  return interpolate(poses_[j - 1], poses_[j], t);
}

std::optional<PlanarPose> PoseTrack::predict(int64_t t, int64_t max_extrapolation_ns) const {
  if (poses_.empty()) return std::nullopt;
  if (t <= poses_.back().stamp_ns || poses_.size() < 2) return at(t, max_extrapolation_ns);
  if (t > poses_.back().stamp_ns + max_extrapolation_ns) return std::nullopt;
  const PlanarPose& a = poses_[poses_.size() - 2];
  const PlanarPose& b = poses_.back();
  if (b.stamp_ns <= a.stamp_ns) return PlanarPose{t, b.x, b.y, b.yaw};
  return interpolate(a, b, t);  // u > 1: constant velocity along the last segment
}

double PoseTrack::distanceAt(int64_t t) const {
  if (poses_.empty()) return 0.0;
  if (t <= poses_.front().stamp_ns) return cumulative_.front();
  if (t >= poses_.back().stamp_ns) return cumulative_.back();
  const size_t j = upperIndex(poses_, t);
  const PlanarPose& a = poses_[j - 1];
  const PlanarPose& b = poses_[j];
  const double span = static_cast<double>(b.stamp_ns - a.stamp_ns);
  const double u = span > 0 ? static_cast<double>(t - a.stamp_ns) / span : 0.0;
  return cumulative_[j - 1] + u * (cumulative_[j] - cumulative_[j - 1]);
}

}  // namespace tread
