// deriveTraversabilityLabels: obstacle classes, risky ground near obstacles (with the clearance), in the kerb
// band and on steep cells, safe ground, ignored classes, and bad input.
#include "tread/terrain/TraversabilityLabels.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace tread {
namespace {

struct Scene {
  std::vector<DatasetPoint> points;
  std::vector<int32_t> labels;
  size_t add(float x, float y, float z, int32_t label) {
    points.push_back({Eigen::Vector3f(x, y, z)});
    labels.push_back(label);
    return points.size() - 1;
  }
};

constexpr int32_t kRoad = 40, kSidewalk = 48, kCar = 10, kVegetation = 70, kUnlabeled = 0, kOtherGround = 49;

TEST(TraversabilityLabels, TheRuleOnHandPlacedPoints) {
  Scene s;
  const size_t far_road = s.add(0.0f, 0.0f, 0.0f, kRoad);
  const size_t car = s.add(5.0f, 0.0f, 0.5f, kCar);
  const size_t near_car = s.add(5.4f, 0.0f, 0.0f, kRoad);       // 0.4 m from the car
  const size_t beyond_car = s.add(5.0f, 0.7f, 0.0f, kRoad);     // 0.7 m away
  const size_t canopy = s.add(10.0f, 0.0f, 4.0f, kVegetation);  // 4 m above the road
  const size_t under_canopy = s.add(10.2f, 0.0f, 0.0f, kRoad);
  const size_t road_at_kerb = s.add(20.0f, 0.0f, 0.0f, kRoad);
  const size_t sidewalk_at_kerb = s.add(20.2f, 0.0f, 0.12f, kSidewalk);
  const size_t sidewalk_away = s.add(20.8f, 0.0f, 0.12f, kSidewalk);
  const size_t unlabeled = s.add(30.0f, 0.0f, 0.0f, kUnlabeled);
  const size_t other_ground = s.add(31.0f, 0.0f, 0.0f, kOtherGround);
  auto r = deriveTraversabilityLabels(s.points, Eigen::Isometry3d::Identity(), s.labels, {}, "f.label");
  ASSERT_TRUE(r) << r.status().message();
  using L = TraversabilityLevel;
  EXPECT_EQ(r->level[far_road], L::Safe);
  EXPECT_EQ(r->level[car], L::Obstacle);
  EXPECT_EQ(r->level[near_car], L::Risky);
  EXPECT_EQ(r->level[beyond_car], L::Safe);
  EXPECT_EQ(r->level[canopy], L::Obstacle);
  EXPECT_EQ(r->level[under_canopy], L::Safe);  // above the clearance
  EXPECT_EQ(r->level[road_at_kerb], L::Risky);
  EXPECT_EQ(r->level[sidewalk_at_kerb], L::Risky);
  EXPECT_EQ(r->level[sidewalk_away], L::Safe);
  EXPECT_EQ(r->level[unlabeled], L::Unknown);
  EXPECT_EQ(r->level[other_ground], L::Unknown);
  EXPECT_EQ(r->kerb_band[road_at_kerb] + r->kerb_band[sidewalk_at_kerb], 2);
  EXPECT_EQ(r->kerb_band[near_car], 0);
  EXPECT_EQ(r->safe, 4);
  EXPECT_EQ(r->risky, 3);
  EXPECT_EQ(r->obstacle, 2);
  EXPECT_EQ(r->unknown, 2);
  EXPECT_EQ(r->risky_kerb, 2);
  EXPECT_EQ(r->risky_near_obstacle, 1);
  // A wider band reaches the second road point.
  TraversabilityLabelRule wide;
  wide.obstacle_band = 0.8;
  auto w = deriveTraversabilityLabels(s.points, Eigen::Isometry3d::Identity(), s.labels, wide, "f.label");
  ASSERT_TRUE(w);
  EXPECT_EQ(w->level[beyond_car], L::Risky);
}

TEST(TraversabilityLabels, GroundOnASteepCellIsRisky) {
  Scene s;
  // A 30 degree ramp of terrain and a flat patch of road, each a 0.2 m cell well filled.
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) {
      const float x = 0.01f + 0.025f * static_cast<float>(i), y = 0.01f + 0.025f * static_cast<float>(j);
      s.add(x, y, std::tan(0.5236f) * x, 72);
      s.add(x + 3.0f, y, 0.0f, kRoad);
    }
  auto r = deriveTraversabilityLabels(s.points, Eigen::Isometry3d::Identity(), s.labels, {}, "f.label");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->level[0], TraversabilityLevel::Risky);
  EXPECT_EQ(r->level[1], TraversabilityLevel::Safe);
  EXPECT_EQ(r->risky_slope, 64);
}

TEST(TraversabilityLabels, RefusesLabelsThatDoNotFitAndBadBands) {
  Scene s;
  s.add(0, 0, 0, kRoad);
  auto r = deriveTraversabilityLabels(s.points, Eigen::Isometry3d::Identity(), std::vector<int32_t>{}, {},
                                      "x.label");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::BadInput);
  EXPECT_NE(r.status().message().find("x.label"), std::string::npos);
  TraversabilityLabelRule bad;
  bad.kerb_band = 0.0;
  TraversabilityLabelRule steep;
  steep.slope_limit = 2.0;
  Eigen::Isometry3d nan_pose = Eigen::Isometry3d::Identity();
  nan_pose.translation().x() = NAN;
  for (const auto& r :
       {deriveTraversabilityLabels(s.points, Eigen::Isometry3d::Identity(), s.labels, bad, "x.label"),
        deriveTraversabilityLabels(s.points, Eigen::Isometry3d::Identity(), s.labels, steep, "x.label"),
        deriveTraversabilityLabels(s.points, nan_pose, s.labels, {}, "x.label")}) {
    ASSERT_FALSE(r);
    EXPECT_EQ(r.status().code(), StatusCode::BadInput);
    EXPECT_NE(r.status().message().find("x.label"), std::string::npos) << r.status().message();
  }
  // A point with a NaN coordinate is no label, never a crash.
  s.add(NAN, 0, 0, kRoad);
  auto n = deriveTraversabilityLabels(s.points, Eigen::Isometry3d::Identity(), s.labels, {}, "x.label");
  ASSERT_TRUE(n);
  EXPECT_EQ(n->level[1], TraversabilityLevel::Unknown);
  EXPECT_EQ(n->unknown, 1);
}

}  // namespace
}  // namespace tread
