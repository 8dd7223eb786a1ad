// ElevationRings: rings from elevation for point lists without a ring field (VLP-16-like sensors), against
// the ring field of the shared CASIA frames.
#include "tread/terrain/ElevationRings.hpp"

#include <cstdio>
#include <limits>

#include <gtest/gtest.h>

#include "TerrainTestData.hpp"
#include "tread/core/SensorModel.hpp"

namespace tread {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(ElevationRings, NearestRingWithinHalfTheGapKeepsTheTablesIndices) {
  // Rings given out of elevation order: the index in the table is the ring.
  const ElevationRings rings({0.0, -2.0 * kDeg, 2.0 * kDeg});
  EXPECT_NEAR(rings.tolerance(), 1.0 * kDeg, 1e-12);
  EXPECT_EQ(rings.ringOf(test::polarPoint(0.3, 0.2 * kDeg, 5.0).xyz), 0);
  EXPECT_EQ(rings.ringOf(test::polarPoint(-2.0, -2.9 * kDeg, 5.0).xyz), 1);
  EXPECT_EQ(rings.ringOf(test::polarPoint(1.0, 1.1 * kDeg, 5.0).xyz), 2);
  // Beyond half a gap from the outermost rings: none.
  EXPECT_EQ(rings.ringOf(test::polarPoint(1.0, 3.1 * kDeg, 5.0).xyz), -1);
  EXPECT_EQ(rings.ringOf(test::polarPoint(1.0, -3.1 * kDeg, 5.0).xyz), -1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(rings.ringOf(Eigen::Vector3f(nan, 0, 0)), -1);
  // An explicit tolerance.
  const ElevationRings tight({0.0, 2.0 * kDeg}, 0.1 * kDeg);
  EXPECT_EQ(tight.ringOf(test::polarPoint(0.0, 0.05 * kDeg, 5.0).xyz), 0);
  EXPECT_EQ(tight.ringOf(test::polarPoint(0.0, 0.5 * kDeg, 5.0).xyz), -1);
  std::vector<DatasetPoint> pts = {test::polarPoint(0.0, 2.0 * kDeg, 3.0), test::polarPoint(0.0, -1.0, 3.0)};
  tight.assign(pts);
  EXPECT_EQ(pts[0].ring, 1);
  EXPECT_EQ(pts[1].ring, -1);
  EXPECT_EQ(ElevationRings({}).ringOf(Eigen::Vector3f(1, 0, 0)), -1);
}

TEST(ElevationRings, RecoverTheRingFieldOfTheSharedCasiaFrames) {
  TREAD_REQUIRE_SHARED_DATA("casia-curb-vlp16");
  auto preset = findSensorPreset("vlp16_ring");
  ASSERT_TRUE(preset);
  const ElevationRings rings(preset->ring_elevations);
  size_t total = 0, same = 0, none = 0;
  for (const auto& [bin, label] : test::labelledCasiaFrames()) {
    auto frame = readCasiaFrame(bin.string());
    ASSERT_TRUE(frame) << frame.status().message();
    for (const auto& p : frame->points) {
      if (!p.xyz.allFinite()) continue;
      const int r = rings.ringOf(p.xyz);
      ++total;
      same += r == p.ring;
      none += r < 0;
    }
  }
  std::printf("CASIA: ring from elevation equals the ring field for %zu of %zu points (%zu without a ring)\n",
              same, total, none);
  ASSERT_GT(total, 100000u);
  EXPECT_GT(static_cast<double>(same), 0.99 * static_cast<double>(total));
}

}  // namespace
}  // namespace tread
