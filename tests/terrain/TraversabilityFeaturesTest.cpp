// TraversabilityFeatureExtractor: the cell and block step heights, the height above the local ground, the
// PCA slope, the Difference of Normals, the terrain-class and semantic columns, and bad input.
#include "tread/terrain/TraversabilityFeatures.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "tread/terrain/TerrainClassMap.hpp"

namespace tread {
namespace {

/// A grid of points z = f(x, y) over [x0, x1) x [y0, y1) with the given spacing.
template <typename F>
void addSurface(std::vector<DatasetPoint>& pts, double x0, double x1, double y0, double y1, double step,
                F f) {
  for (double x = x0; x < x1; x += step)
    for (double y = y0; y < y1; y += step)
      pts.push_back(
          {Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), static_cast<float>(f(x, y)))});
}

size_t nearest(const std::vector<DatasetPoint>& pts, const Eigen::Vector3f& q) {
  size_t best = 0;
  for (size_t i = 1; i < pts.size(); ++i)
    if ((pts[i].xyz - q).norm() < (pts[best].xyz - q).norm()) best = i;
  return best;
}

TEST(TraversabilityFeatures, AFlatFloorIsFlatAndABoxStandsOut) {
  std::vector<DatasetPoint> pts;
  addSurface(pts, -3, 3, -3, 3, 0.03, [](double, double) { return 0.0; });
  // A 0.3 m high box top over [1.0, 1.4) x [0, 0.4).
  addSurface(pts, 1.0, 1.4, 0.0, 0.4, 0.03, [](double, double) { return 0.3; });
  TraversabilityParams params;
  params.ground.zones[0].min_range = 0.0;  // ground planes from the sensor on (the scene lies within 4.3 m)
  TraversabilityFeatureExtractor ex(params);
  TraversabilityFeatures f;
  ASSERT_TRUE(ex.compute(pts, Eigen::Isometry3d::Identity(), nullptr, {}, 0, f));
  ASSERT_EQ(f.columns, 10);
  EXPECT_EQ(f.validCount(), pts.size());
  const auto floor = f.row(nearest(pts, {-2.0f, -2.0f, 0.0f}));
  EXPECT_FLOAT_EQ(floor[0], 0.0f);                                   // cell step
  EXPECT_FLOAT_EQ(floor[1], 0.0f);                                   // block step
  EXPECT_FLOAT_EQ(floor[2], 0.0f);                                   // height above ground
  EXPECT_NEAR(floor[3], 0.0f, 1e-5f);                                // height above the bin's ground plane
  EXPECT_NEAR(floor[4], 0.0f, 1e-4f);                                // slope
  EXPECT_NEAR(floor[5], 0.0f, 1e-4f);                                // DoN
  for (int c = 0; c < 4; ++c) EXPECT_FLOAT_EQ(floor[6 + c], 0.25f);  // no map: uniform
  const auto top = f.row(nearest(pts, {1.1f, 0.1f, 0.3f}));
  EXPECT_NEAR(top[1], 0.3f, 1e-6f);
  EXPECT_NEAR(top[2], 0.3f, 1e-6f);
  EXPECT_NEAR(top[3], 0.3f, 1e-5f);
  // With the shipped zones (from 2.7 m) the points near the sensor have no plane.
  TraversabilityFeatureExtractor shipped;
  ASSERT_TRUE(shipped.compute(pts, Eigen::Isometry3d::Identity(), nullptr, {}, 0, f));
  EXPECT_FLOAT_EQ(f.row(nearest(pts, {1.1f, 0.1f, 0.3f}))[3], kNoGroundPlaneHeight);
  ASSERT_TRUE(ex.compute(pts, Eigen::Isometry3d::Identity(), nullptr, {}, 0, f));
  // The floor next to the box: its block step sees the box, its own height does not.
  const auto beside = f.row(nearest(pts, {0.85f, 0.1f, 0.0f}));
  EXPECT_NEAR(beside[1], 0.3f, 1e-6f);
  EXPECT_FLOAT_EQ(beside[2], 0.0f);
}

