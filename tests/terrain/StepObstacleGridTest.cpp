// StepObstacleGrid: the cell maxima, the both-thresholds rule (paper Sec. III-C), the newest scan deciding a
// cell, and the rolling window clearing what leaves it.
#include "tread/terrain/StepObstacleGrid.hpp"

#include <limits>

#include <gtest/gtest.h>

namespace tread {
namespace {

const float kNoValue = std::numeric_limits<float>::quiet_NaN();
constexpr float kDegF = static_cast<float>(std::numbers::pi / 180.0);

/// Measures of a few points (one ring), empty cells where a point is NaN.
TerrainMeasures measuresOf(const std::vector<Eigen::Vector3f>& pts, const std::vector<float>& step,
                           const std::vector<float>& incline) {
  TerrainMeasures m;
  m.reset(1, static_cast<int>(pts.size()));
  for (size_t i = 0; i < pts.size(); ++i) {
    m.point[i] = pts[i];
    m.step_height[i] = step[i];
    m.incline[i] = incline[i];
  }
  return m;
}

StepGridParams smallGrid() {
  StepGridParams p;
  p.resolution = 0.5;
  p.size = 8;  // 4 m x 4 m, cells [-2, 2) around the origin
  return p;
}

TEST(StepObstacleGrid, ACellTakesTheLargestStepAndInclineOfItsPoints) {
  StepObstacleGrid g(smallGrid());
  // Three points in cell [0, 0.5) x [0, 0.5): the largest step and the largest incline come from different
  // points; one point in another cell; one empty cell.
  const auto m = measuresOf(
      {{0.1f, 0.1f, 0}, {0.2f, 0.4f, 1}, {0.4f, 0.2f, -1}, {-1.2f, 0.3f, 0}, {kNoValue, kNoValue, kNoValue}},
      {0.02f, 0.09f, 0.01f, 0.2f, kNoValue}, {30 * kDegF, 5 * kDegF, 25 * kDegF, 10 * kDegF, kNoValue});
  EXPECT_EQ(g.update(m, Eigen::Isometry3f::Identity()), 0u);
  const auto c = g.cellAt({0.25, 0.25});
  ASSERT_TRUE(c);
  EXPECT_FLOAT_EQ(c->step_height, 0.09f);
  EXPECT_FLOAT_EQ(c->incline, 30 * kDegF);
  // Both above their thresholds (0.05 m, 20.5 deg): an obstacle although no single point is both.
  EXPECT_TRUE(g.isObstacle(Eigen::Vector2d(0.25, 0.25)));
  // Step 0.2 m but 10 deg: not an obstacle (the sparse far rings give such steps on a flat road).
  EXPECT_FALSE(g.isObstacle(Eigen::Vector2d(-1.1, 0.4)));
  EXPECT_EQ(g.seenCount(), 2u);
  EXPECT_EQ(g.obstacleCount(), 1u);
  // Never seen: unknown, not an obstacle; outside the window: no cell.
  const auto unseen = g.cellAt({1.8, -1.8});
  ASSERT_TRUE(unseen);
  EXPECT_EQ(unseen->scan, 0u);
  EXPECT_FALSE(g.cellAt({2.0, 0.0}));
  EXPECT_FALSE(g.cellAt({std::nan(""), 0.0}));
  EXPECT_FALSE(g.cellAt({1e300, 0.0}));
}

TEST(StepObstacleGrid, TheRuleNeedsBothThresholdsStrictly) {
  StepGridParams p = smallGrid();
  StepObstacleGrid g(p);
  const float s0 = static_cast<float>(p.max_step_height), i0 = static_cast<float>(p.max_incline);
  struct Case {
    float step, incline;
    bool obstacle;
  };
  for (const Case& c : {Case{s0 * 1.01f, i0 * 1.01f, true}, Case{s0, i0 * 2, false}, Case{s0 * 2, i0, false},
                        Case{0.0f, 1.5f, false}, Case{1.0f, 0.0f, false}})
    EXPECT_EQ(g.isObstacle(StepGridCell{c.step, c.incline, 1}), c.obstacle) << c.step << " " << c.incline;
  EXPECT_FALSE(g.isObstacle(StepGridCell{1.0f, 1.0f, 0}));  // never seen
}

TEST(StepObstacleGrid, TheNewestScanThatSeesACellDecidesIt) {
  StepObstacleGrid g(smallGrid());
  g.update(measuresOf({{0.1f, 0.1f, 0}, {1.1f, 1.1f, 0}}, {0.3f, 0.3f}, {1.0f, 1.0f}),
           Eigen::Isometry3f::Identity());
  EXPECT_EQ(g.obstacleCount(), 2u);
  // The next scan sees only the first cell, flat now (the car drove off): it is free; the other keeps its
  // value.
  g.update(measuresOf({{0.2f, 0.2f, 0}}, {0.01f}, {0.05f}), Eigen::Isometry3f::Identity());
  EXPECT_FALSE(g.isObstacle(Eigen::Vector2d(0.1, 0.1)));
  EXPECT_TRUE(g.isObstacle(Eigen::Vector2d(1.1, 1.1)));
}

TEST(StepObstacleGrid, PointsArePlacedByTheLevelledToGridPose) {
  StepObstacleGrid g(smallGrid());
  Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
  pose.rotate(Eigen::AngleAxisf(static_cast<float>(std::numbers::pi / 2), Eigen::Vector3f::UnitZ()));
  pose.pretranslate(Eigen::Vector3f(0.6f, 0.1f, 3.0f));
  // (1, 0) in the levelled frame is (0.6, 1.1) in the grid after the 90 deg yaw and the shift.
  EXPECT_EQ(g.update(measuresOf({{1.0f, 0.0f, 0.0f}, {5.0f, 0.0f, 0.0f}}, {0.3f, 0.3f}, {1.0f, 1.0f}), pose),
            1u);
  EXPECT_TRUE(g.isObstacle(Eigen::Vector2d(0.6, 1.1)));
  EXPECT_EQ(g.seenCount(), 1u);
}

TEST(StepObstacleGrid, RollingClearsOnlyTheStripsThatLeaveTheWindow) {
  StepObstacleGrid g(smallGrid());
  // One obstacle in every cell of the window.
  std::vector<Eigen::Vector3f> pts;
  for (int ix = 0; ix < 8; ++ix)
    for (int iy = 0; iy < 8; ++iy) pts.emplace_back(-1.75f + 0.5f * ix, -1.75f + 0.5f * iy, 0.0f);
  g.update(measuresOf(pts, std::vector<float>(pts.size(), 0.3f), std::vector<float>(pts.size(), 1.0f)),
           Eigen::Isometry3f::Identity());
  ASSERT_EQ(g.obstacleCount(), 64u);
  // One cell forward in x and two to the right (-y): columns x in [-2, -1.5) and rows y in [1, 2) leave.
  g.moveTo({0.5, -1.0});
  EXPECT_EQ(g.origin(), Eigen::Vector2i(-3, -6));
  EXPECT_EQ(g.obstacleCount(), 7u * 6u);
  for (const auto& p : pts) {
    const bool kept = p.x() > -1.5f && p.y() < 1.0f;
    EXPECT_EQ(g.isObstacle(Eigen::Vector2d(p.x(), p.y())), kept) << p.transpose();
  }
  // The cells that entered are unknown, not obstacles left behind by the slots' former cells.
  EXPECT_EQ(g.cellAt({2.25, 0.0})->scan, 0u);
  EXPECT_EQ(g.cellAt({0.0, -2.75})->scan, 0u);
  // Back where it was: the strips that came back are unknown too.
  g.moveTo({0.0, 0.0});
  EXPECT_EQ(g.obstacleCount(), 7u * 6u);
  EXPECT_EQ(g.cellAt({-1.75, 0.0})->scan, 0u);
  // A jump farther than the window clears everything; a NaN centre leaves the window alone.
  g.moveTo({std::nan(""), 0.0});
  EXPECT_EQ(g.obstacleCount(), 7u * 6u);
  g.moveTo({100.0, 0.0});
  EXPECT_EQ(g.seenCount(), 0u);
}

TEST(StepObstacleGrid, RefusesAResolutionOrSizeOutOfRange) {
  StepGridParams p;
  p.resolution = 0.0;
  EXPECT_THROW(StepObstacleGrid{p}, std::invalid_argument);
  p = StepGridParams{};
  p.size = 0;
  EXPECT_THROW(StepObstacleGrid{p}, std::invalid_argument);
  StepObstacleGrid defaults;
  EXPECT_EQ(defaults.params().size, 600);
  EXPECT_DOUBLE_EQ(defaults.params().resolution, 0.1);
  EXPECT_EQ(defaults.origin(), Eigen::Vector2i(-300, -300));
}

}  // namespace
}  // namespace tread
