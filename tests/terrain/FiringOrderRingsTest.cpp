// FiringOrderRings: rings of KITTI scans (no ring field) from the firing order, on synthetic turns and on the
// shared HDL-64E scans.
#include "tread/terrain/FiringOrderRings.hpp"

#include <limits>

#include <gtest/gtest.h>

#include "Angles.hpp"
#include "TerrainTestData.hpp"

namespace tread {
namespace {

using test::kPi;

/// `rings` counter-clockwise turns from azimuth 0 (as KITTI writes them), ring r at elevation 2 - 0.4 r deg,
/// keeping the firings `keep(ring, azimuth)` accepts.
template <typename Keep>
std::vector<DatasetPoint> syntheticTurns(int rings, int firings, Keep keep) {
  std::vector<DatasetPoint> pts;
  for (int r = 0; r < rings; ++r)
    for (int i = 0; i < firings; ++i) {
      double az = 2 * kPi * (i + 0.5) / firings;
      if (az > kPi) az -= 2 * kPi;
      if (keep(r, az)) pts.push_back(test::polarPoint(az, (2.0 - 0.4 * r) * kPi / 180, 20.0));
    }
  return pts;
}

/// The ring of each synthetic point from its elevation (the truth of syntheticTurns).
int truthRing(const DatasetPoint& p) {
  return static_cast<int>(std::lround((2.0 - test::elevationDeg(p.xyz)) / 0.4));
}

TEST(FiringOrderRings, SparseTurnsStayRingsOfTheirOwn) {
  // Upper rings see open sky ahead only, some nothing behind the car, the lowest miss 40 deg ahead.
  auto pts = syntheticTurns(64, 2000, [](int r, double az) {
    if (r < 8) return std::abs(az) < 1.2;
    if (r < 12) return std::abs(az) < 2.0;
    if (r >= 60) return std::abs(az) > 0.35;
    return true;
  });
  EXPECT_EQ(FiringOrderRings().assign(pts), 64);
  for (const auto& p : pts) ASSERT_EQ(p.ring, truthRing(p));
}

TEST(FiringOrderRings, ANanPointAtATurnsEndDoesNotMergeTwoRings) {
  auto pts = syntheticTurns(3, 500, [](int, double) { return true; });
  const float nan = std::numeric_limits<float>::quiet_NaN();
  DatasetPoint bad;
  bad.xyz = {nan, 1.0f, 0.0f};
  // At the seam between ring 0 and ring 1, and in the middle of ring 2.
  pts.insert(pts.begin() + 500, bad);
  pts.insert(pts.begin() + 1250, bad);
  EXPECT_EQ(FiringOrderRings().assign(pts), 3);
  for (const auto& p : pts) {
    if (!p.xyz.allFinite())
      EXPECT_EQ(p.ring, -1);
    else
      ASSERT_EQ(p.ring, truthRing(p));
  }
}

TEST(FiringOrderRings, TurnsBeyondTheSensorsRingsGetNoRing) {
  auto pts = syntheticTurns(5, 400, [](int, double) { return true; });
  FiringOrderParams params;
  params.max_rings = 3;
  EXPECT_EQ(FiringOrderRings(params).assign(pts), 5);  // seen, not merged into ring 2
  for (const auto& p : pts) EXPECT_EQ(p.ring, truthRing(p) < 3 ? truthRing(p) : -1);
  std::vector<DatasetPoint> none;
  EXPECT_EQ(FiringOrderRings().assign(none), 0);
}

TEST(FiringOrderRings, JitterBackBelowAzimuthZeroAtATurnsStartDoesNotEndIt) {
  // The first firings of a turn straddle azimuth 0: 0.001, -0.001 (= 2 pi - 0.001), 0.002, ...
  std::vector<DatasetPoint> pts;
  for (int r = 0; r < 2; ++r)
    for (int i = 0; i < 1000; ++i) {
      const double az = i == 1 ? -0.001 : 2 * kPi * (i + 0.5) / 1000;
      pts.push_back(test::polarPoint(az > kPi ? az - 2 * kPi : az, (2.0 - 0.4 * r) * kPi / 180, 10.0));
    }
  EXPECT_EQ(FiringOrderRings().assign(pts), 2);
  for (const auto& p : pts) ASSERT_EQ(p.ring, truthRing(p));
}

/// The shared scans: 64 turns, ordered top (+2.6 deg) to bottom (-23.7 deg) by median elevation, as eval's
/// DatasetScanLines recovers them with the same rule.
TEST(FiringOrderRings, SharedKittiScansHaveSixtyFourRingsTopToBottom) {
  TREAD_REQUIRE_SHARED_DATA("semantickitti-00");
  for (const auto& path : test::kittiScans()) {
    SCOPED_TRACE(path.string());
    auto frame = readKittiScan(path.string());
    ASSERT_TRUE(frame) << frame.status().message();
    EXPECT_EQ(FiringOrderRings().assign(frame->points), 64);
    std::vector<std::vector<double>> el(64);
    for (const auto& p : frame->points) {
      ASSERT_GE(p.ring, 0);
      el[static_cast<size_t>(p.ring)].push_back(test::elevationDeg(p.xyz));
    }
    std::vector<double> med;
    for (auto& e : el) {
      EXPECT_GT(e.size(), 1000u);  // one turn: 1,126 to 2,159 points on these scans
      med.push_back(test::median(e));
    }
    EXPECT_NEAR(med[0], 2.57, 0.3);
    EXPECT_NEAR(med[63], -23.74, 0.3);
    for (size_t r = 1; r < 64; ++r) EXPECT_LT(med[r], med[r - 1] - 0.15) << "ring " << r;
  }
}

}  // namespace
}  // namespace tread