TEST(TraversabilityFeatures, SlopeIsThePlaneAngleAndDoNSeesCurvature) {
  const double angle = 20.0 * std::numbers::pi / 180.0;
  std::vector<DatasetPoint> ramp;
  addSurface(ramp, -2, 2, -2, 2, 0.03, [&](double x, double) { return std::tan(angle) * x; });
  TraversabilityFeatureExtractor ex;
  TraversabilityFeatures f;
  ASSERT_TRUE(ex.compute(ramp, Eigen::Isometry3d::Identity(), nullptr, {}, 0, f));
  const auto r = f.row(nearest(ramp, {0.1f, 0.1f, 0.0f}));
  EXPECT_NEAR(r[4], angle, 1e-4);
  EXPECT_NEAR(r[5], 0.0, 1e-4);  // a plane: both supports give one normal
  // A bump of 0.5 m radius: the cell's normal tilts with the local slope, the 1 m block's less.
  std::vector<DatasetPoint> bump;
  addSurface(bump, -2, 2, -2, 2, 0.03,
             [](double x, double y) { return 0.2 * std::exp(-(x * x + y * y) / 0.1); });
  ASSERT_TRUE(ex.compute(bump, Eigen::Isometry3d::Identity(), nullptr, {}, 0, f));
  EXPECT_GT(f.row(nearest(bump, {0.3f, 0.1f, 0.0f}))[5], 0.05f);
  // The sensor pose places the points: a ramp seen by a sensor pitched by the same angle is level.
  Eigen::Isometry3d pitched = Eigen::Isometry3d::Identity();
  pitched.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix();
  ASSERT_TRUE(ex.compute(ramp, pitched, nullptr, {}, 0, f));
  EXPECT_NEAR(f.row(nearest(ramp, {0.1f, 0.1f, 0.0f}))[4], 0.0, 1e-4);
}

