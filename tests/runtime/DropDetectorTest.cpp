#include "tread/runtime/DropDetector.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

#include "tread/sim/Scene.hpp"

namespace tread {
namespace {

/// A URG-04LX 0.6 m up, tilted 70 degrees down: the centre beam meets the floor about 0.64 m ahead.
SensorModel tiltedSensor() {
  return flatFloorScene("urg04lx", 0.6, 70.0 * std::numbers::pi / 180.0, 1.0, 1).sensor.model;
}

ScanResult scanOf(const SensorModel& s) {
  ScanResult r;
  r.binned.reset(s.beamCount());
  r.points.reset(s.beamCount());
  r.has_pose = true;
  r.pose = {0, 10.0, 0.0, std::numbers::pi / 2};  // at (10, 0), facing +y
  return r;
}

TEST(DropDetector, AMissingReturnWhereTheFloorShouldAnswerIsADropAtTheExpectedFloorPoint) {
  const SensorModel sensor = tiltedSensor();
  DropDetector det(sensor, sensor.mount());
  const int centre = sensor.beamCount() / 2;
  const Eigen::Vector3d f = det.expectedFloor(centre);
  ASSERT_TRUE(f.allFinite());
  EXPECT_NEAR(f.z(), 0.0, 1e-9);
  EXPECT_NEAR(f.x(), sensor.mount().x + 0.6 / std::tan(70.0 * std::numbers::pi / 180.0), 0.02);
  ScanResult r = scanOf(sensor);
  r.binned.fault[static_cast<size_t>(centre)] = BeamFault::Infinite;
  r.binned.fault[static_cast<size_t>(centre + 1)] = BeamFault::SelfMask;  // says nothing about the floor
  std::vector<Eigen::Vector2d> drops;
  det.detect(r, drops);
  ASSERT_EQ(drops.size(), 1u);
  // Base x ahead becomes odometry +y at yaw 90 degrees.
  EXPECT_NEAR(drops[0].x(), 10.0 - f.y(), 1e-9);
  EXPECT_NEAR(drops[0].y(), f.x(), 1e-9);
}

TEST(DropDetector, AReturnFromBelowTheFloorIsADropAndAFloorReturnIsNot) {
  const SensorModel sensor = tiltedSensor();
  DropDetector det(sensor, sensor.mount());
  ScanResult r = scanOf(sensor);
  const int b = sensor.beamCount() / 2;
  for (int i = 0; i < sensor.beamCount(); ++i) {
    r.binned.fault[static_cast<size_t>(i)] = BeamFault::None;
    r.points.valid[static_cast<size_t>(i)] = 1;
    r.points.height[static_cast<size_t>(i)] = 0.003f;
  }
  r.points.height[static_cast<size_t>(b)] = -0.17f;  // a step down
  std::vector<Eigen::Vector2d> drops;
  det.detect(r, drops);
  EXPECT_EQ(drops.size(), 1u);
  r.has_pose = false;
  det.detect(r, drops);
  EXPECT_TRUE(drops.empty()) << "without a pose there is no place to put it";
}

TEST(DropDetector, BeamsThatNeverMeetTheFloorInRangeAreNotWatched) {
  // Level mount: no beam points down, so nothing is expected and nothing is a drop.
  const SensorModel sensor = flatFloorScene("urg04lx", 0.3, 0.0, 1.0, 1).sensor.model;
  DropDetector det(sensor, sensor.mount());
  ScanResult r = scanOf(sensor);
  for (auto& f : r.binned.fault) f = BeamFault::Infinite;
  std::vector<Eigen::Vector2d> drops;
  det.detect(r, drops);
  EXPECT_TRUE(drops.empty());
  EXPECT_FALSE(det.expectedFloor(0).allFinite());
}

}  // namespace
}  // namespace tread
