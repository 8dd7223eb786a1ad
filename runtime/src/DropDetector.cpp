#include "tread/runtime/DropDetector.hpp"

#include <cmath>
#include <limits>

#include "tread/core/ScanProjector.hpp"

namespace tread {

DropDetector::DropDetector(const SensorModel& sensor, const MountPose& mount, DropParams params)
    : params_(params) {
  ScanProjector projector(sensor);
  projector.setMount(mount);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double reach = params_.max_range_fraction * sensor.rangeMax();
  floor_.assign(static_cast<size_t>(sensor.beamCount()), Eigen::Vector3d::Constant(nan));
  for (int b = 0; b < sensor.beamCount(); ++b) {
    const Eigen::Vector3d origin = projector.mountFramePoint(b, 0.0, 0.0);
    const Eigen::Vector3d dir = projector.mountFramePoint(b, 1.0, 0.0) - origin;
    if (!(dir.z() < 0.0) || !(origin.z() > 0.0)) continue;  // the beam never meets the floor
    const double t = -origin.z() / dir.z();
    if (t <= reach) floor_[static_cast<size_t>(b)] = origin + t * dir;
  }
}

void DropDetector::detect(const ScanResult& scan, std::vector<Eigen::Vector2d>& drops) const {
  drops.clear();
  if (!params_.enabled || !scan.has_pose) return;
  const Eigen::Isometry2d to_odom = scan.pose.transform();
  const int n = std::min(scan.size(), static_cast<int>(floor_.size()));
  for (int b = 0; b < n; ++b) {
    const Eigen::Vector3d& f = floor_[static_cast<size_t>(b)];
    if (!std::isfinite(f.x())) continue;
    const BeamFault fault = scan.binned.fault[static_cast<size_t>(b)];
    // No return at all where the floor should answer: NaN, +-inf, 0 / below range_min (drivers' "no echo")
    // or beyond range_max. Self-masked and unbinned bins say nothing about the floor.
    const bool missing = fault == BeamFault::NotANumber || fault == BeamFault::Infinite ||
                         fault == BeamFault::BelowMin || fault == BeamFault::AboveMax;
    const bool below = fault == BeamFault::None && scan.points.valid[static_cast<size_t>(b)] &&
                       scan.points.height[static_cast<size_t>(b)] < -params_.min_depth;
    if (missing || below) drops.push_back(to_odom * Eigen::Vector2d(f.x(), f.y()));
  }
}

}  // namespace tread
