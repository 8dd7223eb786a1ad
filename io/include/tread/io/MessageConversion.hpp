#pragma once
/// @file MessageConversion.hpp
/// The converter between decoded ROS 2 messages (RosMessages.hpp) and the core's value types, like
/// grid_map_ros's converter: the libraries above io see only ImuSample, OdometrySample and LaserScan.

#include <cstdint>

#include "tread/core/ImuSample.hpp"
#include "tread/core/OdometrySample.hpp"
#include "tread/io/RosMessages.hpp"

namespace tread {

/// The value of element 0 of an Imu covariance that marks the field as not provided (sensor_msgs/Imu.msg).
inline constexpr double kImuFieldUnavailable = -1.0;

/// An Imu message as a sample. The attitude is std::nullopt for an invalid (e.g. all-zero) quaternion or an
/// orientation marked unavailable (orientation_covariance[0] = -1); an angular velocity marked unavailable
/// (angular_velocity_covariance[0] = -1) is zero, no rotation.
/// @param fallback_stamp_ns used when the header stamp is 0 (drivers without a clock): the log time.
ImuSample toImuSample(const ImuMessage& msg, int64_t fallback_stamp_ns = 0);
/// An Odometry message as a planar sample (yaw of the orientation; x forward velocity, z yaw rate). An
/// orientation that is no unit quaternion (isUsableQuaternion) gives a NaN yaw: PoseTrack drops such a pose.
/// @param fallback_stamp_ns used when the header stamp is 0: the log time.
OdometrySample toOdometrySample(const OdometryMessage& msg, int64_t fallback_stamp_ns = 0);

}  // namespace tread
