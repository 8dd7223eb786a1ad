#pragma once
/// @file RosMessages.hpp
/// CDR (XCDR1, little-endian, as rosbag2 writes) encoding and decoding of the ROS 2 messages tread uses.
/// Decoders check every length against the payload and never read past it.

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "tread/core/LaserScan.hpp"
#include "tread/core/Status.hpp"

namespace tread {

/// sensor_msgs/msg/Imu
struct ImuMessage {
  int64_t stamp_ns = 0;
  std::string frame_id;
  std::array<double, 4> orientation{0, 0, 0, 0};  ///< x, y, z, w (all zero = no estimate)
  std::array<double, 9> orientation_covariance{};
  std::array<double, 3> angular_velocity{};
  std::array<double, 9> angular_velocity_covariance{};
  std::array<double, 3> linear_acceleration{};
  std::array<double, 9> linear_acceleration_covariance{};
};

/// nav_msgs/msg/Odometry
struct OdometryMessage {
  int64_t stamp_ns = 0;
  std::string frame_id;
  std::string child_frame_id;
  std::array<double, 3> position{};
  std::array<double, 4> orientation{0, 0, 0, 1};  ///< x, y, z, w
  std::array<double, 36> pose_covariance{};
  std::array<double, 3> linear_velocity{};
  std::array<double, 3> angular_velocity{};
  std::array<double, 36> twist_covariance{};
};

/// geometry_msgs/msg/TransformStamped
struct TransformMessage {
  int64_t stamp_ns = 0;
  std::string frame_id;
  std::string child_frame_id;
  std::array<double, 3> translation{};
  std::array<double, 4> rotation{0, 0, 0, 1};  ///< x, y, z, w
};

/// tf2_msgs/msg/TFMessage
struct TfMessage {
  std::vector<TransformMessage> transforms;
};

/// The datatype constants of sensor_msgs/msg/PointField.
namespace point_field {
inline constexpr uint8_t kInt8 = 1;
inline constexpr uint8_t kUint8 = 2;
inline constexpr uint8_t kInt16 = 3;
inline constexpr uint8_t kUint16 = 4;
inline constexpr uint8_t kInt32 = 5;
inline constexpr uint8_t kUint32 = 6;
inline constexpr uint8_t kFloat32 = 7;
inline constexpr uint8_t kFloat64 = 8;
}  // namespace point_field

/// sensor_msgs/msg/PointField
struct PointFieldMessage {
  std::string name;
  uint32_t offset = 0;
  uint8_t datatype = 0;  ///< a point_field constant
  uint32_t count = 1;
};

/// sensor_msgs/msg/PointCloud2
struct PointCloud2Message {
  int64_t stamp_ns = 0;
  std::string frame_id;
  uint32_t height = 0;
  uint32_t width = 0;
  std::vector<PointFieldMessage> fields;
  bool is_bigendian = false;
  uint32_t point_step = 0;
  uint32_t row_step = 0;
  std::vector<uint8_t> data;
  bool is_dense = false;
};

/// nav_msgs/msg/OccupancyGrid
struct OccupancyGridMessage {
  int64_t stamp_ns = 0;
  std::string frame_id;
  int64_t map_load_time_ns = 0;
  float resolution = 0.0f;  ///< [m/cell]
  uint32_t width = 0;
  uint32_t height = 0;
  std::array<double, 3> origin_position{};
  std::array<double, 4> origin_orientation{0, 0, 0, 1};
  std::vector<int8_t> data;  ///< row-major, -1 unknown, 0..100 occupancy
};

// CDR (XCDR1, little-endian encapsulation, as rosbag2 stores it) decoders and encoders, one pair per type.
/// Decodes a serialized sensor_msgs/msg/LaserScan.
/// @param cdr the message bytes, encapsulation header included.
/// @return the message, or BadInput ("CDR payload ...") when the bytes are shorter than their declared
///   lengths or the encapsulation is not little-endian CDR.
Expected<LaserScan> decodeLaserScan(std::span<const uint8_t> cdr);
/// Decodes a serialized sensor_msgs/msg/Imu.
/// @param cdr the message bytes, encapsulation header included.
/// @return the message, or BadInput ("CDR payload ...") when the bytes are shorter than their declared
///   lengths or the encapsulation is not little-endian CDR.
Expected<ImuMessage> decodeImu(std::span<const uint8_t> cdr);
/// Decodes a serialized nav_msgs/msg/Odometry.
/// @param cdr the message bytes, encapsulation header included.
/// @return the message, or BadInput ("CDR payload ...") when the bytes are shorter than their declared
///   lengths or the encapsulation is not little-endian CDR.
Expected<OdometryMessage> decodeOdometry(std::span<const uint8_t> cdr);
/// Decodes a serialized tf2_msgs/msg/TFMessage.
/// @param cdr the message bytes, encapsulation header included.
/// @return the message, or BadInput ("CDR payload ...") when the bytes are shorter than their declared
///   lengths or the encapsulation is not little-endian CDR.
Expected<TfMessage> decodeTf(std::span<const uint8_t> cdr);
/// Decodes a serialized std_msgs/msg/Int32.
/// @param cdr the message bytes, encapsulation header included.
/// @return the message, or BadInput ("CDR payload ...") when the bytes are shorter than their declared
///   lengths or the encapsulation is not little-endian CDR.
Expected<int32_t> decodeInt32(std::span<const uint8_t> cdr);
/// Decodes a serialized sensor_msgs/msg/PointCloud2.
/// @param cdr the message bytes, encapsulation header included.
/// @return the message, or BadInput ("CDR payload ...") when the bytes are shorter than their declared
///   lengths or the encapsulation is not little-endian CDR.
Expected<PointCloud2Message> decodePointCloud2(std::span<const uint8_t> cdr);
/// Decodes a serialized nav_msgs/msg/OccupancyGrid.
/// @param cdr the message bytes, encapsulation header included.
/// @return the message, or BadInput ("CDR payload ...") when the bytes are shorter than their declared
///   lengths or the encapsulation is not little-endian CDR.
Expected<OccupancyGridMessage> decodeOccupancyGrid(std::span<const uint8_t> cdr);

/// Serializes a sensor_msgs/msg/LaserScan as rosbag2 writes it. @param msg the message.
/// @return the bytes, encapsulation header included.
std::vector<uint8_t> encodeLaserScan(const LaserScan& msg);
/// Serializes a sensor_msgs/msg/Imu as rosbag2 writes it. @param msg the message.
/// @return the bytes, encapsulation header included.
std::vector<uint8_t> encodeImu(const ImuMessage& msg);
/// Serializes a nav_msgs/msg/Odometry as rosbag2 writes it. @param msg the message.
/// @return the bytes, encapsulation header included.
std::vector<uint8_t> encodeOdometry(const OdometryMessage& msg);
/// Serializes a tf2_msgs/msg/TFMessage as rosbag2 writes it. @param msg the message.
/// @return the bytes, encapsulation header included.
std::vector<uint8_t> encodeTf(const TfMessage& msg);
/// Serializes a std_msgs/msg/Int32 as rosbag2 writes it. @param value the message.
/// @return the bytes, encapsulation header included.
std::vector<uint8_t> encodeInt32(int32_t value);
/// Serializes a sensor_msgs/msg/PointCloud2 as rosbag2 writes it. @param msg the message.
/// @return the bytes, encapsulation header included.
std::vector<uint8_t> encodePointCloud2(const PointCloud2Message& msg);
/// Serializes a nav_msgs/msg/OccupancyGrid as rosbag2 writes it. @param msg the message.
/// @return the bytes, encapsulation header included.
std::vector<uint8_t> encodeOccupancyGrid(const OccupancyGridMessage& msg);

/// Type names as ROS 2 spells them ("sensor_msgs/msg/LaserScan", ...).
namespace ros_types {
inline constexpr const char* kLaserScan = "sensor_msgs/msg/LaserScan";
inline constexpr const char* kImu = "sensor_msgs/msg/Imu";
inline constexpr const char* kOdometry = "nav_msgs/msg/Odometry";
inline constexpr const char* kTf = "tf2_msgs/msg/TFMessage";
inline constexpr const char* kInt32 = "std_msgs/msg/Int32";
inline constexpr const char* kPointCloud2 = "sensor_msgs/msg/PointCloud2";
inline constexpr const char* kOccupancyGrid = "nav_msgs/msg/OccupancyGrid";
}  // namespace ros_types

}  // namespace tread
