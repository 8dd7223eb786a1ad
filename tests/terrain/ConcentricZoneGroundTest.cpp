// ConcentricZoneGround: the plane per polar bin, each point's height above it, the bins without a plane, the
// first zone's seed floor, and the parameter checks.
#include "tread/terrain/ConcentricZoneGround.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

namespace tread {
namespace {

constexpr float kSensorHeight = 1.7f;

DatasetPoint at(double x, double y, double z) {
  DatasetPoint p;
  p.xyz = Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  return p;
}

/// A flat floor kSensorHeight below the sensor from 3 to 79 m, 1 cm of height noise, on a polar lattice.
std::vector<DatasetPoint> floorScan(uint32_t seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<DatasetPoint> pts;
  for (double r = 3.0; r < 79.0; r *= 1.02)
    for (int k = 0; k < 720; ++k) {
      const double az = 2.0 * std::numbers::pi * (k + 0.5) / 720.0;
      pts.push_back(at(r * std::cos(az), r * std::sin(az), -kSensorHeight + noise(rng)));
    }
  return pts;
}

GroundParams params() {
  GroundParams p;
  p.sensor_height = kSensorHeight;
  return p;
}

TEST(ConcentricZoneGround, PointMomentsGiveTheLeastSquaresPlane) {
  // z = 0.1 x - 0.2 y + 3, far from the origin (double sums keep it exact).
  const Eigen::Vector3f n_true = Eigen::Vector3f(-0.1f, 0.2f, 1.0f).normalized();
  PointMoments m;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) {
      const float x = 40.0f + 0.3f * static_cast<float>(i), y = -25.0f + 0.2f * static_cast<float>(j);
      m.add(Eigen::Vector3f(x, y, 0.1f * x - 0.2f * y + 3.0f));
    }
  Eigen::Vector3f n;
  float offset = 0.0f;
  ASSERT_TRUE(m.plane(n, offset));
  EXPECT_GT(n.z(), 0.0f);
  EXPECT_NEAR(n.dot(n_true), 1.0f, 1e-6f);
  EXPECT_NEAR(n.dot(Eigen::Vector3f(41.0f, -24.0f, 0.1f * 41.0f + 0.2f * 24.0f + 3.0f)) + offset, 0.0f,
              2e-4f);
  PointMoments two;
  two.add(Eigen::Vector3f::Zero());
  two.add(Eigen::Vector3f::UnitX());
  EXPECT_FALSE(two.plane(n, offset));
}

TEST(ConcentricZoneGround, TheFloorIsAtZeroAndAnObstacleAtItsHeight) {
  std::vector<DatasetPoint> pts = floorScan();
  const size_t floor_points = pts.size();
  // A pole 10 m ahead, 0.05 to 1.0 m above the floor: in a bin full of floor.
  for (double h = 0.05; h <= 1.0; h += 0.05) pts.push_back(at(10.0, 0.2, -kSensorHeight + h));
  ConcentricZoneGround ground(params());
  std::vector<float> height;
  ground.fit(pts, Eigen::Matrix3f::Identity(), height);
  ASSERT_EQ(height.size(), pts.size());
  for (size_t i = 0; i < floor_points; ++i) ASSERT_LT(std::abs(height[i]), 0.05f) << i;
  for (size_t i = floor_points; i < pts.size(); ++i)
    EXPECT_NEAR(height[i], pts[i].xyz.z() + kSensorHeight, 0.01f) << i;
  const GroundFitCounts& c = ground.counts();
  EXPECT_EQ(c.bins, static_cast<size_t>(ground.binCount()));  // the lattice fills every bin
  EXPECT_EQ(c.planes, c.bins);
  EXPECT_EQ(c.tilted + c.sparse + c.outside, 0u);
  // The same input again gives the same heights (the buffers are reused).
  std::vector<float> again;
  ground.fit(pts, Eigen::Matrix3f::Identity(), again);
  EXPECT_EQ(again, height);
}

TEST(ConcentricZoneGround, ABinWithoutAPlaneLeavesItsPointsToTheGrid) {
  std::vector<DatasetPoint> pts;
  // A wall 5 m away across the middle of one first-zone bin (its sectors are 22.5 deg wide, the middle of one
  // at 11.25 deg): its plane is vertical.
  const double mid = 11.25 * std::numbers::pi / 180.0;
  for (double y = -0.3; y <= 0.3; y += 0.02)
    for (double z = -1.6; z <= 0.0; z += 0.05)
      pts.push_back(at(5.0 * std::cos(mid) - y * std::sin(mid), 5.0 * std::sin(mid) + y * std::cos(mid), z));
  const size_t wall = pts.size();
  // Nine points on an arc 15 m away within one bin of the second zone: fewer than min_points.
  for (int k = 0; k < 9; ++k) {
    const double az = (-28.0 + 0.1 * k) * std::numbers::pi / 180.0;
    pts.push_back(at(15.0 * std::cos(az), 15.0 * std::sin(az), -kSensorHeight));
  }
  // Outside the zones: too near, too far, not finite.
  pts.push_back(at(1.0, 0.0, -kSensorHeight));
  pts.push_back(at(90.0, 0.0, -kSensorHeight));
  pts.push_back(at(std::nan(""), 0.0, 0.0));
  ConcentricZoneGround ground(params());
  std::vector<float> height;
  ground.fit(pts, Eigen::Matrix3f::Identity(), height);
  for (size_t i = 0; i < wall; ++i) EXPECT_EQ(height[i], std::numeric_limits<float>::infinity()) << i;
  for (size_t i = wall; i < pts.size(); ++i) EXPECT_TRUE(std::isnan(height[i])) << i;
  const GroundFitCounts& c = ground.counts();
  EXPECT_EQ(c.bins, 2u);
  EXPECT_EQ(c.tilted, 1u);
  EXPECT_EQ(c.sparse, 1u);
  EXPECT_EQ(c.planes, 0u);
  EXPECT_EQ(c.outside, 3u);
}

TEST(ConcentricZoneGround, ReflectionsBelowTheRoadDoNotSetTheFirstZonesPlane) {
  std::vector<DatasetPoint> pts = floorScan();
  const size_t floor_points = pts.size();
  // Six returns 1.3 m below the road (a puddle's mirror image) in a first-zone bin, over 0.4 x 0.2 m.
  for (int k = 0; k < 6; ++k) pts.push_back(at(4.0 + 0.2 * (k % 3), 0.3 + 0.2 * (k / 3), -3.0));
  std::vector<float> height;
  ConcentricZoneGround ground(params());
  ground.fit(pts, Eigen::Matrix3f::Identity(), height);
  const auto worst_floor = [&] {
    float worst = 0.0f;
    for (size_t i = 0; i < floor_points; ++i)
      if (pts[i].xyz.head<2>().norm() < 7.0f && std::abs(pts[i].xyz.y()) < 1.0f && pts[i].xyz.x() > 0.0f)
        worst = std::max(worst, std::abs(height[i]));
    return worst;
  };
  EXPECT_LT(worst_floor(), 0.05f);  // the seed floor keeps them out of the lowest-point height
  GroundParams no_floor = params();
  no_floor.seed_floor = -100.0;
  ConcentricZoneGround unguarded(no_floor);
  unguarded.fit(pts, Eigen::Matrix3f::Identity(), height);
  EXPECT_GT(worst_floor(), 1.0f);  // without it the plane sits on the reflections
}

TEST(ConcentricZoneGround, PointsAreBinnedAndFittedInTheLevelledFrame) {
  // The sensor pitched by 10 deg: levelled by the attitude's rotation, the floor is flat again.
  const Eigen::Matrix3f pitch = Eigen::AngleAxisf(0.1745f, Eigen::Vector3f::UnitY()).toRotationMatrix();
  std::vector<DatasetPoint> pts = floorScan();
  for (DatasetPoint& p : pts) p.xyz = pitch.transpose() * p.xyz;  // what the pitched sensor measures
  ConcentricZoneGround ground(params());
  std::vector<float> height;
  ground.fit(pts, pitch, height);
  for (size_t i = 0; i < pts.size(); ++i) {
    ASSERT_LT(std::abs(height[i]), 0.05f) << i;
    ASSERT_LT((ground.levelled()[i] - pitch * pts[i].xyz).norm(), 1e-5f);
  }
}

TEST(ConcentricZoneGround, RefusesParametersOutsideTheirRanges) {
  const auto refused = [](auto mutate) {
    GroundParams p;
    mutate(p);
    EXPECT_THROW(ConcentricZoneGround{p}, std::invalid_argument);
  };
  refused([](GroundParams& p) { p.zones.clear(); });
  refused([](GroundParams& p) { p.zones[1].min_range = p.zones[0].min_range; });
  refused([](GroundParams& p) { p.zones[0].rings = 0; });
  refused([](GroundParams& p) { p.zones[0].min_range = -1.0; });
  refused([](GroundParams& p) { p.max_range = 40.0; });
  refused([](GroundParams& p) { p.zones = {{0.0, 10000, 11}}; });  // more than kMaxGroundBins
  refused([](GroundParams& p) { p.min_points = 2; });
  refused([](GroundParams& p) { p.thickness = 0.0; });
  refused([](GroundParams& p) { p.min_uprightness = 1.5; });
  EXPECT_NO_THROW(ConcentricZoneGround{GroundParams{}});
}

}  // namespace
}  // namespace tread
