// The safe / risky / obstacle forest, spatially cross-validated within KITTI scan 0 (doc/terrain3d.md,
// "Safe / risky / obstacle"): the confusion of the derived levels, the obstacle scores next to the basic
// detector, the kerb band; and the seeded subsampling of a training set.
#include "tread/terrain/TraversabilityTraining.hpp"

#include <cstdio>

#include <gtest/gtest.h>

#include "KittiSequence.hpp"
#include "TerrainTestData.hpp"
#include "tread/terrain/BasicObstacleDetector.hpp"
#include "tread/terrain/TerrainClassMap.hpp"

namespace tread {
namespace {

TEST(TraversabilityTraining, SubsamplingIsSeededAndKeepsRowsWhole) {
  TraversabilityTrainingSet set;
  const int cols = static_cast<int>(traversabilityFeatureNames(0).size());
  for (int i = 0; i < 1000; ++i) {
    for (int c = 0; c < cols; ++c) set.rows.push_back(static_cast<float>(i));
    set.labels.push_back(static_cast<TraversabilityLevel>(i % 3));
  }
  TraversabilityTrainingSet a = set, b = set, c = set;
  subsampleTrainingSet(a, 100, 7);
  subsampleTrainingSet(b, 100, 7);
  subsampleTrainingSet(c, 100, 8);
  ASSERT_EQ(a.size(), 100u);
  ASSERT_EQ(a.rows.size(), 100u * static_cast<size_t>(cols));
  EXPECT_EQ(a.rows, b.rows);
  EXPECT_NE(a.rows, c.rows);
  for (size_t k = 0; k < a.size(); ++k) {
    const float id = a.rows[k * static_cast<size_t>(cols)];
    EXPECT_EQ(a.rows[k * static_cast<size_t>(cols) + static_cast<size_t>(cols) - 1], id);  // one row
    EXPECT_EQ(static_cast<int>(a.labels[k]), static_cast<int>(id) % 3);                    // its label
    if (k) {
      EXPECT_GT(id, a.rows[(k - 1) * static_cast<size_t>(cols)]);  // no repeats
    }
  }
  TraversabilityTrainingSet small = set;
  subsampleTrainingSet(small, 5000, 7);
  EXPECT_EQ(small.rows, set.rows);
}

TEST(TraversabilityTraining, SectorCrossValidationOnASyntheticTurn) {
  // The cross-validation's whole path on a small scan (also what the sanitizer run checks, which leaves the
  // KITTI test below to the Release run): a VLP-16-like turn over a road with a box ahead and one behind.
  const std::vector<DatasetPoint> pts = test::syntheticTurn(test::SyntheticBoxes::AheadAndBehind);
  std::vector<int32_t> labels(pts.size());
  for (size_t i = 0; i < pts.size(); ++i)
    labels[i] = std::abs(std::abs(pts[i].xyz.x()) - 3.0f) < 1e-3f ? 50 : 40;  // building, road
  LabelledScan scan{pts, Eigen::Isometry3d::Identity(), 0.0, labels, "synthetic"};
  TraversabilityCrossValidationParams params;
  params.sectors = 4;  // each fold trains on a sector holding a box
  params.forest.min_sample_count = 5;
  auto r = traversabilitySectorCrossValidation(scan, {}, params);
  ASSERT_TRUE(r) << r.status().message();
  int64_t scored = r->labelled_without_features;
  for (int t = 0; t < 3; ++t) scored += r->confusion.rowTotal(t);
  EXPECT_EQ(scored, r->truth.safe + r->truth.risky + r->truth.obstacle);
  std::printf("synthetic turn, 4 sectors:\n%s", r->confusion.text().c_str());
  ASSERT_GT(r->truth.obstacle, 100);
  EXPECT_GT(r->confusion.rate(2, 2), 0.5);  // the boxes are found by forests that never saw them
  EXPECT_GT(r->confusion.rate(0, 0), 0.9);
  EXPECT_EQ(r->predicted.size(), pts.size());
  // Fewer than two sectors is refused.
  params.sectors = 1;
  EXPECT_FALSE(traversabilitySectorCrossValidation(scan, {}, params));
}

TEST(TraversabilityTraining, SectorCrossValidationOnKittiScan0) {
  TREAD_REQUIRE_SHARED_DATA("semantickitti-00");
  const auto seq = test::readKittiSequence();
  ASSERT_EQ(seq.size(), 6u);
  const test::KittiScanData& s0 = seq.front();
  // The terrain forest's training features, as `terrain3d train` collects them over the six scans.
  const TraversabilityCrossValidationParams params;
  TerrainMapper collector(params.map, nullptr);
  std::vector<std::vector<CellFeature>> updates;
  for (const auto& s : seq)
    if (collector.addScan(s.frame.points, s.pose, s.stamp_s, s.terrain))
      updates.push_back(collector.lastFeatures());
  const auto terrain_features = labelCellFeatures(updates);
  LabelledScan scan{s0.frame.points, s0.pose, s0.stamp_s, s0.frame.labels, "scan 0"};
  auto r = traversabilitySectorCrossValidation(scan, terrain_features, params);
  ASSERT_TRUE(r) << r.status().message();
  std::printf(
      "derived levels, KITTI scan 0: safe %lld, risky %lld (near an obstacle %lld, kerb band %lld, slope "
      "%lld), obstacle %lld, no label %lld\n",
      static_cast<long long>(r->truth.safe), static_cast<long long>(r->truth.risky),
      static_cast<long long>(r->truth.risky_near_obstacle), static_cast<long long>(r->truth.risky_kerb),
      static_cast<long long>(r->truth.risky_slope), static_cast<long long>(r->truth.obstacle),
      static_cast<long long>(r->truth.unknown));
  std::printf(
      "safe / risky / obstacle forest, 8-sector cross-validation, per point (smallest training set %zu):\n%s",
      r->train_points_min, r->confusion.text().c_str());
  // Obstacle against the rest, the per-point scores of the basic detector's table (doc/terrain3d.md).
  test::ObstacleScore forest, basic;
  BasicObstacleDetector det;
  Eigen::Isometry3f to_grid = Eigen::Isometry3f::Identity();
  to_grid.linear() = Eigen::AngleAxisf(static_cast<float>(std::atan2(s0.pose(1, 0), s0.pose(0, 0))),
                                       Eigen::Vector3f::UnitZ())
                         .toRotationMatrix();
  to_grid.translation() = s0.pose.translation().cast<float>();
  det.process(s0.frame.points, std::nullopt, to_grid);
  std::vector<PointObstacle> state;
  det.pointObstacles(to_grid, state);
  int64_t kerb = 0, kerb_basic = 0, kerb_forest_obstacle = 0, kerb_forest_risky = 0;
  for (size_t i = 0; i < s0.frame.points.size(); ++i) {
    const int truth = test::obstacleTruth(s0.frame.labels[i]);
    const TraversabilityLevel p = r->predicted[i];
    forest.add(truth, p == TraversabilityLevel::Unknown ? -1 : p == TraversabilityLevel::Obstacle);
    basic.add(truth, state[i] == PointObstacle::Obstacle ? 1 : state[i] == PointObstacle::Free ? 0 : -1);
    if (r->truth.kerb_band[i]) {
      ++kerb;
      kerb_basic += state[i] == PointObstacle::Obstacle;
      kerb_forest_obstacle += p == TraversabilityLevel::Obstacle;
      kerb_forest_risky += p == TraversabilityLevel::Risky;
    }
  }
  const auto line = [](const char* name, const test::ObstacleScore& s) {
    std::printf("%-7s obstacle precision %.4f recall %.4f F1 %.4f, ground recall %.4f, coverage %.4f\n", name,
                s.precision(), s.recall(), s.f1(), s.groundRecall(), s.coverage());
  };
  line("basic", basic);
  line("forest", forest);
  // The forest's operating points: obstacle where at least k of its trees vote obstacle.
  for (int k = 1; k <= 6; ++k) {
    test::ObstacleScore at;
    for (size_t i = 0; i < s0.frame.points.size(); ++i)
      at.add(test::obstacleTruth(s0.frame.labels[i]),
             r->predicted[i] == TraversabilityLevel::Unknown ? -1 : r->votes[i][2] >= k);
    std::printf("  obstacle votes >= %d: F1 %.4f, ground recall %.4f\n", k, at.f1(), at.groundRecall());
  }
  std::printf(
      "kerb band: %lld points; flagged obstacle by the basic detector %lld, by the forest %lld; risky by "
      "the forest %lld\n",
      static_cast<long long>(kerb), static_cast<long long>(kerb_basic),
      static_cast<long long>(kerb_forest_obstacle), static_cast<long long>(kerb_forest_risky));
  // Every labelled point is scored once (or counted without features); the levels are learnt (far above the
  // majority class's share).
  int64_t scored = r->labelled_without_features;
  for (int t = 0; t < 3; ++t) scored += r->confusion.rowTotal(t);
  EXPECT_EQ(scored, r->truth.safe + r->truth.risky + r->truth.obstacle);
  EXPECT_GT(r->truth.risky_kerb, 0);
  EXPECT_GT(r->confusion.rate(2, 2), 0.8);
  EXPECT_GT(r->confusion.rate(0, 0), 0.8);
  EXPECT_GT(forest.f1(), basic.f1());
}

}  // namespace
}  // namespace tread
