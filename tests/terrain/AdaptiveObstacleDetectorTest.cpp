// AdaptiveObstacleDetector: the same step is an obstacle on street and free on grass (Table I).
#include "tread/terrain/AdaptiveObstacleDetector.hpp"

#include <gtest/gtest.h>

#include "KittiSequence.hpp"
#include "TerrainTestData.hpp"
#include "tread/terrain/TerrainTraining.hpp"

namespace tread {
namespace {

TEST(AdaptiveObstacleDetector, TheThresholdsFollowTheTerrainClassOfTheCell) {
  // A VLP-16-like turn over a floor 0.7 m below with two 0.3 m boxes: one ahead (x > 0), one behind.
  AdaptiveObstacleDetector det(test::syntheticTurnParams());
  const std::vector<DatasetPoint> pts = test::syntheticTurn(test::SyntheticBoxes::AheadAndBehind);
  det.process(pts, std::nullopt);
  // The map: grass ahead (x >= 0), street behind.
  ClassMapParams mp;
  mp.size = 100;
  TerrainClassMap map(mp);
  for (int gx = -50; gx < 50; ++gx)
    for (int gy = -50; gy < 50; ++gy)
      map.fuse(Eigen::Vector2i(gx, gy), gx >= 0 ? std::array<float, 4>{0.01f, 0.97f, 0.01f, 0.01f}
                                                : std::array<float, 4>{0.97f, 0.01f, 0.01f, 0.01f});
  std::vector<PointObstacle> basic, adaptive;
  std::vector<uint8_t> cls;
  det.basic().pointObstacles(Eigen::Isometry3f::Identity(), basic);
  det.pointObstacles(Eigen::Isometry3f::Identity(), map, adaptive, &cls);
  int ahead = 0, ahead_basic = 0, ahead_adaptive = 0, behind = 0, behind_basic = 0, behind_adaptive = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    // Box faces above their foot only (a point within maxStepHeight of the floor can be stepped onto).
    if (std::abs(std::abs(pts[i].xyz.x()) - 3.0f) > 1e-3f || pts[i].xyz.z() < -0.64f) continue;
    const bool front = pts[i].xyz.x() > 0;
    (front ? ahead : behind) += 1;
    (front ? ahead_basic : behind_basic) += basic[i] == PointObstacle::Obstacle;
    (front ? ahead_adaptive : behind_adaptive) += adaptive[i] == PointObstacle::Obstacle;
    EXPECT_EQ(cls[i], static_cast<uint8_t>(front ? TerrainClass::Grass : TerrainClass::Street));
  }
  ASSERT_GT(ahead, 20);
  ASSERT_GT(behind, 20);
  EXPECT_GT(ahead_basic, ahead * 95 / 100);
  EXPECT_GT(behind_basic, behind * 95 / 100);
  EXPECT_EQ(ahead_adaptive, 0);  // 0.3 m < grass's 0.50 m
  EXPECT_EQ(behind_adaptive, behind_basic);
  // With an empty map the adaptive detector is the basic one.
  TerrainClassMap empty(mp);
  det.pointObstacles(Eigen::Isometry3f::Identity(), empty, adaptive);
  EXPECT_EQ(adaptive, basic);
}

/// The lidar pose's yaw and translation (as `tread terrain3d classify` places the obstacle grid).
Eigen::Isometry3f levelledToGrid(const Eigen::Isometry3d& pose) {
  Eigen::Isometry3f t = Eigen::Isometry3f::Identity();
  t.linear() =
      Eigen::AngleAxisf(static_cast<float>(std::atan2(pose(1, 0), pose(0, 0))), Eigen::Vector3f::UnitZ())
          .toRotationMatrix();
  t.translation() = pose.translation().cast<float>();
  return t;
}

TEST(AdaptiveObstacleDetector, BasicAndAdaptiveSideBySideOnKittiScan0) {
  TREAD_REQUIRE_SHARED_DATA("semantickitti-00");
  const auto seq = test::readKittiSequence();
  ASSERT_EQ(seq.size(), 6u);
  const test::KittiScanData& s0 = seq.front();
  const Eigen::Isometry3f to_grid = levelledToGrid(s0.pose);
  AdaptiveObstacleDetector det;  // the shipped defaults (ground planes on) and Table I
  det.process(s0.frame.points, std::nullopt, to_grid);
  TerrainParams grid_only;  // the paper's rule: the stepHeight / incline grid alone
  grid_only.ground.enabled = false;
  AdaptiveObstacleDetector paper(grid_only);
  paper.process(s0.frame.points, std::nullopt, to_grid);
  const auto predicted = [](PointObstacle p) {
    return p == PointObstacle::Obstacle ? 1 : p == PointObstacle::Free ? 0 : -1;
  };
  // Basic: the street thresholds everywhere.
  std::vector<PointObstacle> state;
  det.basic().pointObstacles(to_grid, state);
  test::ObstacleScore basic, basic_paper;
  for (size_t i = 0; i < state.size(); ++i)
    basic.add(test::obstacleTruth(s0.frame.labels[i]), predicted(state[i]));
  paper.basic().pointObstacles(to_grid, state);
  for (size_t i = 0; i < state.size(); ++i)
    basic_paper.add(test::obstacleTruth(s0.frame.labels[i]), predicted(state[i]));
  // Adaptive, spatially cross-validated: the forest of fold k never saw sector k, whose points it scores. Its
  // training features are those `terrain3d train` collects over the six scans; the map at scan 0 holds the
  // first update (scan 0's own features, as online).
  const ClassMapParams params;
  TerrainMapper collector(params, nullptr);
  std::vector<std::vector<CellFeature>> updates;
  for (const auto& s : seq)
    if (collector.addScan(s.frame.points, s.pose, s.stamp_s, s.terrain))
      updates.push_back(collector.lastFeatures());
  const auto labelled = labelCellFeatures(updates);
  constexpr int kSectors = 8;
  const Eigen::Vector2d origin = s0.pose.translation().head<2>();
  const auto sectorOf = [&](const Eigen::Vector2d& xy) {
    const double az = std::atan2(xy.y() - origin.y(), xy.x() - origin.x());
    return std::min(kSectors - 1,
                    static_cast<int>((az + std::numbers::pi) / (2 * std::numbers::pi) * kSectors));
  };
  test::ObstacleScore adaptive, adaptive_paper;
  std::array<int64_t, 4>
      grass_thresholded{};  // points under the grass thresholds, by truth (0 ground, 1 obstacle)
  std::vector<uint8_t> cls;
  for (int k = 0; k < kSectors; ++k) {
    std::vector<ForestSample> train;
    for (const auto& l : labelled)
      if (sectorOf((l.feature.cell.cast<double>().array() + 0.5) * params.resolution) != k)
        train.push_back({l.feature.f, l.label});
    auto forest = TerrainForest::train(train);
    ASSERT_TRUE(forest) << forest.status().message();
    TerrainMapper mapper(params, &*forest);
    ASSERT_TRUE(mapper.addScan(s0.frame.points, s0.pose, s0.stamp_s));
    det.pointObstacles(to_grid, mapper.map(), state, &cls);
    std::vector<PointObstacle> paper_state;
    paper.pointObstacles(to_grid, mapper.map(), paper_state);
    for (size_t i = 0; i < state.size(); ++i) {
      const Eigen::Vector3d q = s0.pose * s0.frame.points[i].xyz.cast<double>();
      if (sectorOf(q.head<2>()) != k) continue;
      const int truth = test::obstacleTruth(s0.frame.labels[i]);
      adaptive.add(truth, predicted(state[i]));
      adaptive_paper.add(truth, predicted(paper_state[i]));
      if (truth >= 0 && cls[i] == static_cast<uint8_t>(TerrainClass::Grass)) ++grass_thresholded[truth];
    }
  }
  const auto line = [](const char* name, const test::ObstacleScore& s) {
    std::printf(
        "%-15s obstacle precision %.4f recall %.4f F1 %.4f, ground recall %.4f, coverage %.4f "
        "(tp %lld fp %lld fn %lld tn %lld unknown %lld)\n",
        name, s.precision(), s.recall(), s.f1(), s.groundRecall(), s.coverage(), static_cast<long long>(s.tp),
        static_cast<long long>(s.fp), static_cast<long long>(s.fn), static_cast<long long>(s.tn),
        static_cast<long long>(s.unknown));
  };
  std::printf(
      "KITTI scan 0, per point, label map data/label_maps/semantickitti.yaml (Patchwork++: F1 0.955 at "
      "ground recall 0.996):\n");
  line("basic, grid", basic_paper);
  line("adaptive, grid", adaptive_paper);
  line("basic", basic);
  line("adaptive", adaptive);
  std::printf("adaptive: points under the grass thresholds: %lld ground, %lld obstacle\n",
              static_cast<long long>(grass_thresholded[0]), static_cast<long long>(grass_thresholded[1]));
  // Every scored point is scored once by each.
  EXPECT_EQ(basic.tp + basic.fp + basic.fn + basic.tn + basic.unknown,
            adaptive.tp + adaptive.fp + adaptive.fn + adaptive.tn + adaptive.unknown);
  EXPECT_GT(basic_paper.f1(), 0.8);
  EXPECT_GT(adaptive_paper.f1(), 0.8);
  // The goal (Patchwork++'s anchor) with the ground planes, Table I unchanged: F1 >= 0.955 at ground
  // recall >= 0.99 (measured 0.961 at 0.995).
  for (const test::ObstacleScore* s : {&basic, &adaptive}) {
    EXPECT_GE(s->f1(), 0.955);
    EXPECT_GE(s->groundRecall(), 0.99);
    EXPECT_GT(s->coverage(), basic_paper.coverage());  // the planes reach beyond the grid's window
  }
}

}  // namespace
}  // namespace tread
