#include "tread/io/MessageConversion.hpp"

#include <limits>

#include "tread/core/Attitude.hpp"

namespace tread {

ImuSample toImuSample(const ImuMessage& msg, int64_t fallback_stamp_ns) {
  ImuSample s;
  s.stamp_ns = msg.stamp_ns != 0 ? msg.stamp_ns : fallback_stamp_ns;
  // sensor_msgs/Imu: element 0 of a covariance set to -1 says the driver has no such estimate and the field
  // is to be ignored. A ROS 2 message's quaternion starts as the identity, so such a driver's orientation
  // reads as level unless the marker is honoured.
  const auto& q = msg.orientation;
  if (msg.orientation_covariance[0] != kImuFieldUnavailable)
    s.attitude = attitudeFromQuaternion(q[0], q[1], q[2], q[3]);
  if (msg.angular_velocity_covariance[0] != kImuFieldUnavailable)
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
