#include "tread/core/Attitude.hpp"

#include <cmath>

#include "tread/core/MountPose.hpp"

namespace tread {

bool isUsableQuaternion(double x, double y, double z, double w) {
  const double n2 = x * x + y * y + z * z + w * w;
  return std::isfinite(n2) && std::abs(n2 - 1.0) <= 0.05;
}

std::optional<Attitude> attitudeFromQuaternion(double x, double y, double z, double w) {
  if (!isUsableQuaternion(x, y, z, w)) return std::nullopt;
  const Eigen::Quaterniond q(w, x, y, z);
  const Eigen::Vector3d rpy = rollPitchYaw(q.normalized().toRotationMatrix());
  return Attitude{rpy.x(), rpy.y()};
}

double yawFromQuaternion(double x, double y, double z, double w) {
  return std::atan2(2.0 * (w * z + x * y), w * w + x * x - y * y - z * z);
}

}  // namespace tread
