#pragma once
/// @file RosMessagesFromLog.hpp
/// What a ROS 2 subscription would hand tread_node for a recorded message: the rosidl struct (here the rclcpp
/// test double's, tests/ros_double/), filled field by field from the decoded bag message, independently of
/// the converter under test (ros/tread_ros/include/tread_ros/MessageConverter.hpp).

#include <cstdint>

#include <nav_msgs/msg/odometry.hpp>
#include <sensor_msgs/msg/imu.hpp>
#include <sensor_msgs/msg/laser_scan.hpp>

#include "tread/core/LaserScan.hpp"
#include "tread/io/RosMessages.hpp"

namespace tread::test {

/// builtin_interfaces/Time of a stamp: nanosec in [0, 1e9), sec rounded down.
inline builtin_interfaces::msg::Time rosTime(int64_t ns) {
  builtin_interfaces::msg::Time t;
  t.sec = static_cast<int32_t>(ns >= 0 ? ns / 1'000'000'000 : (ns - 999'999'999) / 1'000'000'000);
  t.nanosec = static_cast<uint32_t>(ns - int64_t{t.sec} * 1'000'000'000);
  return t;
}

inline sensor_msgs::msg::LaserScan asRos(const LaserScan& s) {
  sensor_msgs::msg::LaserScan m;
  m.header.stamp = rosTime(s.stamp_ns);
  m.header.frame_id = s.frame_id;
  m.angle_min = s.angle_min;
  m.angle_max = s.angle_max;
  m.angle_increment = s.angle_increment;
  m.time_increment = s.time_increment;
  m.scan_time = s.scan_time;
  m.range_min = s.range_min;
  m.range_max = s.range_max;
  m.ranges = s.ranges;
  m.intensities = s.intensities;
  return m;
}

inline sensor_msgs::msg::Imu asRos(const ImuMessage& s) {
  sensor_msgs::msg::Imu m;
  m.header.stamp = rosTime(s.stamp_ns);
  m.header.frame_id = s.frame_id;
  m.orientation.x = s.orientation[0];
  m.orientation.y = s.orientation[1];
  m.orientation.z = s.orientation[2];
  m.orientation.w = s.orientation[3];
  m.orientation_covariance = s.orientation_covariance;
  m.angular_velocity.x = s.angular_velocity[0];
  m.angular_velocity.y = s.angular_velocity[1];
  m.angular_velocity.z = s.angular_velocity[2];
  m.angular_velocity_covariance = s.angular_velocity_covariance;
  m.linear_acceleration.x = s.linear_acceleration[0];
  m.linear_acceleration.y = s.linear_acceleration[1];
  m.linear_acceleration.z = s.linear_acceleration[2];
  m.linear_acceleration_covariance = s.linear_acceleration_covariance;
  return m;
}

inline nav_msgs::msg::Odometry asRos(const OdometryMessage& s) {
  nav_msgs::msg::Odometry m;
  m.header.stamp = rosTime(s.stamp_ns);
  m.header.frame_id = s.frame_id;
  m.child_frame_id = s.child_frame_id;
  auto& pose = m.pose.pose;
  pose.position.x = s.position[0];
  pose.position.y = s.position[1];
  pose.position.z = s.position[2];
  pose.orientation.x = s.orientation[0];
  pose.orientation.y = s.orientation[1];
  pose.orientation.z = s.orientation[2];
  pose.orientation.w = s.orientation[3];
  m.pose.covariance = s.pose_covariance;
  auto& twist = m.twist.twist;
  twist.linear.x = s.linear_velocity[0];
  twist.linear.y = s.linear_velocity[1];
  twist.linear.z = s.linear_velocity[2];
  twist.angular.x = s.angular_velocity[0];
  twist.angular.y = s.angular_velocity[1];
  twist.angular.z = s.angular_velocity[2];
  m.twist.covariance = s.twist_covariance;
  return m;
}

}  // namespace tread::test