TEST(TraversabilityFeatures, TheGroundPlaneHeightIsTakenInTheLevelledSensorFrame) {
  // A flat floor 1.7 m below a sensor pitched down by 50 deg, rolled by 5 deg and turned by 60 deg. Levelled
  // by the pose (its yaw only turns the bins), every point lies on its bin's plane; unlevelled, the floor's
  // planes are steeper than 45 deg and every bin is "not ground".
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = (Eigen::AngleAxisd(1.047, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(0.8727, Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(0.0873, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  pose.translation() = Eigen::Vector3d(20.0, -7.0, 1.7);
  std::vector<DatasetPoint> pts;
  for (double r = 3.0; r < 30.0; r *= 1.03)
    for (int k = 0; k < 360; ++k) {
      const double az = 2.0 * std::numbers::pi * (k + 0.5) / 360.0;
      const Eigen::Vector3d grid =
          pose.translation() + Eigen::Vector3d(r * std::cos(az), r * std::sin(az), -1.7);
      pts.push_back({(pose.inverse() * grid).cast<float>()});
    }
  TraversabilityParams params;
  params.ground.sensor_height = 1.7;
  TraversabilityFeatureExtractor ex(params);
  TraversabilityFeatures f;
  ASSERT_TRUE(ex.compute(pts, pose, nullptr, {}, 0, f));
  for (size_t i = 0; i < pts.size(); ++i) ASSERT_LT(std::abs(f.row(i)[3]), 1e-3f) << i;
  ASSERT_TRUE(ex.compute(pts, Eigen::Isometry3d::Identity(), nullptr, {}, 0, f));
  size_t steep = 0;
  for (size_t i = 0; i < pts.size(); ++i) steep += f.row(i)[3] == kSteepGroundPlaneHeight;
  EXPECT_GT(steep, pts.size() / 2);
}

TEST(TraversabilityFeatures, OneRingAcrossACellFixesNoPlane) {
  // A single line of points per cell: no cell normal, the slope comes from the block (here a line too: 0).
  std::vector<DatasetPoint> line;
  for (double x = -2; x < 2; x += 0.01) line.push_back({Eigen::Vector3f(static_cast<float>(x), 0.05f, 0.0f)});
  TraversabilityFeatureExtractor ex;
  TraversabilityFeatures f;
  ASSERT_TRUE(ex.compute(line, Eigen::Isometry3d::Identity(), nullptr, {}, 0, f));
  for (size_t i = 0; i < line.size(); i += 37) {
    EXPECT_FLOAT_EQ(f.row(i)[4], 0.0f);
    EXPECT_FLOAT_EQ(f.row(i)[5], 0.0f);
  }
  EXPECT_EQ(upwardNormalOfSums(2, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), 0.01),
            Eigen::Vector3d::Zero());
}

TEST(TraversabilityFeatures, ACellTooThinForAPlaneTakesTheBlocksSlope) {
  // A 20 degree ramp sampled every 0.2 m along x and 0.05 m along y: each 0.2 m cell holds one line of points
  // across x (no plane), the 1 m block several lines (a plane): the slope is the block's, the DoN 0.
  const double angle = 20.0 * std::numbers::pi / 180.0;
  std::vector<DatasetPoint> pts;
  for (double x = -1.9; x < 2.0; x += 0.2)
    for (double y = -1.975; y < 2.0; y += 0.05)
      pts.push_back({Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y),
                                     static_cast<float>(std::tan(angle) * x))});
  TraversabilityFeatureExtractor ex;
  TraversabilityFeatures f;
  ASSERT_TRUE(ex.compute(pts, Eigen::Isometry3d::Identity(), nullptr, {}, 0, f));
  const auto r = f.row(nearest(pts, {0.1f, 0.1f, 0.0f}));
  EXPECT_NEAR(r[4], angle, 1e-4);
  EXPECT_FLOAT_EQ(r[5], 0.0f);
  // The spread threshold: a cell 1 cm wide across its line fixes a plane only when min_normal_spread allows.
  Eigen::Matrix3d ss = Eigen::Matrix3d::Zero();
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  uint32_t n = 0;
  for (double x = -0.1; x <= 0.1; x += 0.01)
    for (double y : {-0.008, 0.008}) {
      const Eigen::Vector3d p(x, y, 0.0);
      s += p;
      ss += p * p.transpose();
      ++n;
    }
  EXPECT_EQ(upwardNormalOfSums(n, s, ss, 0.01), Eigen::Vector3d::Zero());  // std 0.8 cm across
  EXPECT_NEAR(upwardNormalOfSums(n, s, ss, 0.005).z(), 1.0, 1e-9);
}

TEST(TraversabilityFeatures, TerrainAndSemanticColumnsAndBadInput) {
  std::vector<DatasetPoint> pts;
  addSurface(pts, -1, 1, -1, 1, 0.05, [](double, double) { return 0.0; });
  pts.push_back({Eigen::Vector3f(NAN, 0.0f, 0.0f)});
  pts.push_back({Eigen::Vector3f(500.0f, 0.0f, 0.0f)});  // outside the 120 m window
  TerrainClassMap map;
  map.moveTo(Eigen::Vector2d::Zero());
  ClassCell grass;
  grass.p = {0.1f, 0.7f, 0.1f, 0.1f};
  grass.views = 1;
  for (int x = -5; x < 5; ++x)
    for (int y = -5; y < 5; ++y) map.setCell(Eigen::Vector2i(x, y), grass);
  std::vector<float> semantic(pts.size() * 2, 0.5f);
  semantic[3] = NAN;  // point 1's second class
  TraversabilityFeatureExtractor ex;
  TraversabilityFeatures f;
  ASSERT_TRUE(ex.compute(pts, Eigen::Isometry3d::Identity(), &map, semantic, 2, f));
  ASSERT_EQ(f.columns, 12);
  EXPECT_EQ(traversabilityFeatureNames(2).back(), "semantic_1");
  EXPECT_FLOAT_EQ(f.row(0)[7], 0.7f);  // p_grass from the map
  EXPECT_FLOAT_EQ(f.row(0)[11], 0.5f);
  EXPECT_FALSE(f.valid[1]);  // a non-finite semantic probability
  EXPECT_TRUE(std::isnan(f.row(1)[0]));
  EXPECT_FALSE(f.valid[pts.size() - 2]);
  EXPECT_FALSE(f.valid[pts.size() - 1]);
  EXPECT_EQ(f.validCount(), pts.size() - 3);
  EXPECT_EQ(ex.compute(pts, Eigen::Isometry3d::Identity(), nullptr, std::vector<float>(3, 0.5f), 2, f).code(),
            StatusCode::BadInput);
  TraversabilityParams bad_resolution, bad_window;
  bad_resolution.resolution = 0.0;
  bad_window.window = 0;
  EXPECT_THROW(TraversabilityFeatureExtractor{bad_resolution}, std::invalid_argument);
  EXPECT_THROW(TraversabilityFeatureExtractor{bad_window}, std::invalid_argument);
}

}  // namespace
}  // namespace tread
