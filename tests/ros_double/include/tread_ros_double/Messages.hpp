#pragma once
/// @file Messages.hpp
/// The ROS 2 message and service types tread_node uses, as rosidl generates them for C++
/// (ros2/common_interfaces and ros2/rcl_interfaces definitions): the same namespaces, field names, field
/// types (fixed arrays as std::array, sequences as std::vector), default values, SharedPtr / ConstSharedPtr
/// aliases and operator==. Part of the rclcpp test double (tests/ros_double/README.md): what lets CI compile
/// and drive the node where ROS 2 is not installed. Not a ROS 2 implementation.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

/// The aliases every rosidl message class carries.
#define TREAD_ROS_DOUBLE_MESSAGE(Type)                \
  using SharedPtr = std::shared_ptr<Type>;            \
  using ConstSharedPtr = std::shared_ptr<const Type>; \
  bool operator==(const Type&) const = default

namespace builtin_interfaces::msg {
struct Time {
  int32_t sec = 0;
  uint32_t nanosec = 0;
  TREAD_ROS_DOUBLE_MESSAGE(Time);
};
}  // namespace builtin_interfaces::msg

namespace std_msgs::msg {
struct Header {
  builtin_interfaces::msg::Time stamp;
  std::string frame_id;
  TREAD_ROS_DOUBLE_MESSAGE(Header);
};
}  // namespace std_msgs::msg

namespace geometry_msgs::msg {
struct Quaternion {
  double x = 0.0, y = 0.0, z = 0.0, w = 1.0;  // geometry_msgs/Quaternion.msg: "float64 w 1"
  TREAD_ROS_DOUBLE_MESSAGE(Quaternion);
};
struct Vector3 {
  double x = 0.0, y = 0.0, z = 0.0;
  TREAD_ROS_DOUBLE_MESSAGE(Vector3);
};
struct Point {
  double x = 0.0, y = 0.0, z = 0.0;
  TREAD_ROS_DOUBLE_MESSAGE(Point);
};
struct Pose {
  Point position;
  Quaternion orientation;
  TREAD_ROS_DOUBLE_MESSAGE(Pose);
};
struct PoseWithCovariance {
  Pose pose;
  std::array<double, 36> covariance{};
  TREAD_ROS_DOUBLE_MESSAGE(PoseWithCovariance);
};
struct Twist {
  Vector3 linear, angular;
  TREAD_ROS_DOUBLE_MESSAGE(Twist);
};
struct TwistWithCovariance {
  Twist twist;
  std::array<double, 36> covariance{};
  TREAD_ROS_DOUBLE_MESSAGE(TwistWithCovariance);
};
}  // namespace geometry_msgs::msg

namespace sensor_msgs::msg {
struct LaserScan {
  std_msgs::msg::Header header;
  float angle_min = 0.0f, angle_max = 0.0f, angle_increment = 0.0f, time_increment = 0.0f, scan_time = 0.0f,
        range_min = 0.0f, range_max = 0.0f;
  std::vector<float> ranges, intensities;
  TREAD_ROS_DOUBLE_MESSAGE(LaserScan);
};
struct Imu {
  std_msgs::msg::Header header;
  geometry_msgs::msg::Quaternion orientation;
  std::array<double, 9> orientation_covariance{};
  geometry_msgs::msg::Vector3 angular_velocity;
  std::array<double, 9> angular_velocity_covariance{};
  geometry_msgs::msg::Vector3 linear_acceleration;
  std::array<double, 9> linear_acceleration_covariance{};
  TREAD_ROS_DOUBLE_MESSAGE(Imu);
};
struct PointField {
  static constexpr uint8_t INT8 = 1, UINT8 = 2, INT16 = 3, UINT16 = 4, INT32 = 5, UINT32 = 6, FLOAT32 = 7,
                           FLOAT64 = 8;
  std::string name;
  uint32_t offset = 0;
  uint8_t datatype = 0;
  uint32_t count = 0;
  TREAD_ROS_DOUBLE_MESSAGE(PointField);
};
struct PointCloud2 {
  std_msgs::msg::Header header;
  uint32_t height = 0, width = 0;
  std::vector<PointField> fields;
  bool is_bigendian = false;
  uint32_t point_step = 0, row_step = 0;
  std::vector<uint8_t> data;
  bool is_dense = false;
  TREAD_ROS_DOUBLE_MESSAGE(PointCloud2);
};
}  // namespace sensor_msgs::msg

namespace nav_msgs::msg {
struct Odometry {
  std_msgs::msg::Header header;
  std::string child_frame_id;
  geometry_msgs::msg::PoseWithCovariance pose;
  geometry_msgs::msg::TwistWithCovariance twist;
  TREAD_ROS_DOUBLE_MESSAGE(Odometry);
};
struct MapMetaData {
  builtin_interfaces::msg::Time map_load_time;
  float resolution = 0.0f;
  uint32_t width = 0, height = 0;
  geometry_msgs::msg::Pose origin;
  TREAD_ROS_DOUBLE_MESSAGE(MapMetaData);
};
struct OccupancyGrid {
  std_msgs::msg::Header header;
  MapMetaData info;
  std::vector<int8_t> data;
  TREAD_ROS_DOUBLE_MESSAGE(OccupancyGrid);
};
}  // namespace nav_msgs::msg

namespace std_srvs::srv {
/// std_srvs/srv/Trigger: an empty request ("---", rosidl adds a placeholder member) and {success, message}.
struct Trigger {
  struct Request {
    uint8_t structure_needs_at_least_one_member = 0;
    TREAD_ROS_DOUBLE_MESSAGE(Request);
  };
  struct Response {
    bool success = false;
    std::string message;
    TREAD_ROS_DOUBLE_MESSAGE(Response);
  };
};
}  // namespace std_srvs::srv

#undef TREAD_ROS_DOUBLE_MESSAGE
