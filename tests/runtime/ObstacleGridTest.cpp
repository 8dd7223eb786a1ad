#include "tread/runtime/ObstacleGrid.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "tread/core/Labels.hpp"
#include "tread/core/Limits.hpp"

namespace tread {
namespace {

constexpr uint8_t kTrav = labelCode(PredictedLabel::Traversable), kObst = labelCode(PredictedLabel::Obstacle);
constexpr int64_t kSecond = 1'000'000'000;

/// One scan of beams at the given points with the given labels and margins (levels by the default rule).
struct Beams {
  std::vector<Eigen::Vector3f> hits;
  BeamDecisions d;
  void add(float x, float y, uint8_t label, float margin, bool risky_material = false) {
    hits.emplace_back(x, y, 0.0f);
    d.label.push_back(label);
    d.score.push_back(margin);
    d.margin.push_back(margin);
    d.material.push_back(0);
    d.at_least_risky.push_back(risky_material);
  }
  const BeamDecisions& decisions() {
    assignLevels(d, LevelParams{});
    return d;
  }
};

TEST(ObstacleGrid, TheInverseSensorModelRampsWithTheMarginAndSaturates) {
  const ObstacleGridParams p;
  EXPECT_DOUBLE_EQ(beamLogOdds(kTrav, 0.0f, false, p), 0.0) << "a beam on the boundary says nothing";
  EXPECT_DOUBLE_EQ(beamLogOdds(kObst, -0.25f, false, p), 0.5 * p.obstacle_log_odds);
  EXPECT_DOUBLE_EQ(beamLogOdds(kObst, -1.0f, false, p), p.obstacle_log_odds);
  EXPECT_DOUBLE_EQ(beamLogOdds(kTrav, 0.9f, false, p), -p.free_log_odds);
  EXPECT_DOUBLE_EQ(beamLogOdds(kObst, -1.0f, true, p), p.risky_material_weight * p.obstacle_log_odds);
  EXPECT_DOUBLE_EQ(beamLogOdds(labelCode(PredictedLabel::Unknown), -1.0f, false, p), 0.0);
  EXPECT_DOUBLE_EQ(beamLogOdds(kObst, std::numeric_limits<float>::quiet_NaN(), false, p), 0.0);
}

TEST(ObstacleGrid, OnlyTheHitCellGetsEvidenceNothingAlongTheBeam) {
  ObstacleGrid grid;
  Beams s;
  s.add(1.02f, 0.02f, kObst, -1.0f);
  grid.addScan(0, {0.0, 0.0}, s.hits, s.decisions());
  EXPECT_EQ(grid.valueAt(1.02, 0.02, 0), kOccupancyObstacle) << "one sure obstacle beam: p 0.70 >= 0.65";
  EXPECT_NEAR(grid.occupancyAt(1.02, 0.02, 0), 1.0 / (1.0 + std::exp(-0.85)), 1e-6);
  for (double x : {0.0, 0.3, 0.6, 0.95})
    EXPECT_EQ(grid.valueAt(x, 0.02, 0), kOccupancyUnknown) << "between the robot and the hit, x = " << x;
  EXPECT_EQ(grid.beamsAdded(), 1);
}

TEST(ObstacleGrid, RepeatedLooksDecideACellAndRiskyLooksKeepItRisky) {
  ObstacleGrid grid;
  Beams floor, weak, risky;
  floor.add(0.51f, 0.51f, kTrav, 0.8f);
  grid.addScan(0, {0.0, 0.0}, floor.hits, floor.decisions());
  EXPECT_EQ(grid.valueAt(0.51, 0.51, 0), kOccupancySafe);
  // A weak obstacle beam (margin -0.05: step +0.085) after one floor look (-0.4): p stays below 0.5, but the
  // weak beam lies inside the risky band, so half the looks are risky: the cell is risky.
  weak.add(0.51f, 0.51f, kObst, -0.05f);
  grid.addScan(1, {0.0, 0.0}, weak.hits, weak.decisions());
  EXPECT_EQ(grid.valueAt(0.51, 0.51, 1), 50);
  // Three sure obstacle looks outweigh the floor: 0.85 * 3 - 0.4 + 0.085 -> p 0.90.
  for (int k = 0; k < 3; ++k) {
    Beams o;
    o.add(0.51f, 0.51f, kObst, -1.0f);
    grid.addScan(2 + k, {0.0, 0.0}, o.hits, o.decisions());
  }
  EXPECT_EQ(grid.valueAt(0.51, 0.51, 5), kOccupancyObstacle);
  // Beams on a material without its own boundary count half and make the cell risky.
  risky.add(-0.51f, 0.51f, kTrav, 0.8f, true);
  grid.addScan(6, {0.0, 0.0}, risky.hits, risky.decisions());
  EXPECT_EQ(grid.valueAt(-0.51, 0.51, 6), 50);
  EXPECT_NEAR(grid.occupancyAt(-0.51, 0.51, 6), 1.0 / (1.0 + std::exp(0.2)), 1e-6);
}

TEST(ObstacleGrid, EvidenceDecaysToUnknownInTheWindowButStaysInTheGlobalMap) {
  ObstacleGridParams p;
  p.decay_time = 1.0;
  ObstacleGrid grid(p);
  Beams s;
  s.add(0.26f, 0.0f, kObst, -1.0f);
  grid.addScan(0, {0.0, 0.0}, s.hits, s.decisions());
  EXPECT_EQ(grid.valueAt(0.26, 0.0, kSecond / 2), 50) << "p decays toward 0.5 (0.63): risky";
  EXPECT_EQ(grid.valueAt(0.26, 0.0, 4 * kSecond), kOccupancyUnknown) << "looks e^-4 = 0.018 < min_looks";
  EXPECT_NEAR(grid.globalOccupancyAt(0.26, 0.0), 1.0 / (1.0 + std::exp(-0.85)), 1e-6) << "no decay";
  // The robot drives 50 m away: the cell leaves the 20 m window, the global map keeps it.
  grid.addScan(5 * kSecond, {50.0, 0.0}, {}, BeamDecisions{});
  EXPECT_EQ(grid.valueAt(0.26, 0.0, 5 * kSecond), kOccupancyUnknown);
  const OccupancyRaster map = grid.globalMap();
  ASSERT_EQ(map.width, 1);
  ASSERT_EQ(map.height, 1);
  EXPECT_NEAR(map.origin_x, 0.25, 1e-12);
  EXPECT_NEAR(map.origin_y, 0.0, 1e-12);
  EXPECT_EQ(map.values[0], kOccupancyObstacle);
  EXPECT_EQ(map.evidence[0], 1);
}

TEST(ObstacleGrid, A3dCloudStepsEachCellItMarksOncePerCloud) {
  ObstacleGridParams p;
  p.size = 40;  // 2 m, cells -20 .. 19
  ObstacleGrid grid(p);
  // A wall's thousand points in one cell, two points in another, one outside the window.
  std::vector<Eigen::Vector2d> points(1000, Eigen::Vector2d(0.525, 0.525));
  points.emplace_back(-0.325, 0.125);
  points.emplace_back(-0.33, 0.13);
  points.emplace_back(5.0, 5.0);
  grid.addCloudObstacles(0, points);
  const double once = 1.0 / (1.0 + std::exp(-p.cloud_obstacle_log_odds));
  EXPECT_NEAR(grid.occupancyAt(0.525, 0.525, 0), once, 1e-6) << "one observation, not a thousand";
  EXPECT_NEAR(grid.occupancyAt(-0.325, 0.125, 0), once, 1e-6);
  EXPECT_GE(once, p.occupied_thresh) << "one cloud occupies a cell, as one sure obstacle beam does";
  grid.addCloudObstacles(0, points);
  const double twice = 1.0 / (1.0 + std::exp(-2.0 * p.cloud_obstacle_log_odds));
  EXPECT_NEAR(grid.occupancyAt(0.525, 0.525, 0), twice, 1e-6);
  const OccupancyRaster r = grid.window(0);
  const int col = static_cast<int>(std::floor((0.525 - r.origin_x) / 0.05));
  const int row = static_cast<int>(std::floor((0.525 - r.origin_y) / 0.05));
  EXPECT_EQ(r.at(col, row), kOccupancyObstacle);
  EXPECT_EQ(r.evidence[static_cast<size_t>(row) * 40 + col], kEvidenceCloud);
  grid.addCloudObstacles(0, {});  // an empty cloud says nothing
  EXPECT_NEAR(grid.occupancyAt(0.525, 0.525, 0), twice, 1e-6);
}

TEST(ObstacleGrid, A3dCloudsRiskyPointsAreRiskyLooksWithoutAnOccupancyStep) {
  ObstacleGridParams p;
  p.size = 40;
  ObstacleGrid grid(p);
  // An unseen cell takes a risky look once per cloud, however many points it holds.
  const std::vector<Eigen::Vector2d> risky(500, Eigen::Vector2d(0.525, 0.525));
  grid.addCloudRisky(0, risky);
  EXPECT_EQ(grid.valueAt(0.525, 0.525, 0), p.risky_value);
  EXPECT_NEAR(grid.occupancyAt(0.525, 0.525, 0), 0.5, 1e-12) << "no occupancy step";
  // A cell the floor beams saw safe stays safe while its risky looks are fewer than half.
  Beams floor;
  for (int k = 0; k < 3; ++k) floor.add(-0.51f, 0.51f, kTrav, 0.8f);
  grid.addScan(1, {0.0, 0.0}, floor.hits, floor.decisions());
  grid.addCloudRisky(1, std::vector<Eigen::Vector2d>{{-0.51, 0.51}});
  EXPECT_EQ(grid.valueAt(-0.51, 0.51, 1), kOccupancySafe);
  grid.addCloudRisky(2, std::vector<Eigen::Vector2d>{{-0.51, 0.51}});
  grid.addCloudRisky(3, std::vector<Eigen::Vector2d>{{-0.51, 0.51}});
  EXPECT_EQ(grid.valueAt(-0.51, 0.51, 3), p.risky_value) << "three risky looks of six";
  // An obstacle stays an obstacle.
  grid.addCloudObstacles(4, std::vector<Eigen::Vector2d>{{0.025, 0.025}});
  grid.addCloudRisky(4, std::vector<Eigen::Vector2d>{{0.025, 0.025}});
  EXPECT_EQ(grid.valueAt(0.025, 0.025, 4), kOccupancyObstacle);
}

TEST(ObstacleGrid, TheWindowRasterIsRowMajorFromTheLowestY) {
  ObstacleGridParams p;
  p.size = 40;  // 2 m, cells -20 .. 19
  ObstacleGrid grid(p);
  Beams s;
  s.add(0.33f, -0.71f, kObst, -1.0f);
  grid.addScan(0, {0.0, 0.0}, s.hits, s.decisions());
  grid.addDrop(0, -0.425, 0.625);  // cell centres: no rounding at a cell edge
  const OccupancyRaster r = grid.window(0);
  EXPECT_EQ(r.width, 40);
  EXPECT_NEAR(r.origin_x, -1.0, 1e-12);
  EXPECT_NEAR(r.origin_y, -1.0, 1e-12);
  const int col = static_cast<int>(std::floor((0.33 - r.origin_x) / 0.05));
  const int row = static_cast<int>(std::floor((-0.71 - r.origin_y) / 0.05));
  EXPECT_EQ(r.at(col, row), kOccupancyObstacle);
  EXPECT_EQ(r.evidence[static_cast<size_t>(row) * 40 + col], 1);
  const int dcol = static_cast<int>(std::floor((-0.425 - r.origin_x) / 0.05));
  const int drow = static_cast<int>(std::floor((0.625 - r.origin_y) / 0.05));
  EXPECT_EQ(r.at(dcol, drow), kOccupancyObstacle);
  EXPECT_EQ(r.evidence[static_cast<size_t>(drow) * 40 + dcol], 2) << "a drop";
  int seen = 0;
  for (int8_t v : r.values) seen += v != kOccupancyUnknown;
  EXPECT_EQ(seen, 2);
  EXPECT_EQ(grid.dropsAdded(), 1);
}

TEST(ObstacleGrid, TheGlobalMapsCellCountIsKnownWithoutRasterizingIt) {
  ObstacleGrid grid;
  EXPECT_EQ(grid.globalMapCells(), 0) << "nothing seen";
  Beams near, far;
  near.add(1.02f, 0.02f, kObst, -1.0f);
  far.add(501.02f, 400.02f, kObst, -1.0f);
  grid.addScan(0, {0.0, 0.0}, near.hits, near.decisions());
  EXPECT_EQ(grid.globalMapCells(), 1);
  // 500 m x 400 m at 0.05 m: the 2^26-cell bound of a saved map (core/Limits.hpp) is passed without a raster.
  grid.addScan(kSecond, {500.0, 400.0}, far.hits, far.decisions());
  EXPECT_EQ(grid.globalMapCells(), int64_t{10001} * 8001);
  EXPECT_GT(grid.globalMapCells(), kMaxSavedMapCells);
}

TEST(ObstacleGrid, BeamsOutsideTheWindowAreCountedNotAdded) {
  ObstacleGridParams p;
  p.size = 20;  // 1 m
  ObstacleGrid grid(p);
  Beams s;
  s.add(3.0f, 0.0f, kObst, -1.0f);
  s.add(std::numeric_limits<float>::quiet_NaN(), 0.0f, kObst, -1.0f);
  grid.addScan(0, {0.0, 0.0}, s.hits, s.decisions());
  EXPECT_EQ(grid.beamsOutside(), 1);
  EXPECT_EQ(grid.beamsAdded(), 0);
}

TEST(ObstacleGrid, InvalidParametersAreRefusedByName) {
  ObstacleGridParams p;
  p.risky_value = 100;
  const Status s = validateObstacleGridParams(p);
  EXPECT_FALSE(s);
  EXPECT_NE(s.message().find("risky_value"), std::string::npos);
  p = {};
  p.size = 0;
  EXPECT_THROW(ObstacleGrid{p}, std::invalid_argument);
  p = {};
  p.min_log_odds = 1.0;
  EXPECT_NE(validateObstacleGridParams(p).message().find("min_log_odds"), std::string::npos);
}

/// Grid parameters of a robot with 1 cm step limits (the Tetra-DS).
ObstacleGridParams oneCentimetreRobot() {
  ObstacleGridParams p;
  p.max_step_up = 0.01;
  p.max_step_down = 0.01;
  return p;
}

/// A cell's sums after n heights h of standard deviation sigma.
EvidenceCell cellOf(int n, double h, double sigma) {
  EvidenceCell c;
  c.looks = static_cast<float>(n);
  c.height_information = static_cast<float>(n / (sigma * sigma));
  c.height_weighted_sum = static_cast<float>(n * h / (sigma * sigma));
  return c;
}

TEST(ObstacleGrid, TheHeightTestComparesTheMeanWithTheStepLimitInItsStandardDeviations) {
  const ObstacleGridParams p = oneCentimetreRobot();
  // 12 looks of sigma 9.4 mm: the mean's standard deviation is 2.71 mm, so height_z = 3.09 of them above 1 cm
  // is 1.84 cm.
  EXPECT_TRUE(exceedsStepLimit(cellOf(12, 0.0190, 0.0094), p));
  EXPECT_FALSE(exceedsStepLimit(cellOf(12, 0.0180, 0.0094), p));
  EXPECT_FALSE(exceedsStepLimit(cellOf(1, 0.0200, 0.0094), p)) << "one look at 2 cm is noise";
  EXPECT_FALSE(exceedsStepLimit(cellOf(100, 0.0100, 0.0094), p)) << "at the limit: traversable";
  EXPECT_TRUE(exceedsStepLimit(cellOf(12, -0.0190, 0.0094), p)) << "a hole below max_step_down";
  EXPECT_FALSE(exceedsStepLimit(cellOf(0, 0.0, 0.0094), p)) << "no heights";
  ObstacleGridParams off = p;
  off.height_test = false;
  EXPECT_FALSE(exceedsStepLimit(cellOf(12, 0.05, 0.0094), off));
  EXPECT_FALSE(exceedsStepLimit(cellOf(12, 0.05, 0.0094), ObstacleGridParams{})) << "no robot limits: off";
  ObstacleGridParams bad = p;
  bad.height_z = -1.0;
  EXPECT_FALSE(validateObstacleGridParams(bad));
  bad = p;
  bad.max_step_up = -0.01;
  EXPECT_FALSE(validateObstacleGridParams(bad));
}

TEST(ObstacleGrid, ManyNoisyLooksAtALowBoxMakeItAnObstacleWhereEachBeamSaysTraversable) {
  ObstacleGrid grid(oneCentimetreRobot());
  ASSERT_TRUE(grid.hasHeightTest());
  EXPECT_FALSE(ObstacleGrid().hasHeightTest());
  std::mt19937 rng(4);
  std::normal_distribution<float> noise(0.0f, 0.0094f);
  // One scan: 12 beams on a 2 cm box cell and 12 on a floor cell, every one classified traversable near the
  // boundary (the classifier cannot tell a 2 cm box from noise per beam).
  Beams s;
  std::vector<float> heights, sigmas;
  for (int i = 0; i < 12; ++i) {
    s.add(1.01f + 0.003f * i, 0.02f, kTrav, 0.05f);
    heights.push_back(0.02f + noise(rng));
    s.add(2.01f + 0.003f * i, 0.02f, kTrav, 0.05f);
    heights.push_back(noise(rng));
  }
  sigmas.assign(heights.size(), 0.0094f);
  grid.addScan(0, {0.0, 0.0}, s.hits, s.decisions());
  EXPECT_EQ(grid.obstacleOnsets(), 0);
  EXPECT_NE(grid.valueAt(1.02, 0.02, 0), kOccupancyObstacle) << "the beams alone";
  grid.addHeights(0, s.hits, heights, sigmas);
  EXPECT_EQ(grid.heightsAdded(), 24);
  EXPECT_EQ(grid.valueAt(1.02, 0.02, 0), kOccupancyObstacle);
  EXPECT_EQ(grid.valueAt(2.02, 0.02, 0), ObstacleGridParams{}.risky_value)
      << "the floor: risky beams, no obstacle";
  EXPECT_EQ(grid.obstacleOnsets(), 1) << "the box cell turned obstacle once";
  // A NaN height adds nothing.
  const std::vector<float> nan_heights(heights.size(), std::numeric_limits<float>::quiet_NaN());
  grid.addHeights(kSecond, s.hits, nan_heights, sigmas);
  EXPECT_EQ(grid.heightsAdded(), 24);
  // Decay fades both sums alike: the mean stays, its spread grows until the cell no longer passes.
  ObstacleGridParams fast = oneCentimetreRobot();
  fast.decay_time = 1.0;
  ObstacleGrid fading(fast);
  fading.addScan(0, {0.0, 0.0}, s.hits, s.decisions());
  fading.addHeights(0, s.hits, heights, sigmas);
  ASSERT_EQ(fading.valueAt(1.02, 0.02, 0), kOccupancyObstacle);
  EXPECT_NE(fading.valueAt(1.02, 0.02, 3 * kSecond), kOccupancyObstacle);
}

// A beam's height sd: the range noise along its vertical direction and the attitude error times its reach.
TEST(ObstacleGrid, HeightSigmaAddsTheAttitudeErrorTimesTheReach) {
  // A steep near beam: the range noise dominates (URG-04LX, 10 mm, |d_z| 0.94, 0.5 m of reach).
  EXPECT_NEAR(heightSigma(0.010, 0.94, 0.5, 0.0015), std::hypot(0.0094, 0.00075), 1e-12);
  // A grazing beam 5.5 m out: sigma_h is 1 mm, the attitude's 1.5 mrad x 5.5 m is 8.25 mm.
  EXPECT_NEAR(heightSigma(0.010, 0.1, 5.5, 0.0015), std::hypot(0.001, 0.00825), 1e-12);
  EXPECT_EQ(heightSigma(0.010, 0.5, 3.0, 0.0), 0.005);
}

}  // namespace
}  // namespace tread
