#include "tread/runtime/FootprintCollector.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "tread/runtime/FixedMaterialSource.hpp"

namespace tread {
namespace {

/// A 0.6 m x 0.4 m robot, base origin in the middle.
FootprintCollectorConfig boxConfig(double margin = 0.0, double horizon = 3.0) {
  FootprintCollectorConfig c;
  c.footprint = {{-0.3, -0.2}, {0.3, -0.2}, {0.3, 0.2}, {-0.3, 0.2}};
  c.margin = margin;
  c.horizon = horizon;
  return c;
}

/// A scan whose beams hit the given odometry-frame points (valid features, d on every other beam).
ScanResult scanOf(int64_t stamp_ns, double travelled, const std::vector<Eigen::Vector2f>& points) {
  ScanResult r;
  r.stamp_ns = stamp_ns;
  r.has_pose = true;
  r.has_features = true;
  r.travelled = travelled;
  const int n = static_cast<int>(points.size());
  r.features.reset(n);
  r.point_odom.resize(points.size());
  for (size_t b = 0; b < points.size(); ++b) {
    r.point_odom[b] = Eigen::Vector3f(points[b].x(), points[b].y(), 0.0f);
    r.features.valid[b] = 1;
    r.features.d_valid[b] = b % 2 == 0;
    r.features.d[b] = 1.5f;
    r.features.r[b] = 0.25f;
    r.features.step[b] = 0.001f * static_cast<float>(b);
  }
  return r;
}

/// Drives straight along +x from x0 to x1 at 10 cm per pose.
void drive(FootprintCollector& c, double x0, double x1, double y = 0.0, int64_t t0 = 0) {
  for (double x = x0; x <= x1 + 1e-9; x += 0.1) c.onPose(t0 + static_cast<int64_t>(x * 1e9), {x, y, 0.0}, x);
}

TEST(FootprintCollector, PointsAheadAreCollectedOnceTheFootprintReachesThem) {
  FootprintCollector c(boxConfig(), fixedMaterial(3));
  c.onPose(0, {0.0, 0.0, 0.0}, 0.0);
  c.addScan(scanOf(1, 0.0, {{1.0f, 0.0f}, {1.5f, 0.1f}, {2.0f, -0.15f}}), 7);
  drive(c, 0.0, 1.0);  // front edge at 1.3: the first point only
  EXPECT_EQ(c.stats().samples, 1);
  ASSERT_EQ(c.samples().size(), 1u);
  EXPECT_EQ(c.samples()[0].bin, 0);
  EXPECT_EQ(c.samples()[0].material, 3);
  EXPECT_EQ(c.samples()[0].source, 7u);
  drive(c, 1.1, 2.0);
  c.finish();
  ASSERT_EQ(c.samples().size(), 3u) << "each point once, however many poses cover it";
  EXPECT_EQ(c.stats().samples_with_d, 2);
  EXPECT_EQ(c.samples()[1].d_valid, 0);
  EXPECT_EQ(c.samples()[1].features[0], 0.0f) << "d is 0 where it is not available";
  EXPECT_EQ(c.samples()[0].features[0], 1.5f);
  EXPECT_EQ(c.samples()[2].features[3], 0.002f);
  EXPECT_NEAR(c.stats().distance, 2.0, 1e-9);
}

TEST(FootprintCollector, PointsBesideThePathAreNot) {
  FootprintCollector c(boxConfig(), fixedMaterial(0));
  c.onPose(0, {0.0, 0.0, 0.0}, 0.0);
  c.addScan(scanOf(1, 0.0, {{1.0f, 0.25f}, {1.0f, -0.21f}, {1.0f, 0.5f}, {-1.0f, 0.0f}}), 0);
  drive(c, 0.0, 2.5);
  c.finish();
  EXPECT_EQ(c.stats().samples, 0);
  EXPECT_EQ(c.stats().beams_hit, 4);
  EXPECT_EQ(c.stats().expired, 4);
}

TEST(FootprintCollector, SparsePosesAreInterpolatedSoNoPointIsSkipped) {
  // Poses 1 m apart, rotating by 90 deg: a point only the interpolated footprint passes over.
  FootprintCollector c(boxConfig(), fixedMaterial(0));
  c.onPose(0, {0.0, 0.0, 0.0}, 0.0);
  c.addScan(scanOf(1, 0.0, {{1.0f, 0.0f}}), 0);
  c.onPose(2, {2.0, 0.0, 0.0}, 2.0);
  EXPECT_EQ(c.stats().samples, 1);
  // A turn in place: a point at the corner sweep (0.35 m at 45 deg) is covered only mid-turn.
  FootprintCollector t(boxConfig(), fixedMaterial(0));
  t.onPose(0, {0.0, 0.0, 0.0}, 0.0);
  t.addScan(scanOf(1, 0.0, {{0.25f, 0.25f}}), 0);
  t.onPose(2, {0.0, 0.0, M_PI / 2}, 0.0);
  EXPECT_EQ(t.stats().samples, 1);
}

TEST(FootprintCollector, ANonFinitePoseIsIgnoredAndCountedNotInterpolatedFrom) {
  FootprintCollector c(boxConfig(), fixedMaterial(0));
  c.onPose(0, {0.0, 0.0, 0.0}, 0.0);
  c.addScan(scanOf(1, 0.0, {{1.0f, 0.0f}, {1.5f, 0.1f}}), 0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  c.onPose(1, {0.1, 0.0, nan}, 0.1);
  c.onPose(2, {0.1, 0.0, 0.0}, nan);
  c.onPose(3, {nan, 0.0, 0.0}, 0.1);
  EXPECT_EQ(c.stats().poses_not_finite, 3);
  EXPECT_DOUBLE_EQ(c.stats().distance, 0.0);
  // One jump to 1.4 m: interpolated from the last good pose, the footprint sweeps over the point at 1 m on
  // the way and ends over the one at 1.5 m. Interpolated from a NaN pose, every test would be NaN.
  c.onPose(4, {1.4, 0.0, 0.0}, 1.4);
  EXPECT_EQ(c.samples().size(), 2u);
  EXPECT_DOUBLE_EQ(c.stats().distance, 1.4);
}

TEST(FootprintCollector, HorizonDropsPointsCoveredTooLate) {
  FootprintCollector c(boxConfig(0.0, 1.0), fixedMaterial(0));
  c.onPose(0, {0.0, 0.0, 0.0}, 0.0);
  // Seen at travel 0; the front edge (0.3 m) reaches x = 1.2 after 0.9 m and x = 1.5 only after 1.2 m.
  c.addScan(scanOf(1, 0.0, {{1.2f, 0.0f}, {1.5f, 0.0f}}), 0);
  drive(c, 0.0, 3.0);
  c.finish();
  ASSERT_EQ(c.stats().samples, 1);
  EXPECT_EQ(c.samples()[0].bin, 0);
  EXPECT_EQ(c.stats().expired, 1);
}

TEST(FootprintCollector, MarginShrinksTheFootprint) {
  FootprintCollector c(boxConfig(0.05), fixedMaterial(0));
  EXPECT_TRUE(c.coversBase({0.0, 0.0}));
  EXPECT_TRUE(c.coversBase({0.24, 0.14}));
  EXPECT_FALSE(c.coversBase({0.0, 0.16})) << "within 5 cm of the side";
  EXPECT_FALSE(c.coversBase({0.26, 0.0})) << "within 5 cm of the front";
  EXPECT_FALSE(c.coversBase({0.5, 0.0}));
  c.onPose(0, {0.0, 0.0, 0.0}, 0.0);
  c.addScan(scanOf(1, 0.0, {{1.0f, 0.14f}, {1.0f, 0.16f}}), 0);
  drive(c, 0.0, 2.0);
  c.finish();
  ASSERT_EQ(c.stats().samples, 1);
  EXPECT_EQ(c.samples()[0].bin, 0);
}

TEST(FootprintCollector, NonConvexFootprintShrinksAsItsErosion) {
  // An L shape: the notch at x > 0, y > 0 is not robot.
  FootprintCollectorConfig cfg;
  cfg.footprint = {{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.0}, {0.0, 0.0}, {0.0, 0.5}, {-0.5, 0.5}};
  cfg.margin = 0.05;
  FootprintCollector c(cfg, fixedMaterial(0));
  EXPECT_FALSE(c.coversBase({0.25, 0.25})) << "in the notch";
  EXPECT_FALSE(c.coversBase({0.03, 0.03})) << "near the concave corner";
  EXPECT_FALSE(c.coversBase({-0.03, 0.03})) << "within margin of the notch's side";
  EXPECT_TRUE(c.coversBase({-0.06, -0.06}));
  EXPECT_TRUE(c.coversBase({0.3, -0.3}));
}

/// Material 1 for x < 1.5, none beyond.
class NearMaterial final : public MaterialSource {
 public:
  MaterialEstimate materialAt(double x, double) const override { return {x < 1.5 ? 1 : -1, 1.0f}; }
  const std::vector<std::string>& names() const override { return names_; }

 private:
  std::vector<std::string> names_{"far", "near"};
};

TEST(FootprintCollector, MaterialSourceLabelsAndDropsSamples) {
  FootprintCollector c(boxConfig(), std::make_shared<NearMaterial>());
  c.onPose(0, {0.0, 0.0, 0.0}, 0.0);
  c.addScan(scanOf(1, 0.0, {{1.0f, 0.0f}, {2.0f, 0.0f}}), 0);
  drive(c, 0.0, 2.0);
  c.finish();
  ASSERT_EQ(c.samples().size(), 1u);
  EXPECT_EQ(c.samples()[0].material, 1);
  EXPECT_EQ(c.stats().dropped_no_material, 1);
}

TEST(FootprintCollector, InvalidBeamsAndScansWithoutPoseAreNotCandidates) {
  FootprintCollector c(boxConfig(), fixedMaterial(0));
  ScanResult r = scanOf(1, 0.0, {{1.0f, 0.0f}, {1.1f, 0.0f}, {1.2f, 0.0f}});
  r.features.valid[1] = 0;
  r.point_odom[2].x() = std::numeric_limits<float>::quiet_NaN();
  c.addScan(r, 0);
  EXPECT_EQ(c.stats().beams_hit, 1);
  r.has_pose = false;
  c.addScan(r, 0);
  EXPECT_EQ(c.stats().scans_without_pose, 1);
  EXPECT_EQ(c.stats().beams_hit, 1);
}

TEST(FootprintCollector, PendingStoreStaysBounded) {
  // A long drive seeing 200 points per scan, most beside the path: the pending store holds only the last
  // horizon of travel.
  FootprintCollectorConfig cfg = boxConfig(0.0, 1.0);
  FootprintCollector c(cfg, fixedMaterial(0));
  size_t most = 0;
  for (int k = 0; k < 2000; ++k) {
    const double x = 0.05 * k;
    c.onPose(k, {x, 0.0, 0.0}, x);
    std::vector<Eigen::Vector2f> pts;
    for (int i = 0; i < 200; ++i)
      pts.emplace_back(static_cast<float>(x + 0.8), static_cast<float>(-2.0 + 0.02 * i));
    c.addScan(scanOf(k, x, pts), 0);
    most = std::max(most, c.stats().pending);
  }
  EXPECT_LE(most, 200u * 21u) << "1 m of horizon at 5 cm per scan: at most 21 scans pending";
  EXPECT_GT(c.stats().samples, 0);
  // And a robot standing still while it scans is capped by max_pending.
  cfg.max_pending = 1000;
  FootprintCollector s(cfg, fixedMaterial(0));
  for (int k = 0; k < 100; ++k) {
    s.onPose(k, {0.0, 0.0, 0.0}, 0.0);
    s.addScan(scanOf(k, 0.0, std::vector<Eigen::Vector2f>(50, Eigen::Vector2f(5.0f, 5.0f))), 0);
  }
  EXPECT_LE(s.stats().pending, 1000u);
  EXPECT_EQ(s.stats().dropped_capacity, 4000);
}

TEST(FootprintCollector, AtCapacityTheNewestPointsAreRefusedSoASlowDriveStillGivesSamples) {
  // 1 cm per scan, each scan 10 points 0.5 m ahead on the path and 90 far beside it, never covered: 100 new
  // pending points per scan against a cap of 1,000, while a point ahead is reached only 50 scans later.
  // Dropping the oldest on capacity would drop every point ahead before the footprint got there.
  FootprintCollectorConfig cfg = boxConfig();
  cfg.max_pending = 1000;
  FootprintCollector c(cfg, fixedMaterial(0));
  for (int k = 0; k < 200; ++k) {
    const double x = 0.01 * k;
    c.onPose(k, {x, 0.0, 0.0}, x);
    std::vector<Eigen::Vector2f> pts(10, Eigen::Vector2f(static_cast<float>(x + 0.5), 0.0f));
    pts.resize(100, Eigen::Vector2f(static_cast<float>(x), 5.0f));
    c.addScan(scanOf(k, x, pts), 0);
  }
  c.finish();
  EXPECT_GT(c.stats().dropped_capacity, 0);
  EXPECT_GE(c.stats().samples, 100) << "the first ten scans' points ahead, at least";
}

TEST(FootprintCollector, RejectsADegenerateFootprint) {
  FootprintCollectorConfig cfg;
  cfg.footprint = {{0.0, 0.0}, {1.0, 0.0}};
  EXPECT_THROW(FootprintCollector(cfg, fixedMaterial(0)), std::invalid_argument);
  cfg = boxConfig();
  cfg.horizon = 0.0;
  EXPECT_THROW(FootprintCollector(cfg, fixedMaterial(0)), std::invalid_argument);
}

}  // namespace
}  // namespace tread
