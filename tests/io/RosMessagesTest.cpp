// CDR (XCDR1 little-endian) encoding and decoding of the ROS 2 messages in RosMessages.hpp.
#include "tread/io/RosMessages.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "tread/core/Limits.hpp"

namespace tread {
namespace {

template <typename T>
void put(std::vector<uint8_t>& b, T v) {
  const size_t at = b.size();
  b.resize(at + sizeof(T));
  std::memcpy(b.data() + at, &v, sizeof(T));
}
void pad(std::vector<uint8_t>& b, size_t align) {
  while ((b.size() - 4) % align != 0) b.push_back(0);
}

LaserScan sampleScan() {
  LaserScan s;
  s.stamp_ns = 1'700'000'000'123'456'789LL;
  s.frame_id = "laser";
  s.angle_min = -1.5f;
  s.angle_max = 1.5f;
  s.angle_increment = 0.01f;
  s.time_increment = 1e-4f;
  s.scan_time = 0.1f;
  s.range_min = 0.15f;
  s.range_max = 12.0f;
  s.ranges = {1.0f, std::numeric_limits<float>::infinity(), 0.0f, -1.0f, 20.0f};
  s.intensities = {10.0f, 0.0f, 5.0f, 1.0f, 2.0f};
  return s;
}

TEST(RosMessagesTest, Int32MatchesHandBuiltBytes) {
  const std::vector<uint8_t> want = {0x00, 0x01, 0x00, 0x00, 0xFE, 0xFF, 0xFF, 0xFF};
  EXPECT_EQ(encodeInt32(-2), want);
  auto v = decodeInt32(want);
  ASSERT_TRUE(v) << v.status().message();
  EXPECT_EQ(*v, -2);
}

TEST(RosMessagesTest, LaserScanMatchesHandBuiltBytesWithStringPadding) {
  // Header: stamp (int32 sec, uint32 nanosec), frame_id "ab" = length 3 incl. NUL, 'a' 'b' 0,
  // then one pad byte so the float32 fields start 4-aligned relative to the end of the encapsulation.
  std::vector<uint8_t> b = {0x00, 0x01, 0x00, 0x00};
  put<int32_t>(b, 1);
  put<uint32_t>(b, 2);
  put<uint32_t>(b, 3);
  b.insert(b.end(), {'a', 'b', 0});
  pad(b, 4);
  EXPECT_EQ(b.size(), 20u);
  for (float f : {-1.0f, 1.0f, 0.5f, 0.0f, 0.1f, 0.2f, 8.0f}) put(b, f);
  put<uint32_t>(b, 2);
  put(b, 1.25f);
  put(b, 2.5f);
  put<uint32_t>(b, 0);

  LaserScan s;
  s.stamp_ns = 1'000'000'002LL;
  s.frame_id = "ab";
  s.angle_min = -1.0f;
  s.angle_max = 1.0f;
  s.angle_increment = 0.5f;
  s.time_increment = 0.0f;
  s.scan_time = 0.1f;
  s.range_min = 0.2f;
  s.range_max = 8.0f;
  s.ranges = {1.25f, 2.5f};
  EXPECT_EQ(encodeLaserScan(s), b);
  auto d = decodeLaserScan(b);
  ASSERT_TRUE(d) << d.status().message();
  EXPECT_EQ(d->stamp_ns, s.stamp_ns);
  EXPECT_EQ(d->frame_id, "ab");
  EXPECT_EQ(d->ranges, s.ranges);
  EXPECT_TRUE(d->intensities.empty());
  EXPECT_FLOAT_EQ(d->range_max, 8.0f);
}

TEST(RosMessagesTest, ImuDoublesAreEightByteAlignedAfterTheHeader) {
  ImuMessage m;
  m.frame_id = "a";  // 8 (stamp) + 4 + 2 = 14 bytes, padded to 16 before the first float64
  m.orientation = {0.1, 0.2, 0.3, 0.9};
  const auto b = encodeImu(m);
  double x;
  std::memcpy(&x, b.data() + 4 + 16, sizeof(x));
  EXPECT_DOUBLE_EQ(x, 0.1);
  EXPECT_EQ(b.size(), 4u + 16u + (4 + 9 + 3 + 9 + 3 + 9) * 8u);
}

TEST(RosMessagesTest, LaserScanRoundTripKeepsFaultyRanges) {
  const LaserScan s = sampleScan();
  auto d = decodeLaserScan(encodeLaserScan(s));
  ASSERT_TRUE(d) << d.status().message();
  EXPECT_EQ(d->stamp_ns, s.stamp_ns);
  EXPECT_EQ(d->frame_id, s.frame_id);
  ASSERT_EQ(d->ranges.size(), s.ranges.size());
  EXPECT_TRUE(std::isinf(d->ranges[1]));
  EXPECT_EQ(d->ranges[3], -1.0f);
  EXPECT_EQ(d->intensities, s.intensities);
  EXPECT_EQ(d->angle_increment, s.angle_increment);
}

TEST(RosMessagesTest, ImuRoundTrip) {
  ImuMessage m;
  m.stamp_ns = -5;  // before the epoch: sec -1, nanosec 999999995
  m.frame_id = "imu_link";
  m.orientation = {0, 0, 0.7071, 0.7071};
  m.orientation_covariance[0] = 0.01;
  m.angular_velocity = {1, 2, 3};
  m.linear_acceleration = {0, 0, 9.81};
  m.linear_acceleration_covariance[8] = 0.5;
  auto d = decodeImu(encodeImu(m));
  ASSERT_TRUE(d) << d.status().message();
  EXPECT_EQ(d->stamp_ns, -5);
  EXPECT_EQ(d->frame_id, m.frame_id);
  EXPECT_EQ(d->orientation, m.orientation);
  EXPECT_EQ(d->orientation_covariance, m.orientation_covariance);
  EXPECT_EQ(d->angular_velocity, m.angular_velocity);
  EXPECT_EQ(d->linear_acceleration, m.linear_acceleration);
  EXPECT_EQ(d->linear_acceleration_covariance, m.linear_acceleration_covariance);
}

TEST(RosMessagesTest, OdometryRoundTrip) {
  OdometryMessage m;
  m.stamp_ns = 42'000'000'001LL;
  m.frame_id = "odom";
  m.child_frame_id = "base_link";
  m.position = {1, -2, 0.5};
  m.orientation = {0, 0, 0.38268343, 0.92387953};
  for (int i = 0; i < 36; ++i) m.pose_covariance[i] = i * 0.1;
  m.linear_velocity = {0.3, 0, 0};
  m.angular_velocity = {0, 0, -0.2};
  m.twist_covariance[35] = 7;
  auto d = decodeOdometry(encodeOdometry(m));
  ASSERT_TRUE(d) << d.status().message();
  EXPECT_EQ(d->stamp_ns, m.stamp_ns);
  EXPECT_EQ(d->child_frame_id, m.child_frame_id);
  EXPECT_EQ(d->position, m.position);
  EXPECT_EQ(d->orientation, m.orientation);
  EXPECT_EQ(d->pose_covariance, m.pose_covariance);
  EXPECT_EQ(d->linear_velocity, m.linear_velocity);
  EXPECT_EQ(d->angular_velocity, m.angular_velocity);
  EXPECT_EQ(d->twist_covariance, m.twist_covariance);
}

TEST(RosMessagesTest, TfRoundTripWithSeveralTransforms) {
  TfMessage m;
  for (int i = 0; i < 3; ++i) {
    TransformMessage t;
    t.stamp_ns = 1000 + i;
    t.frame_id = "base_link";
    t.child_frame_id = std::string("laser").append(static_cast<size_t>(i), 'x');  // varying padding
    t.translation = {0.1 * i, 0, 0.3};
    t.rotation = {0, 0.1, 0, 0.99498744};
    m.transforms.push_back(t);
  }
  auto d = decodeTf(encodeTf(m));
  ASSERT_TRUE(d) << d.status().message();
  ASSERT_EQ(d->transforms.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(d->transforms[i].stamp_ns, 1000 + i);
    EXPECT_EQ(d->transforms[i].child_frame_id, m.transforms[i].child_frame_id);
    EXPECT_EQ(d->transforms[i].translation, m.transforms[i].translation);
    EXPECT_EQ(d->transforms[i].rotation, m.transforms[i].rotation);
  }
}

TEST(RosMessagesTest, PointCloud2RoundTrip) {
  PointCloud2Message m;
  m.stamp_ns = 77;
  m.frame_id = "map";
  m.height = 1;
  m.width = 2;
  m.fields = {{"x", 0, 7, 1}, {"y", 4, 7, 1}, {"intensity", 8, 2, 1}};
  m.is_bigendian = false;
  m.point_step = 9;
  m.row_step = 18;
  for (int i = 0; i < 18; ++i) m.data.push_back(static_cast<uint8_t>(i * 13));
  m.is_dense = true;
  auto d = decodePointCloud2(encodePointCloud2(m));
  ASSERT_TRUE(d) << d.status().message();
  ASSERT_EQ(d->fields.size(), 3u);
  EXPECT_EQ(d->fields[2].name, "intensity");
  EXPECT_EQ(d->fields[2].offset, 8u);
  EXPECT_EQ(d->fields[2].datatype, 2);
  EXPECT_EQ(d->fields[1].count, 1u);
  EXPECT_EQ(d->width, 2u);
  EXPECT_EQ(d->point_step, 9u);
  EXPECT_EQ(d->row_step, 18u);
  EXPECT_EQ(d->data, m.data);
  EXPECT_TRUE(d->is_dense);
  EXPECT_FALSE(d->is_bigendian);
}

TEST(RosMessagesTest, OccupancyGridRoundTrip) {
  OccupancyGridMessage m;
  m.stamp_ns = 5'000'000'000LL;
  m.frame_id = "map";
  m.map_load_time_ns = 4'500'000'000LL;
  m.resolution = 0.05f;
  m.width = 3;
  m.height = 2;
  m.origin_position = {-1, -2, 0};
  m.origin_orientation = {0, 0, 0, 1};
  m.data = {-1, 0, 100, 50, -1, 0};
  auto d = decodeOccupancyGrid(encodeOccupancyGrid(m));
  ASSERT_TRUE(d) << d.status().message();
  EXPECT_EQ(d->map_load_time_ns, m.map_load_time_ns);
  EXPECT_FLOAT_EQ(d->resolution, 0.05f);
  EXPECT_EQ(d->width, 3u);
  EXPECT_EQ(d->origin_position, m.origin_position);
  EXPECT_EQ(d->data, m.data);
}

/// Every strict prefix of a valid payload must decode to BadInput, never read past the buffer.
template <typename Decode>
void expectEveryPrefixRejected(const std::vector<uint8_t>& full, Decode decode, size_t optional_tail = 0) {
  for (size_t n = 0; n + optional_tail < full.size(); ++n) {
    std::vector<uint8_t> cut(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(n));
    auto r = decode(cut);
    ASSERT_FALSE(r) << "prefix of " << n << " of " << full.size() << " bytes decoded";
    EXPECT_EQ(r.status().code(), StatusCode::BadInput);
  }
}

TEST(RosMessagesTest, TruncatedPayloadsAreBadInput) {
  expectEveryPrefixRejected(encodeLaserScan(sampleScan()), [](auto b) { return decodeLaserScan(b); });
  expectEveryPrefixRejected(encodeImu(ImuMessage{}), [](auto b) { return decodeImu(b); });
  expectEveryPrefixRejected(encodeOdometry(OdometryMessage{}), [](auto b) { return decodeOdometry(b); });
  TfMessage tf;
  tf.transforms.resize(2);
  expectEveryPrefixRejected(encodeTf(tf), [](auto b) { return decodeTf(b); });
  expectEveryPrefixRejected(encodeInt32(3), [](auto b) { return decodeInt32(b); });
  PointCloud2Message pc;
  pc.fields = {{"x", 0, 7, 1}};
  pc.data = {1, 2, 3, 4};
  expectEveryPrefixRejected(encodePointCloud2(pc), [](auto b) { return decodePointCloud2(b); });
  OccupancyGridMessage og;
  og.data = {1, 2, 3};
  expectEveryPrefixRejected(encodeOccupancyGrid(og), [](auto b) { return decodeOccupancyGrid(b); });
}

TEST(RosMessagesTest, SequenceLongerThanPayloadIsBadInput) {
  LaserScan s = sampleScan();
  s.intensities.clear();
  auto b = encodeLaserScan(s);
  // Declare 2^30 ranges: the count is checked against the bytes left before anything is allocated.
  const size_t count_at = b.size() - 4 - 4 * s.ranges.size() - 4;
  const uint32_t huge = 1u << 30;
  std::memcpy(b.data() + count_at, &huge, 4);
  auto r = decodeLaserScan(b);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::BadInput);
  EXPECT_NE(r.status().message().find("sequence"), std::string::npos) << r.status().message();
  EXPECT_NE(r.status().message().find("LaserScan"), std::string::npos) << r.status().message();
}

TEST(RosMessagesTest, BigEndianEncapsulationIsRejected) {
  auto b = encodeInt32(1);
  b[1] = 0x00;  // CDR_BE
  auto r = decodeInt32(b);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::BadInput);
}

