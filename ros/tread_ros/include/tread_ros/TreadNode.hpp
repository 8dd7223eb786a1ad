#pragma once
/// @file TreadNode.hpp
/// tread_node: the ROS 2 face of tread's runtime (doc/ros.md). Thin on purpose: it reads its parameters,
/// builds the classifier with tread::makeClassifier (the files `tread classify` reads), converts each message
/// with tread_ros/MessageConverter.hpp, hands it to a tread::ClassifierSession and publishes what the session
/// emits. Everything else is in the tested library: tests/runtime/ClassifierSessionTest.cpp replays bags
/// through the same session calls and compares with `tread classify --map-out` byte for byte, and
/// tests/runtime/TreadNodeTest.cpp builds this class against a test double of rclcpp (tests/ros_double/).

#include <memory>

#include <nav_msgs/msg/occupancy_grid.hpp>
#include <nav_msgs/msg/odometry.hpp>
#include <rclcpp/rclcpp.hpp>
#include <sensor_msgs/msg/imu.hpp>
#include <sensor_msgs/msg/laser_scan.hpp>
#include <sensor_msgs/msg/point_cloud2.hpp>
#include <std_srvs/srv/trigger.hpp>

#include "tread/runtime/ClassifierSession.hpp"
#include "tread/runtime/ClassifierSetup.hpp"
#include "tread_ros/LogLimiter.hpp"

namespace tread_ros {

/// The node: parameters -> tread::makeClassifier -> tread::ClassifierSession; subscriptions in, grid and
/// labelled cloud out, and the `~/save_map` service.
class TreadNode : public rclcpp::Node {
 public:
  /// Reads the parameters (config/tread.yaml lists them) and loads every file they name.
  /// @throw std::runtime_error with one line naming the bad parameter or file.
  explicit TreadNode(const rclcpp::NodeOptions& options);
  /// Logs the run's counts (scans, rejected scans, messages in and out, health, 3D input).
  ~TreadNode() override;

 private:
  tread::ClassifierSetup setup_;
  std::unique_ptr<tread::ClassifierSession> session_;
  rclcpp::Publisher<nav_msgs::msg::OccupancyGrid>::SharedPtr grid_pub_;
  rclcpp::Publisher<sensor_msgs::msg::PointCloud2>::SharedPtr cloud_pub_;
  rclcpp::Subscription<sensor_msgs::msg::LaserScan>::SharedPtr scan_sub_;
  rclcpp::Subscription<sensor_msgs::msg::Imu>::SharedPtr imu_sub_;
  rclcpp::Subscription<nav_msgs::msg::Odometry>::SharedPtr odom_sub_;
  rclcpp::Subscription<sensor_msgs::msg::PointCloud2>::SharedPtr points_sub_;
  rclcpp::Service<std_srvs::srv::Trigger>::SharedPtr save_map_srv_;
  /// Queue depth of the IMU and odometry subscriptions (doc/ros.md, "QoS").
  static constexpr size_t kFastQueueDepth = 100;
  LogLimiter repeated_stamp_log_, scan_error_log_;
  bool odom_frame_checked_ = false;  ///< the first odometry's frame was compared with odom_frame
};

}  // namespace tread_ros
