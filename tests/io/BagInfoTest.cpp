// ScanStatsAccumulator and inspectBag: beam counts and range faults.
#include "tread/io/BagInfo.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "TestData.hpp"
#include "tread/io/RosMessages.hpp"

namespace tread {
namespace {

TEST(ScanStatsAccumulatorTest, EachFaultIsCountedOnce) {
  LaserScan s;
  s.range_min = 0.15f;
  s.range_max = 10.0f;
  s.angle_increment = 0.01f;
  const float inf = std::numeric_limits<float>::infinity();
  s.ranges = {1.0f, std::numeric_limits<float>::quiet_NaN(), inf, -inf, -0.5f, 0.0f, 0.1f, 10.5f, 10.0f,
              0.15f};
  ScanStatsAccumulator acc;
  acc.add(s);
  LaserScan empty = s;
  empty.ranges.clear();
  empty.angle_increment = 0.02f;
  acc.add(empty);
  const ScanStats st = acc.finish();
  EXPECT_EQ(st.scans, 2);
  EXPECT_EQ(st.empty_scans, 1);
  EXPECT_EQ(st.ranges, 10);
  EXPECT_EQ(st.nan, 1);
  EXPECT_EQ(st.inf, 2);
  EXPECT_EQ(st.negative, 1);
  EXPECT_EQ(st.below_min, 2);  // 0.0 and 0.1
  EXPECT_EQ(st.above_max, 1);  // the limits themselves are valid
  EXPECT_EQ(st.invalid(), 7);
  EXPECT_DOUBLE_EQ(st.invalidFraction(), 0.7);
  EXPECT_EQ(st.beams_min, 0);
  EXPECT_EQ(st.beams_max, 10);
  EXPECT_EQ(st.distinct_increments, 2);
  // NaN angle steps are counted apart, once each, not as a new distinct value every time.
  ScanStatsAccumulator nans;
  LaserScan bad = s;
  bad.angle_increment = std::numeric_limits<float>::quiet_NaN();
  for (int k = 0; k < 5; ++k) nans.add(bad);
  nans.add(s);
  EXPECT_EQ(nans.finish().distinct_increments, 1);
  EXPECT_EQ(nans.finish().non_finite_increments, 5);
}

TEST(BagInfoTest, LidarScanFaultsMatchTheReadme) {
  TREAD_REQUIRE_SHARED_DATA("turboslam-tilted-rplidar");
  auto info = inspectBag((test::sharedDataDir() / "turboslam-tilted-rplidar/lidar_scan").string());
  ASSERT_TRUE(info) << info.status().message();
  ASSERT_EQ(info->topics.size(), 1u);
  ASSERT_TRUE(info->topics[0].scan);
  const ScanStats& s = *info->topics[0].scan;
  EXPECT_EQ(s.scans, 420);
  EXPECT_EQ(s.ranges, 302'400);
  EXPECT_EQ(s.inf, 51'513);
  EXPECT_EQ(s.nan, 0);
  EXPECT_EQ(s.beams_min, 720);
  EXPECT_EQ(s.beams_max, 720);
}

TEST(BagInfoTest, OtherDriverBagsMatchTheReadmeFaultRanges) {
  TREAD_REQUIRE_SHARED_DATA("turboslam-tilted-rplidar");
  int64_t max_increments = 0, max_beams = 0;
  for (const std::string name : {"lidar_imu_servo_ultrasonic", "lidar_servoAngle_2.5hz_5hz",
                                 "lidar_servoAngle_imu_3hz_8hz_8hz", "lidar_scan_microros"}) {
    auto info = inspectBag((test::sharedDataDir() / "turboslam-tilted-rplidar" / name).string(), "/scan");
    ASSERT_TRUE(info) << info.status().message();
    ASSERT_EQ(info->topics.size(), 1u);
    const ScanStats& s = *info->topics[0].scan;
    EXPECT_EQ(s.nan, 0) << name;
    EXPECT_EQ(s.inf, 0) << name;  // inf only in lidar_scan
    EXPECT_GE(s.above_max, 4'195) << name;
    EXPECT_LE(s.above_max, 5'209) << name;
    EXPECT_EQ(s.beams_median, 508) << name;
    EXPECT_GT(s.empty_scans, 0) << name;
    EXPECT_LE(s.empty_scans * 100, s.scans * 14) << name;  // up to 14 % of scans have no beams
    EXPECT_EQ(s.beams_min, 0) << name;
    // The empty scans are the ones whose angle_increment is not finite (the README's 29 values count that
    // non-finite value as one; they are counted apart here).
    EXPECT_EQ(s.non_finite_increments, s.empty_scans) << name;
    max_increments = std::max(max_increments, s.distinct_increments);
    max_beams = std::max(max_beams, s.beams_max);
  }
  EXPECT_EQ(max_increments, 28);
  EXPECT_EQ(max_beams, 598);
}

TEST(BagInfoTest, UnknownTypesAreListedAndTopicFilterChecksTheName) {
  TREAD_REQUIRE_SHARED_DATA("rosbag2-test-bags");
  const std::string bag = (test::sharedDataDir() / "rosbag2-test-bags/mcap/cdr_test").string();
  auto info = inspectBag(bag);
  ASSERT_TRUE(info) << info.status().message();
  ASSERT_EQ(info->topics.size(), 2u);
  EXPECT_EQ(info->message_count, 7);
  EXPECT_FALSE(info->topics[0].scan);
  EXPECT_GT(info->end_ns, info->start_ns);
  auto none = inspectBag(bag, "/scan");
  ASSERT_FALSE(none);
  EXPECT_EQ(none.status().code(), StatusCode::BadInput);
}

}  // namespace
}  // namespace tread