TEST(RosMessagesTest, DecodingAnotherTypeAsLaserScanFails) {
  // An Int32 payload is far too short for a LaserScan.
  auto r = decodeLaserScan(encodeInt32(90));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::BadInput);
}

// The documented bounds (doc/formats.md, "Bounds"): a scan of more ranges, a longer string is refused before
// its vector or string is allocated.
TEST(RosMessagesTest, ScansAndStringsAboveTheirBoundsAreRefused) {
  LaserScan s;
  s.ranges.assign(static_cast<size_t>(kMaxRangesPerScan), 1.0f);
  ASSERT_TRUE(decodeLaserScan(encodeLaserScan(s)));
  s.ranges.push_back(1.0f);
  auto big = decodeLaserScan(encodeLaserScan(s));
  ASSERT_FALSE(big);
  EXPECT_EQ(big.status().code(), StatusCode::BadInput);
  EXPECT_NE(big.status().message().find(std::to_string(kMaxRangesPerScan)), std::string::npos)
      << big.status().message();
  LaserScan named;
  named.frame_id.assign(static_cast<size_t>(kMaxMessageStringBytes), 'f');
  auto longer = decodeLaserScan(encodeLaserScan(named));
  ASSERT_FALSE(longer);
  EXPECT_NE(longer.status().message().find("CDR string"), std::string::npos) << longer.status().message();
}

}  // namespace
}  // namespace tread
