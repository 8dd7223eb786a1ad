#include "tread/core/ScanProjector.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace tread {
namespace {

// A planar lidar at height h pitched nose-down by t: the straight-ahead beam meets the floor at h / sin(t).
TEST(ScanProjector, ForwardBeamOfTiltedSensorHitsFloor) {
  auto sensor = SensorModel::planar("p", -0.1, 0.1, 3);
  const double h = 0.4, t = 30.0 * std::numbers::pi / 180.0;
  sensor.setMount({0.2, 0.0, h, 0.0, t, 0.0});
  ScanProjector proj(sensor);
  BinnedScan scan;
  scan.reset(3);
  scan.fault[1] = BeamFault::None;
  scan.range[1] = static_cast<float>(h / std::sin(t));
  BeamPoints pts;
  proj.project(scan, std::nullopt, pts);
  ASSERT_TRUE(pts.valid[1]);
  EXPECT_FALSE(pts.valid[0]);
  EXPECT_NEAR(pts.height[1], 0.0, 1e-6);
  EXPECT_NEAR(pts.point[1].x(), 0.2 + h / std::tan(t), 1e-6);
}

TEST(ScanProjector, RangeBiasIsSubtracted) {
  auto sensor = SensorModel::planar("p", 0.0, 0.1, 1);
  sensor.setMount({0, 0, 1.0, 0, std::numbers::pi / 2, 0});  // pointing straight down
  ScanProjector proj(sensor);
  proj.setRangeBias({0.03});  // measured - true = 3 cm
  BinnedScan scan;
  scan.reset(1);
  scan.fault[0] = BeamFault::None;
  scan.range[0] = 1.03f;
  BeamPoints pts;
  proj.project(scan, std::nullopt, pts);
  EXPECT_NEAR(pts.height[0], 0.0, 1e-6);
  EXPECT_THROW(proj.setRangeBias({0.0, 0.0}), std::invalid_argument);
}

TEST(ScanProjector, AttitudeLevelsThePoints) {
  auto sensor = SensorModel::planar("p", 0.0, 0.1, 1);
  sensor.setMount({0, 0, 0, 0, 0, 0});
  ScanProjector proj(sensor);
  BinnedScan scan;
  scan.reset(1);
  scan.fault[0] = BeamFault::None;
  scan.range[0] = 2.0f;
  BeamPoints pts;
  Attitude a{0.0, 0.1};  // chassis pitched nose-down by 0.1 rad
  proj.project(scan, a, pts);
  EXPECT_NEAR(pts.height[0], -2.0 * std::sin(0.1), 1e-6);
}

// A clockwise beam table (negative angle_increment): bin 0 is the leftmost beam and projects to +y.
TEST(ScanProjector, ANegativeAngleIncrementProjectsEachBinAtItsAngle) {
  auto sensor = SensorModel::planar("cw", 0.5, -0.5, 3);  // +0.5, 0, -0.5 rad
  sensor.setMount({0.0, 0.0, 1.0, 0.0, 0.0, 0.0});
  ScanProjector proj(sensor);
  BinnedScan scan;
  scan.reset(3);
  for (size_t i = 0; i < 3; ++i) {
    scan.fault[i] = BeamFault::None;
    scan.range[i] = 2.0f;
  }
  BeamPoints pts;
  proj.project(scan, std::nullopt, pts);
  for (int i = 0; i < 3; ++i) {
    const auto b = static_cast<size_t>(i);
    ASSERT_TRUE(pts.valid[b]);
    const double a = 0.5 - 0.5 * i;
    EXPECT_NEAR(pts.point[b].x(), 2.0 * std::cos(a), 1e-6) << i;
    EXPECT_NEAR(pts.point[b].y(), 2.0 * std::sin(a), 1e-6) << i;
    EXPECT_NEAR(pts.height[b], 1.0, 1e-6) << i;
  }
  EXPECT_GT(pts.point[0].y(), 0.0f);
  EXPECT_LT(pts.point[2].y(), 0.0f);
}

}  // namespace
}  // namespace tread
