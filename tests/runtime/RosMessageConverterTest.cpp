// The ROS 2 node's message converter (ros/tread_ros/include/tread_ros/MessageConverter.hpp), instantiated
// with the message types of the rclcpp test double (tests/ros_double/: the field names and types rosidl
// generates for C++ from ros2/common_interfaces), so it is compiled and tested without ROS.
#include "tread_ros/MessageConverter.hpp"

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <nav_msgs/msg/occupancy_grid.hpp>
#include <sensor_msgs/msg/point_cloud2.hpp>

#include "RosMessagesFromLog.hpp"
#include "TestData.hpp"
#include "tread/io/SensorLog.hpp"

namespace tread {
namespace {

TEST(RosMessageConverter, TimesConvertBothWaysAlsoBeforeTheEpoch) {
  builtin_interfaces::msg::Time t;
  for (int64_t ns :
       {int64_t{0}, int64_t{1}, int64_t{1'700'000'000'123'456'789}, int64_t{-1}, int64_t{-1'500'000'000}}) {
    tread_ros::toRosTime(ns, t);
    EXPECT_LT(t.nanosec, 1'000'000'000u) << ns;
    EXPECT_EQ(tread_ros::toNanoseconds(t), ns);
  }
  tread_ros::toRosTime(-1, t);
  EXPECT_EQ(t.sec, -1);
  EXPECT_EQ(t.nanosec, 999'999'999u);
}

TEST(RosMessageConverter, LaserScanImuAndOdometryKeepEveryField) {
  sensor_msgs::msg::LaserScan scan;
  scan.header.stamp = {12, 500};
  scan.header.frame_id = "laser";
  scan.angle_min = -1.5f;
  scan.angle_max = 1.5f;
  scan.angle_increment = 0.5f;
  scan.time_increment = 1e-4f;
  scan.scan_time = 0.1f;
  scan.range_min = 0.05f;
  scan.range_max = 20.0f;
  scan.ranges = {1.0f, std::numeric_limits<float>::infinity(), 0.0f, 2.5f, 3.0f, 4.0f, 5.0f};
  scan.intensities = {10, 20, 30, 40, 50, 60, 70};
  const LaserScan s = tread_ros::laserScanFromRos(scan);
  EXPECT_EQ(s.stamp_ns, 12'000'000'500);
  EXPECT_EQ(s.frame_id, "laser");
  EXPECT_EQ(s.angle_min, -1.5f);
  EXPECT_EQ(s.angle_max, 1.5f);
  EXPECT_EQ(s.angle_increment, 0.5f);
  EXPECT_EQ(s.time_increment, 1e-4f);
  EXPECT_EQ(s.scan_time, 0.1f);
  EXPECT_EQ(s.range_min, 0.05f);
  EXPECT_EQ(s.range_max, 20.0f);
  EXPECT_EQ(s.ranges, scan.ranges);
  EXPECT_EQ(s.intensities, scan.intensities);
  // The converted scan encodes to the bytes rosbag2 would store for it: what a bag replay decodes.
  auto decoded = decodeLaserScan(encodeLaserScan(s));
  ASSERT_TRUE(decoded) << decoded.status().message();
  EXPECT_EQ(decoded->ranges.size(), 7u);

  sensor_msgs::msg::Imu imu;
  imu.header.stamp = {3, 7};
  imu.header.frame_id = "imu";
  imu.orientation = {0.1, 0.2, 0.3, 0.9};
  imu.angular_velocity = {1, 2, 3};
  imu.linear_acceleration = {0, 0, 9.81};
  for (size_t i = 0; i < 9; ++i) {
    imu.orientation_covariance[i] = static_cast<double>(i);
    imu.angular_velocity_covariance[i] = 10.0 + static_cast<double>(i);
    imu.linear_acceleration_covariance[i] = 20.0 + static_cast<double>(i);
  }
  const ImuMessage m = tread_ros::imuFromRos(imu);
  EXPECT_EQ(m.stamp_ns, 3'000'000'007);
  EXPECT_EQ(m.frame_id, "imu");
  EXPECT_EQ(m.orientation, (std::array<double, 4>{0.1, 0.2, 0.3, 0.9})) << "x, y, z, w";
  EXPECT_EQ(m.angular_velocity, (std::array<double, 3>{1, 2, 3}));
  EXPECT_EQ(m.linear_acceleration, (std::array<double, 3>{0, 0, 9.81}));
  EXPECT_EQ(m.orientation_covariance, imu.orientation_covariance);
  EXPECT_EQ(m.angular_velocity_covariance, imu.angular_velocity_covariance);
  EXPECT_EQ(m.linear_acceleration_covariance, imu.linear_acceleration_covariance);

  nav_msgs::msg::Odometry odom;
  odom.header.stamp = {5, 0};
  odom.header.frame_id = "odom";
  odom.child_frame_id = "base_link";
  odom.pose.pose.position = {1, 2, 3};
  odom.pose.pose.orientation = {0, 0, std::sin(0.25), std::cos(0.25)};
  odom.twist.twist.linear = {0.4, 0.1, 0};
  odom.twist.twist.angular = {0, 0, 0.2};
  for (size_t i = 0; i < 36; ++i) {
    odom.pose.covariance[i] = static_cast<double>(i);
    odom.twist.covariance[i] = -static_cast<double>(i);
  }
  const OdometryMessage o = tread_ros::odometryFromRos(odom);
  EXPECT_EQ(o.stamp_ns, 5'000'000'000);
  EXPECT_EQ(o.frame_id, "odom");
  EXPECT_EQ(o.child_frame_id, "base_link");
  EXPECT_EQ(o.position, (std::array<double, 3>{1, 2, 3}));
  EXPECT_EQ(o.orientation[2], std::sin(0.25));
  EXPECT_EQ(o.orientation[3], std::cos(0.25));
  EXPECT_EQ(o.linear_velocity, (std::array<double, 3>{0.4, 0.1, 0}));
  EXPECT_EQ(o.angular_velocity, (std::array<double, 3>{0, 0, 0.2}));
  EXPECT_EQ(o.pose_covariance, odom.pose.covariance);
  EXPECT_EQ(o.twist_covariance, odom.twist.covariance);
}

TEST(RosMessageConverter, TheOutputsRoundTripByteForByte) {
  PointCloud2Message cloud;
  cloud.stamp_ns = 1'234'567'890'123;
  cloud.frame_id = "odom";
  cloud.height = 1;
  cloud.width = 2;
  cloud.fields = {{"x", 0, 7, 1}, {"label", 4, 2, 1}};
  cloud.point_step = 5;
  cloud.row_step = 10;
  cloud.data = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  cloud.is_dense = true;
  sensor_msgs::msg::PointCloud2 ros_cloud;
  ros_cloud.fields.resize(5);  // a reused message: its old fields must go
  tread_ros::toRos(cloud, ros_cloud);
  EXPECT_EQ(ros_cloud.header.stamp.sec, 1234);
  EXPECT_EQ(ros_cloud.header.stamp.nanosec, 567'890'123u);
  ASSERT_EQ(ros_cloud.fields.size(), 2u);
  EXPECT_EQ(ros_cloud.fields[1].name, "label");
  EXPECT_EQ(ros_cloud.fields[1].datatype, 2);
  EXPECT_EQ(ros_cloud.data, cloud.data);
  EXPECT_EQ(encodePointCloud2(tread_ros::pointCloudFromRos(ros_cloud)), encodePointCloud2(cloud));

  OccupancyGridMessage grid;
  grid.stamp_ns = 42'000'000'001;
  grid.map_load_time_ns = 41'000'000'000;
  grid.frame_id = "odom";
  grid.resolution = 0.05f;
  grid.width = 3;
  grid.height = 2;
  grid.origin_position = {-10.0, -9.5, 0.0};
  grid.origin_orientation = {0, 0, 0, 1};
  grid.data = {-1, 0, 50, 100, 0, -1};
  nav_msgs::msg::OccupancyGrid ros_grid;
  tread_ros::toRos(grid, ros_grid);
  EXPECT_EQ(ros_grid.header.frame_id, "odom");
  EXPECT_EQ(tread_ros::toNanoseconds(ros_grid.header.stamp), grid.stamp_ns);
  EXPECT_EQ(tread_ros::toNanoseconds(ros_grid.info.map_load_time), grid.map_load_time_ns);
  EXPECT_EQ(ros_grid.info.resolution, 0.05f);
  EXPECT_EQ(ros_grid.info.width, 3u);
  EXPECT_EQ(ros_grid.info.height, 2u);
  EXPECT_EQ(ros_grid.info.origin.position.x, -10.0);
  EXPECT_EQ(ros_grid.info.origin.position.y, -9.5);
  EXPECT_EQ(ros_grid.info.origin.orientation.w, 1.0);
  EXPECT_EQ(ros_grid.data, grid.data);
}

/// Every LaserScan, Imu and Odometry message of the bag, as a subscription would receive it and converted
/// back, encodes to the bytes of the decoded message: the node hands the session what a bag replay decodes.
void expectLosslessOnEveryMessage(const std::filesystem::path& bag, int64_t min_scans) {
  auto reader = SensorLogReader::open(bag.string(), SensorLogTopics{});
  ASSERT_TRUE(reader) << reader.status().message();
  SensorLogEvent ev;
  int64_t scans = 0, others = 0;
  for (;;) {
    auto more = (*reader)->next(ev);
    ASSERT_TRUE(more) << more.status().message();
    if (!*more) break;
    switch (ev.kind) {
      case SensorLogEvent::Kind::Scan:
        ASSERT_EQ(encodeLaserScan(tread_ros::laserScanFromRos(test::asRos(ev.scan))),
                  encodeLaserScan(ev.scan))
            << "scan message " << ev.message_index;
        ++scans;
        break;
      case SensorLogEvent::Kind::Imu:
        ASSERT_EQ(encodeImu(tread_ros::imuFromRos(test::asRos(ev.imu))), encodeImu(ev.imu))
            << "imu message " << ev.message_index;
        ++others;
        break;
      case SensorLogEvent::Kind::Odometry:
        ASSERT_EQ(encodeOdometry(tread_ros::odometryFromRos(test::asRos(ev.odom))), encodeOdometry(ev.odom))
            << "odometry message " << ev.message_index;
        ++others;
        break;
      case SensorLogEvent::Kind::Cloud:  // not asked for (SensorLogTopics::cloud is empty)
        ADD_FAILURE() << "a cloud without a cloud topic";
        break;
    }
  }
  EXPECT_GE(scans, min_scans);
  EXPECT_GT(others, 0);
}

TEST(RosMessageConverter, EveryMessageOfASimulatedBagArrivesUnchanged) {
  test::TempDir dir;
  test::shortHallScene(dir.path(), 2.0);
  auto sim = test::runTread("simulate --scene " + test::shellQuote(dir / "hall.yaml") + " --seed 2 --out " +
                            test::shellQuote(dir / "sim"));
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  expectLosslessOnEveryMessage(dir / "sim", 10);
}

TEST(RosMessageConverter, EveryMessageOfARealTurboslamBagArrivesUnchanged) {
  // Real RPLIDAR C1 scans: inf, zero and above-range_max ranges, empty scans, IMU quaternions of zero.
  const std::string name = "turboslam-tilted-rplidar/lidar_imu_servo_ultrasonic";
  TREAD_REQUIRE_SHARED_DATA(name);
  expectLosslessOnEveryMessage(test::sharedDataDir() / name, 194);
}

}  // namespace
}  // namespace tread
