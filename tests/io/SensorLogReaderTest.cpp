// SensorLogReader / loadSensorLog: decoding scan, IMU and odometry topics of a bag.
#include "tread/io/SensorLog.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "TestData.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

BagTopic makeTopic(const std::string& name, const std::string& type) {
  BagTopic t;
  t.name = name;
  t.type = type;
  return t;
}

/// A small bag with a scan, an IMU under /imu/data and odometry, interleaved in time.
std::string makeBag(const test::TempDir& tmp) {
  const std::string path = (tmp / "bag").string();
  auto w = BagWriter::create(path, BagStorage::Mcap, "zstd");
  EXPECT_TRUE(w) << w.status().message();
  EXPECT_TRUE((*w)->addTopic(makeTopic("/scan", ros_types::kLaserScan)));
  EXPECT_TRUE((*w)->addTopic(makeTopic("/imu/data", ros_types::kImu)));
  EXPECT_TRUE((*w)->addTopic(makeTopic("/odom", ros_types::kOdometry)));
  EXPECT_TRUE((*w)->addTopic(makeTopic("/servo", ros_types::kInt32)));
  for (int i = 0; i < 3; ++i) {
    LaserScan s;
    s.stamp_ns = i * 100;
    s.ranges = {1.0f + i, 2.0f};
    EXPECT_TRUE((*w)->write({"/scan", i * 100, encodeLaserScan(s)}));
    ImuMessage imu;
    imu.orientation = {0, 0, 0, 1};
    imu.stamp_ns = i * 100 + 10;
    EXPECT_TRUE((*w)->write({"/imu/data", i * 100 + 10, encodeImu(imu)}));
    OdometryMessage od;
    od.position = {0.1 * i, 0, 0};
    EXPECT_TRUE((*w)->write({"/odom", i * 100 + 20, encodeOdometry(od)}));
    EXPECT_TRUE((*w)->write({"/servo", i * 100 + 30, encodeInt32(90)}));
  }
  EXPECT_TRUE((*w)->close());
  return path;
}

TEST(SensorLogReaderTest, DetectsImuAndOdometryTopicsAndDecodesInOrder) {
  test::TempDir tmp;
  const std::string path = makeBag(tmp);
  auto r = SensorLogReader::open(path, {});
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_EQ((*r)->imuTopic(), "/imu/data");
  EXPECT_EQ((*r)->odomTopic(), "/odom");
  EXPECT_EQ((*r)->scanCount(), 3);
  EXPECT_EQ((*r)->servoTopics(), std::vector<std::string>{"/servo (std_msgs/msg/Int32)"});
  SensorLogEvent ev;
  std::vector<SensorLogEvent::Kind> kinds;
  int64_t last = -1;
  while (*(*r)->next(ev)) {
    kinds.push_back(ev.kind);
    EXPECT_GE(ev.log_time_ns, last);
    last = ev.log_time_ns;
  }
  ASSERT_EQ(kinds.size(), 9u);  // the Int32 topic is skipped
  EXPECT_EQ(kinds[0], SensorLogEvent::Kind::Scan);
  EXPECT_EQ(kinds[1], SensorLogEvent::Kind::Imu);
  EXPECT_EQ(kinds[2], SensorLogEvent::Kind::Odometry);
  auto log = loadSensorLog(path, {});
  ASSERT_TRUE(log) << log.status().message();
  ASSERT_EQ(log->scans.size(), 3u);
  EXPECT_EQ(log->scans[2].ranges[0], 3.0f);
  EXPECT_EQ(log->imu.size(), 3u);
  ASSERT_EQ(log->odom.size(), 3u);
  EXPECT_DOUBLE_EQ(log->odom[2].position[0], 0.2);
}

TEST(SensorLogReaderTest, MissingScanTopicNamesTheBagAndItsTopics) {
  test::TempDir tmp;
  const std::string path = makeBag(tmp);
  SensorLogTopics t;
  t.scan = "/laser";
  auto r = SensorLogReader::open(path, t);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::BadInput);
  EXPECT_NE(r.status().message().find(path), std::string::npos);
  EXPECT_NE(r.status().message().find("/imu/data"), std::string::npos) << r.status().message();
}

TEST(SensorLogReaderTest, DecodingAnotherTypeAsScanIsAClearError) {
  test::TempDir tmp;
  const std::string path = makeBag(tmp);
  SensorLogTopics t;
  t.scan = "/servo";
  auto r = SensorLogReader::open(path, t);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::BadInput);
  EXPECT_NE(r.status().message().find("std_msgs/msg/Int32"), std::string::npos) << r.status().message();
}

TEST(SensorLogReaderTest, UndecodableScanNamesTopicAndMessageIndex) {
  test::TempDir tmp;
  const std::string path = (tmp / "bad").string();
  {
    auto w = BagWriter::create(path, BagStorage::Sqlite3);
    ASSERT_TRUE(w);
    ASSERT_TRUE((*w)->addTopic(makeTopic("/scan", ros_types::kLaserScan)));
    LaserScan s;
    s.ranges = {1.0f, 2.0f, 3.0f};
    auto good = encodeLaserScan(s);
    auto cut = good;
    cut.resize(cut.size() - 6);  // shorter than its declared ranges
    ASSERT_TRUE((*w)->write({"/scan", 1, good}));
    ASSERT_TRUE((*w)->write({"/scan", 2, cut}));
    ASSERT_TRUE((*w)->close());
  }
  auto r = SensorLogReader::open(path, {});
  ASSERT_TRUE(r) << r.status().message();
  SensorLogEvent ev;
  ASSERT_TRUE(*(*r)->next(ev));
  auto got = (*r)->next(ev);
  ASSERT_FALSE(got);
  EXPECT_EQ(got.status().code(), StatusCode::BadInput);
  EXPECT_NE(got.status().message().find("/scan message 1"), std::string::npos) << got.status().message();
}

TEST(SensorLogReaderTest, TurboslamBagsDecodeWithTheirImu) {
  TREAD_REQUIRE_SHARED_DATA("turboslam-tilted-rplidar");
  auto log = loadSensorLog(
      (test::sharedDataDir() / "turboslam-tilted-rplidar/lidar_imu_servo_ultrasonic").string(), {});
  ASSERT_TRUE(log) << log.status().message();
  EXPECT_EQ(log->scans.size(), 194u);
  EXPECT_EQ(log->imu.size(), 746u);
  EXPECT_TRUE(log->odom.empty());  // the README: no odometry in these bags
  // The servo that nods the scan plane, named in any case; a bag without one has none.
  auto servo = SensorLogReader::open(
      (test::sharedDataDir() / "turboslam-tilted-rplidar/lidar_servoAngle_2.5hz_5hz").string(), {});
  ASSERT_TRUE(servo) << servo.status().message();
  EXPECT_EQ((*servo)->servoTopics(), std::vector<std::string>{"/lidar_servo_angle (std_msgs/msg/Int32)"});
  auto fixed =
      SensorLogReader::open((test::sharedDataDir() / "turboslam-tilted-rplidar/lidar_scan").string(), {});
  ASSERT_TRUE(fixed) << fixed.status().message();
  EXPECT_TRUE((*fixed)->servoTopics().empty());
}

}  // namespace
}  // namespace tread
