#include "tread/io/MessageConversion.hpp"

#include <limits>

#include "tread/core/Attitude.hpp"

namespace tread {

ImuSample toImuSample(const ImuMessage& msg, int64_t fallback_stamp_ns) {
  ImuSample s;
  s.stamp_ns = msg.stamp_ns != 0 ? msg.stamp_ns : fallback_stamp_ns;
  const auto& q = msg.orientation;
  s.attitude = attitudeFromQuaternion(q[0], q[1], q[2], q[3]);
  s.angular_velocity = {msg.angular_velocity[0], msg.angular_velocity[1], msg.angular_velocity[2]};
  return s;
}

OdometrySample toOdometrySample(const OdometryMessage& msg, int64_t fallback_stamp_ns) {
  OdometrySample s;
  s.pose.stamp_ns = msg.stamp_ns != 0 ? msg.stamp_ns : fallback_stamp_ns;
  s.pose.x = msg.position[0];
  s.pose.y = msg.position[1];
  const auto& q = msg.orientation;
  // An orientation that is no rotation (a driver's zeros) has no yaw: NaN, which PoseTrack drops and counts.
  s.pose.yaw = isUsableQuaternion(q[0], q[1], q[2], q[3]) ? yawFromQuaternion(q[0], q[1], q[2], q[3])
                                                          : std::numeric_limits<double>::quiet_NaN();
  s.linear_velocity = msg.linear_velocity[0];
  s.angular_velocity = msg.angular_velocity[2];
  return s;
}

}  // namespace tread
