#pragma once
/// @file MessageConverter.hpp
/// The converter between rclcpp's message types and tread's io structs (tread/io/RosMessages.hpp), like
/// grid_map_ros's converter. Templates over the message type, and no ROS header included: the node
/// instantiates them with sensor_msgs / nav_msgs types, and tests/runtime/RosMessageConverterTest.cpp with the
/// message types of the rclcpp test double (tests/ros_double/), so the converter is compiled and tested where
/// ROS is not installed (doc/ros.md).
///
/// Field names and types are the ROS 2 ones: std_msgs/Header {builtin_interfaces/Time stamp {int32 sec,
/// uint32 nanosec}, string frame_id}; sensor_msgs/LaserScan, Imu, PointCloud2, PointField; nav_msgs/Odometry,
/// OccupancyGrid, MapMetaData; geometry_msgs Quaternion, Vector3, Point, Pose, Twist and their
/// *WithCovariance.

#include <cstddef>
#include <cstdint>
#include <string>

#include "tread/core/LaserScan.hpp"
#include "tread/io/RosMessages.hpp"

namespace tread_ros {

inline constexpr int64_t kNanosecondsPerSecond = 1'000'000'000;

/// builtin_interfaces/Time as nanoseconds.
template <class RosTime>
int64_t toNanoseconds(const RosTime& time) {
  return static_cast<int64_t>(time.sec) * kNanosecondsPerSecond + static_cast<int64_t>(time.nanosec);
}

/// Nanoseconds as builtin_interfaces/Time: nanosec in [0, 1e9) also before the epoch (sec rounds down).
template <class RosTime>
void toRosTime(int64_t stamp_ns, RosTime& time) {
  int64_t sec = stamp_ns / kNanosecondsPerSecond;
  int64_t nanosec = stamp_ns % kNanosecondsPerSecond;
  if (nanosec < 0) {
    nanosec += kNanosecondsPerSecond;
    --sec;
  }
  time.sec = static_cast<decltype(time.sec)>(sec);
  time.nanosec = static_cast<decltype(time.nanosec)>(nanosec);
}

namespace detail {

template <class From, class To>
void copyArray(const From& from, To& to) {
  for (size_t i = 0; i < to.size() && i < from.size(); ++i) to[i] = from[i];
}

template <class RosHeader>
void toRosHeader(int64_t stamp_ns, const std::string& frame_id, RosHeader& header) {
  toRosTime(stamp_ns, header.stamp);
  header.frame_id = frame_id;
}

}  // namespace detail

/// sensor_msgs/LaserScan -> tread::LaserScan.
template <class RosLaserScan>
tread::LaserScan laserScanFromRos(const RosLaserScan& msg) {
  tread::LaserScan s;
  s.stamp_ns = toNanoseconds(msg.header.stamp);
  s.frame_id = msg.header.frame_id;
  s.angle_min = msg.angle_min;
  s.angle_max = msg.angle_max;
  s.angle_increment = msg.angle_increment;
  s.time_increment = msg.time_increment;
  s.scan_time = msg.scan_time;
  s.range_min = msg.range_min;
  s.range_max = msg.range_max;
  s.ranges.assign(msg.ranges.begin(), msg.ranges.end());
  s.intensities.assign(msg.intensities.begin(), msg.intensities.end());
  return s;
}

/// sensor_msgs/Imu -> tread::ImuMessage.
template <class RosImu>
tread::ImuMessage imuFromRos(const RosImu& msg) {
  tread::ImuMessage m;
  m.stamp_ns = toNanoseconds(msg.header.stamp);
  m.frame_id = msg.header.frame_id;
  m.orientation = {msg.orientation.x, msg.orientation.y, msg.orientation.z, msg.orientation.w};
  detail::copyArray(msg.orientation_covariance, m.orientation_covariance);
  m.angular_velocity = {msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z};
  detail::copyArray(msg.angular_velocity_covariance, m.angular_velocity_covariance);
  m.linear_acceleration = {msg.linear_acceleration.x, msg.linear_acceleration.y, msg.linear_acceleration.z};
  detail::copyArray(msg.linear_acceleration_covariance, m.linear_acceleration_covariance);
  return m;
}

/// nav_msgs/Odometry -> tread::OdometryMessage.
template <class RosOdometry>
tread::OdometryMessage odometryFromRos(const RosOdometry& msg) {
  tread::OdometryMessage m;
  m.stamp_ns = toNanoseconds(msg.header.stamp);
  m.frame_id = msg.header.frame_id;
  m.child_frame_id = msg.child_frame_id;
  const auto& pose = msg.pose.pose;
  m.position = {pose.position.x, pose.position.y, pose.position.z};
  m.orientation = {pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w};
  detail::copyArray(msg.pose.covariance, m.pose_covariance);
  const auto& twist = msg.twist.twist;
  m.linear_velocity = {twist.linear.x, twist.linear.y, twist.linear.z};
  m.angular_velocity = {twist.angular.x, twist.angular.y, twist.angular.z};
  detail::copyArray(msg.twist.covariance, m.twist_covariance);
  return m;
}

/// sensor_msgs/PointCloud2 -> tread::PointCloud2Message.
template <class RosPointCloud2>
tread::PointCloud2Message pointCloudFromRos(const RosPointCloud2& msg) {
  tread::PointCloud2Message m;
  m.stamp_ns = toNanoseconds(msg.header.stamp);
  m.frame_id = msg.header.frame_id;
  m.height = msg.height;
  m.width = msg.width;
  m.fields.reserve(msg.fields.size());
  for (const auto& f : msg.fields) m.fields.push_back({f.name, f.offset, f.datatype, f.count});
  m.is_bigendian = msg.is_bigendian;
  m.point_step = msg.point_step;
  m.row_step = msg.row_step;
  m.data.assign(msg.data.begin(), msg.data.end());
  m.is_dense = msg.is_dense;
  return m;
}

/// tread::PointCloud2Message (the labelled cloud) -> sensor_msgs/PointCloud2.
template <class RosPointCloud2>
void toRos(const tread::PointCloud2Message& cloud, RosPointCloud2& msg) {
  detail::toRosHeader(cloud.stamp_ns, cloud.frame_id, msg.header);
  msg.height = cloud.height;
  msg.width = cloud.width;
  msg.fields.clear();
  msg.fields.resize(cloud.fields.size());
  for (size_t i = 0; i < cloud.fields.size(); ++i) {
    msg.fields[i].name = cloud.fields[i].name;
    msg.fields[i].offset = cloud.fields[i].offset;
    msg.fields[i].datatype = cloud.fields[i].datatype;
    msg.fields[i].count = cloud.fields[i].count;
  }
  msg.is_bigendian = cloud.is_bigendian;
  msg.point_step = cloud.point_step;
  msg.row_step = cloud.row_step;
  msg.data.assign(cloud.data.begin(), cloud.data.end());
  msg.is_dense = cloud.is_dense;
}

/// tread::OccupancyGridMessage (the rolling obstacle grid) -> nav_msgs/OccupancyGrid.
template <class RosOccupancyGrid>
void toRos(const tread::OccupancyGridMessage& grid, RosOccupancyGrid& msg) {
  detail::toRosHeader(grid.stamp_ns, grid.frame_id, msg.header);
  toRosTime(grid.map_load_time_ns, msg.info.map_load_time);
  msg.info.resolution = grid.resolution;
  msg.info.width = grid.width;
  msg.info.height = grid.height;
  auto& origin = msg.info.origin;
  origin.position.x = grid.origin_position[0];
  origin.position.y = grid.origin_position[1];
  origin.position.z = grid.origin_position[2];
  origin.orientation.x = grid.origin_orientation[0];
  origin.orientation.y = grid.origin_orientation[1];
  origin.orientation.z = grid.origin_orientation[2];
  origin.orientation.w = grid.origin_orientation[3];
  msg.data.assign(grid.data.begin(), grid.data.end());
}

}  // namespace tread_ros
