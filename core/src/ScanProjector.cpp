#include "tread/core/ScanProjector.hpp"

#include <limits>
#include <stdexcept>
#include <string>

namespace tread {

ScanProjector::ScanProjector(const SensorModel& sensor) : sensor_(&sensor) {
  setMount(sensor.mount());
}

void ScanProjector::setMount(const MountPose& mount) {
  mount_ = mount;
  dir_base_.resize(static_cast<size_t>(sensor_->beamCount()));
  const Eigen::Matrix3d r = mount.rotation();
  for (int i = 0; i < sensor_->beamCount(); ++i)
    dir_base_[static_cast<size_t>(i)] = r * sensor_->direction(i);
}

void ScanProjector::setRangeBias(std::vector<double> bias) {
  if (!bias.empty() && static_cast<int>(bias.size()) != sensor_->beamCount())
    throw std::invalid_argument("range bias has " + std::to_string(bias.size()) + " entries, sensor has " +
                                std::to_string(sensor_->beamCount()) + " beams");
  bias_ = std::move(bias);
}

void ScanProjector::project(const BinnedScan& scan, const std::optional<Attitude>& attitude,
                            BeamPoints& out) const {
  const int n = sensor_->beamCount();
  if (out.size() != n) out.reset(n);
  out.stamp_ns = scan.stamp_ns;
  const Eigen::Matrix3d a = attitude ? attitude->rotation() : Eigen::Matrix3d::Identity();
  const Eigen::Vector3d t = mount_.translation();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<size_t>(i);
    if (i >= scan.size() || !scan.valid(i)) {
      out.valid[ii] = 0;
      out.point[ii].setConstant(nan);
      out.height[ii] = nan;
      out.range[ii] = nan;
      continue;
    }
    const double l = scan.range[ii] - (bias_.empty() ? 0.0 : bias_[ii]);
    const Eigen::Vector3d p = a * (l * dir_base_[ii] + t);
    out.point[ii] = p.cast<float>();
    out.height[ii] = static_cast<float>(p.z());
    out.range[ii] = static_cast<float>(l);
    out.valid[ii] = 1;
  }
}

}  // namespace tread
