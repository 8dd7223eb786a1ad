// pointsFromPointCloud2: x, y, z, intensity and ring by field name from io's decoded PointCloud2, with and
// without a ring field, and every unexpected layout refused with a message.
#include "tread/terrain/PointCloudPoints.hpp"

#include <cstring>
#include <limits>

#include <gtest/gtest.h>

#include "tread/terrain/ScanOrganizer.hpp"

namespace tread {
namespace {

constexpr uint8_t kUint16 = 4, kFloat32 = 7, kFloat64 = 8;

template <typename T>
void put(std::vector<uint8_t>& data, size_t at, T v) {
  std::memcpy(data.data() + at, &v, sizeof(T));
}

/// A Velodyne-driver-like cloud: x, y, z, intensity FLOAT32 then ring UINT16, point_step 22 (with padding).
PointCloud2Message velodyneCloud(const std::vector<Eigen::Vector4f>& xyzi,
                                 const std::vector<uint16_t>& rings) {
  PointCloud2Message m;
  m.stamp_ns = 42;
  m.frame_id = "velodyne";
  m.height = 1;
  m.width = static_cast<uint32_t>(xyzi.size());
  m.fields = {{"x", 0, kFloat32, 1},
              {"y", 4, kFloat32, 1},
              {"z", 8, kFloat32, 1},
              {"intensity", 12, kFloat32, 1},
              {"ring", 16, kUint16, 1}};
  m.point_step = 22;
  m.row_step = m.point_step * m.width;
  m.data.assign(m.row_step, 0);
  for (size_t i = 0; i < xyzi.size(); ++i)
    for (int k = 0; k < 4; ++k) put(m.data, i * 22 + 4 * static_cast<size_t>(k), xyzi[i][k]);
  for (size_t i = 0; i < rings.size(); ++i) put(m.data, i * 22 + 16, rings[i]);
  m.is_dense = true;
  return m;
}

TEST(PointCloudPoints, ReadsAVelodyneCloudThroughTheCdrCodec) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const PointCloud2Message m = velodyneCloud({{1, 2, 3, 10}, {-4, 5, -0.5f, 0}, {nan, 0, 0, 7}}, {0, 15, 3});
  // Through io's CDR encoder and decoder, as a bag delivers it.
  auto decoded = decodePointCloud2(encodePointCloud2(m));
  ASSERT_TRUE(decoded) << decoded.status().message();
  PointCloudLayout layout;
  auto pts = pointsFromPointCloud2(*decoded, &layout);
  ASSERT_TRUE(pts) << pts.status().message();
  EXPECT_TRUE(layout.has_intensity);
  EXPECT_TRUE(layout.has_ring);
  ASSERT_EQ(pts->size(), 3u);
  EXPECT_EQ((*pts)[0].xyz, Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ((*pts)[0].intensity, 10.0f);
  EXPECT_EQ((*pts)[1].xyz, Eigen::Vector3f(-4, 5, -0.5f));
  EXPECT_EQ((*pts)[1].ring, 15);
  EXPECT_TRUE(std::isnan((*pts)[2].xyz.x()));  // kept: the organizer counts it invalid
  EXPECT_EQ((*pts)[2].ring, 3);
  OrganizerParams p;
  p.rings = 16;
  p.columns = 1800;
  p.ring_source = RingSource::Field;
  OrganizedScan s;
  ScanOrganizer(p).organize(*pts, s);
  EXPECT_EQ(s.counts.placed, 2u);
  EXPECT_EQ(s.counts.invalid, 1u);
}

TEST(PointCloudPoints, WithoutRingOrIntensityAndInDoubleRowsOfAnOrganizedCloud) {
  PointCloud2Message m;
  m.height = 2;
  m.width = 2;
  m.fields = {{"z", 16, kFloat64, 1}, {"x", 0, kFloat64, 1}, {"y", 8, kFloat64, 1}};
  m.point_step = 24;
  m.row_step = 56;  // 8 bytes of row padding
  m.data.assign(m.row_step * 2, 0);
  for (int row = 0; row < 2; ++row)
    for (int col = 0; col < 2; ++col)
      for (int k = 0; k < 3; ++k)
        put(m.data, static_cast<size_t>(row * 56 + col * 24 + 8 * k), 100.0 * row + 10.0 * col + k);
  PointCloudLayout layout{true, true};
  auto pts = pointsFromPointCloud2(m, &layout);
  ASSERT_TRUE(pts) << pts.status().message();
  EXPECT_FALSE(layout.has_intensity);
  EXPECT_FALSE(layout.has_ring);
  ASSERT_EQ(pts->size(), 4u);
  EXPECT_EQ((*pts)[3].xyz, Eigen::Vector3f(110, 111, 112));
  EXPECT_EQ((*pts)[3].ring, -1);
  EXPECT_EQ((*pts)[3].intensity, 0.0f);
  // A double beyond float's range reads as NaN (an invalid point), never as undefined behaviour.
  put(m.data, 0, 1e300);
  pts = pointsFromPointCloud2(m);
  ASSERT_TRUE(pts);
  EXPECT_TRUE(std::isnan((*pts)[0].xyz.x()));
}

TEST(PointCloudPoints, ARingThatIsNoSmallIntegerReadsAsNoRing) {
  PointCloud2Message m = velodyneCloud({{1, 2, 3, 0}, {1, 2, 3, 0}, {1, 2, 3, 0}}, {});
  m.fields[4] = {"ring", 16, kFloat32, 1};
  put(m.data, 16, 2.0f);
  put(m.data, 22 + 16, 2.5f);
  put(m.data, 44 + 16, std::numeric_limits<float>::quiet_NaN());
  auto pts = pointsFromPointCloud2(m);
  ASSERT_TRUE(pts) << pts.status().message();
  EXPECT_EQ((*pts)[0].ring, 2);
  EXPECT_EQ((*pts)[1].ring, -1);
  EXPECT_EQ((*pts)[2].ring, -1);
}

TEST(PointCloudPoints, UnexpectedLayoutsAreBadInputNamingTheProblem) {
  const PointCloud2Message good = velodyneCloud({{1, 2, 3, 4}, {5, 6, 7, 8}}, {1, 2});
  ASSERT_TRUE(pointsFromPointCloud2(good));
  struct Case {
    const char* what;
    void (*mutate)(PointCloud2Message&);
  };
  const Case cases[] = {
      {"big-endian", [](PointCloud2Message& m) { m.is_bigendian = true; }},
      {"x, y and z are required", [](PointCloud2Message& m) { m.fields.erase(m.fields.begin() + 1); }},
      {"'x' appears twice",
       [](PointCloud2Message& m) {
         m.fields.push_back({"x", 0, kFloat32, 1});
       }},
      {"'z': unsupported datatype 4", [](PointCloud2Message& m) { m.fields[2].datatype = kUint16; }},
      {"'y': unsupported datatype 0", [](PointCloud2Message& m) { m.fields[1].datatype = 0; }},
      {"'ring': unsupported datatype 8", [](PointCloud2Message& m) { m.fields[4].datatype = kFloat64; }},
      {"'intensity': unsupported datatype 9", [](PointCloud2Message& m) { m.fields[3].datatype = 9; }},
      {"'x': count 3", [](PointCloud2Message& m) { m.fields[0].count = 3; }},
      {"'ring': offset 21 + 2 bytes lies beyond point_step 22",
       [](PointCloud2Message& m) { m.fields[4].offset = 21; }},
      {"'y': offset 4294967295", [](PointCloud2Message& m) { m.fields[1].offset = 0xFFFFFFFFu; }},
      {"point_step 0", [](PointCloud2Message& m) { m.point_step = 0; }},
      {"row_step 43 is shorter than width 2 x point_step 22", [](PointCloud2Message& m) { m.row_step = 43; }},
      {"43 data bytes for height 1 x row_step 44", [](PointCloud2Message& m) { m.data.pop_back(); }},
      {"data bytes for height 3000000000", [](PointCloud2Message& m) { m.height = 3000000000u; }},
  };
  for (const Case& c : cases) {
    PointCloud2Message m = good;
    c.mutate(m);
    auto r = pointsFromPointCloud2(m);
    ASSERT_FALSE(r) << c.what;
    EXPECT_EQ(r.status().code(), StatusCode::BadInput) << c.what;
    EXPECT_NE(r.status().message().find(c.what), std::string::npos) << r.status().message();
  }
  // An empty cloud is no error: it has no points.
  PointCloud2Message empty = good;
  empty.width = 0;
  empty.data.clear();
  auto none = pointsFromPointCloud2(empty);
  ASSERT_TRUE(none) << none.status().message();
  EXPECT_TRUE(none->empty());
}

}  // namespace
}  // namespace tread
