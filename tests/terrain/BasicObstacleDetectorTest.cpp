// BasicObstacleDetector: the per-scan fast path (organize, measures, grid) on the shared data: how many of
// the low CASIA kerbs (rings 0-1, 3-6 cm) the paper's 0.05 m street threshold misses, and the labelled KITTI
// scan.
#include "tread/terrain/BasicObstacleDetector.hpp"

#include <cstdio>
#include <functional>
#include <limits>
#include <map>

#include <gtest/gtest.h>

#include "TerrainTestData.hpp"
#include "tread/eval/RocCurve.hpp"
#include "tread/terrain/TerrainConfigFile.hpp"

namespace tread {
namespace {

TEST(BasicObstacleDetector, ThePointRuleJoinsThePlaneAndTheCell) {
  // T_s 0.05 m, T_i 0.35 rad, thickness H 0.125 m.
  constexpr float ts = 0.05f, ti = 0.35f, h0 = 0.125f;
  const StepGridCell step{0.2f, 0.6f, 1}, flat{0.01f, 0.05f, 1}, unseen{0.2f, 0.6f, 0};
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const auto state = [&](float h, const StepGridCell* c) {
    return pointObstacleRule(h, c, ts, ti, h0).state;
  };
  constexpr auto kObstacle = PointObstacle::Obstacle, kFree = PointObstacle::Free;
  // Off the ground: an obstacle whatever the cell says (or without one).
  EXPECT_EQ(state(0.2f, &flat), kObstacle);
  EXPECT_EQ(state(0.2f, nullptr), kObstacle);
  EXPECT_EQ(state(inf, &flat), kObstacle);  // a tilted bin
  // Within the ground's thickness: only on a step cell, and only above the step's foot.
  EXPECT_EQ(state(0.1f, &step), kObstacle);
  EXPECT_EQ(state(0.1f, &flat), kFree);
  EXPECT_EQ(state(0.1f, nullptr), kFree);
  EXPECT_EQ(state(0.1f, &unseen), kFree);
  EXPECT_EQ(state(0.04f, &step), kFree);
  // Deeper than the ground's thickness below the plane on a step cell: the bottom of a hole or a drop-off.
  // Off a step cell, or within the thickness, it is not.
  EXPECT_EQ(state(-0.3f, &step), kObstacle);
  EXPECT_EQ(state(-0.1f, &step), kFree);
  EXPECT_EQ(state(-0.3f, &flat), kFree);
  EXPECT_EQ(state(-0.3f, nullptr), kFree);
  // Without a plane the cell decides alone (the paper's rule); without both, unknown.
  EXPECT_EQ(state(nan, &step), kObstacle);
  EXPECT_EQ(state(nan, &flat), kFree);
  EXPECT_EQ(state(nan, nullptr), PointObstacle::Unknown);
  EXPECT_EQ(state(nan, &unseen), PointObstacle::Unknown);
  EXPECT_TRUE(std::isnan(pointObstacleRule(nan, nullptr, ts, ti, h0).margin));
  // A step limit above the thickness (grass, 0.5 m) moves the plane's limit with it.
  EXPECT_EQ(pointObstacleRule(0.3f, &step, 0.5f, ti, h0).state, kFree);
  EXPECT_EQ(pointObstacleRule(0.6f, &flat, 0.5f, ti, h0).state, kObstacle);
  // The margin: the smaller of the plane's (H - h) / H and, on a seen cell, max(the cell's, (T_s - |h|) /
  // T_s).
  const auto margin = [&](float h, const StepGridCell* c) {
    return pointObstacleRule(h, c, ts, ti, h0).margin;
  };
  const float step_cell = std::max((ts - 0.2f) / ts, (ti - 0.6f) / ti);  // -0.714: the incline decides
  EXPECT_NEAR(margin(0.2f, &flat), (h0 - 0.2f) / h0, 1e-6f);             // -0.6
  EXPECT_NEAR(margin(0.1f, &step), step_cell, 1e-6f);
  EXPECT_NEAR(margin(0.04f, &step), (ts - 0.04f) / ts, 1e-6f);    // +0.2
  EXPECT_NEAR(margin(0.04f, nullptr), (h0 - 0.04f) / h0, 1e-6f);  // +0.68
  EXPECT_NEAR(margin(-0.3f, &step), step_cell, 1e-6f);
  EXPECT_NEAR(margin(-0.1f, &step), (h0 - 0.1f) / h0, 1e-6f);  // +0.2: within the thickness below
  EXPECT_NEAR(margin(nan, &flat), std::max((ts - 0.01f) / ts, (ti - 0.05f) / ti), 1e-6f);
  EXPECT_EQ(margin(inf, &flat), -1.0f);
  // With the planes off (H = 0, every height NaN) the rule is the grid's.
  EXPECT_EQ(pointObstacleRule(nan, &step, ts, ti, 0.0f).state, kObstacle);
}

TEST(BasicObstacleDetector, EveryInputPointGetsAStateAndTheCountsAddUp) {
  // One synthetic VLP-16-like turn over a flat floor 0.7 m below with a 0.3 m box ahead.
  BasicObstacleDetector det(test::syntheticTurnParams());
  std::vector<DatasetPoint> pts = test::syntheticTurn(test::SyntheticBoxes::Ahead);
  pts.push_back(test::polarPoint(0.0, 0.0, 1.0, 20));  // no such ring
  det.process(pts, std::nullopt);
  const OrganizeCounts& c = det.scan().counts;
  EXPECT_EQ(c.placed + c.collided + c.invalid + c.no_ring, pts.size());
  std::vector<PointObstacle> state;
  det.pointObstacles(Eigen::Isometry3f::Identity(), state);
  ASSERT_EQ(state.size(), pts.size());
  EXPECT_EQ(state.back(), PointObstacle::Unknown);
  // The box's face above its foot (more than maxStepHeight over the floor at z = -0.7): a point lower than
  // that can be stepped onto, so the rule leaves it free.
  int on_box = 0, box_flagged = 0, foot = 0, foot_flagged = 0, floor = 0, floor_flagged = 0;
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    const bool box = std::abs(pts[i].xyz.x() - 3.0f) < 1e-3f;
    const bool above_foot = pts[i].xyz.z() > -0.7f + 0.05f + 1e-3f;
    if (box && !above_foot) {
      ++foot;
      foot_flagged += state[i] == PointObstacle::Obstacle;
      continue;
    }
    (box ? on_box : floor) += 1;
    (box ? box_flagged : floor_flagged) += state[i] == PointObstacle::Obstacle;
  }
  ASSERT_GT(on_box, 20);
  ASSERT_GT(foot, 0);
  // At the box's corners the bin's plane leans on the face's lower part (points within the ground's thickness
  // refit it), so a few face points sit near maxStepHeight above it.
  EXPECT_GT(box_flagged, on_box * 95 / 100);
  EXPECT_EQ(foot_flagged, 0);
  // The floor in the box's cells is on the ground plane: free, though its cells are step obstacles.
  EXPECT_EQ(floor_flagged, 0);
  EXPECT_GT(det.grid().obstacleCount(), 0u);
  // The upper rings reach the floor 40 m away, beyond the 30 m half window but within the ground zones (80
  // m): the plane decides them. A point is unknown only without both a cell and a plane.
  EXPECT_GT(det.outsideGrid(), 0u);
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    const bool no_cell = !det.cellOfPoint(i, Eigen::Isometry3f::Identity());
    EXPECT_EQ(state[i] == PointObstacle::Unknown, no_cell && std::isnan(det.groundHeights()[i])) << i;
  }
  // With the ground planes off, the grid decides alone: a cell is one state, and the points outside the
  // window are unknown.
  TerrainParams grid_only = test::syntheticTurnParams();
  grid_only.ground.enabled = false;
  BasicObstacleDetector paper(grid_only);
  paper.process(pts, std::nullopt);
  paper.pointObstacles(Eigen::Isometry3f::Identity(), state);
  int unknown = 0, foot_in_grid = 0;
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    unknown += state[i] == PointObstacle::Unknown;
    foot_in_grid += std::abs(pts[i].xyz.x() - 3.0f) < 1e-3f && state[i] == PointObstacle::Obstacle &&
                    pts[i].xyz.z() <= -0.7f + 0.05f + 1e-3f;
  }
  EXPECT_EQ(static_cast<size_t>(unknown), paper.outsideGrid());
  EXPECT_GT(foot_in_grid, foot * 9 / 10);  // the grid alone flags the foot with the face
  EXPECT_TRUE(std::all_of(paper.groundHeights().begin(), paper.groundHeights().end(),
                          [](float h) { return std::isnan(h); }));
}

/// One labelled road or kerb point of the CASIA frames, rings 0-6, as the shipped casia-vlp16 terrain.yaml
/// sees it.
struct CasiaKerbPoint {
  int ring = 0;
  bool road = false;        ///< road (traversable), else curb
  double step = 0.0;        ///< stepHeight of its cell, the paper's search (K scaled, L = 2)
  double along_step = 0.0;  ///< the same with the neighbours along the ring only (L = 0)
  PointObstacle state = PointObstacle::Unknown;  ///< the per-point rule (ground planes and grid)
  bool grid_obstacle = false;                    ///< its cell under the grid rule alone (the paper's)
};

/// Runs the detector over every labelled CASIA frame and calls `visit` for each road and kerb point on rings
/// 0-6.
/// @return the detector's parameters (for the thresholds).
TerrainParams forEachCasiaKerbPoint(const std::function<void(const CasiaKerbPoint&)>& visit) {
  auto params = loadTerrainConfig((test::sourceDir() / "terrain/config/casia-vlp16.yaml").string());
  EXPECT_TRUE(params) << params.status().message();
  if (!params) return {};
  BasicObstacleDetector det(*params);
  // The rise along the ring alone (the data README: a few centimetres over 10-20 cm at the labelled
  // crossing).
  MeasureParams along_only = params->measures;
  along_only.across_ring_reach = 0;
  const GeometricMeasures along_fn(along_only);
  TerrainMeasures along;
  std::vector<PointObstacle> state;
  for (const auto& [bin, label] : test::labelledCasiaFrames()) {
    auto frame = readCasiaFrame(bin.string());
    EXPECT_TRUE(frame) << frame.status().message();
    if (!frame || !readCasiaLabels(label.string(), *frame)) continue;
    det.process(frame->points, std::nullopt);
    det.pointObstacles(Eigen::Isometry3f::Identity(), state);
    along_fn.compute(det.scan(), std::nullopt, along);
    for (size_t i = 0; i < frame->points.size(); ++i) {
      const int ring = frame->points[i].ring;
      const auto lab = static_cast<CasiaLabel>(frame->labels[i]);
      if (ring < 0 || ring > 6 || (lab != CasiaLabel::Curb && lab != CasiaLabel::Road)) continue;
      const int32_t cell = det.scan().cell_of_point[i];
      EXPECT_GE(cell, 0);
      if (cell < 0) continue;
      const auto c = static_cast<size_t>(cell);
      const auto grid_cell = det.cellOfPoint(i, Eigen::Isometry3f::Identity());
      visit({ring, lab == CasiaLabel::Road, det.measures().step_height[c], along.step_height[c], state[i],
             grid_cell && det.grid().isObstacle(*grid_cell)});
    }
  }
  return *params;
}

struct KerbReport {
  int kerbs = 0;             ///< curb-labelled points on rings 0-1
  int below_step = 0;        ///< stepHeight <= 0.05 m at the point
  int not_obstacle = 0;      ///< its grid cell is not an obstacle (stepHeight and incline rule)
  int not_flagged = 0;       ///< the per-point rule (ground planes and grid) calls it free
  int in_band = 0;           ///< stepHeight in [0.03, 0.06] m
  int along_below_step = 0;  ///< the same with the neighbours along the ring only (L = 0)
  int along_in_band = 0;
  int roads = 0, road_flagged = 0, road_flagged_by_rule = 0;
  std::vector<double> kerb_step, road_step, kerb_along, road_along;
};

TEST(BasicObstacleDetector, ReportsTheLowCasiaKerbsTheStreetThresholdMisses) {
  TREAD_REQUIRE_SHARED_DATA("casia-curb-vlp16");
  KerbReport rep;
  double max_step = 0.0;
  const TerrainParams params = forEachCasiaKerbPoint([&](const CasiaKerbPoint& p) {
    if (p.ring > 1) return;
    if (p.road) {
      ++rep.roads;
      rep.road_flagged += p.grid_obstacle;
      rep.road_flagged_by_rule += p.state == PointObstacle::Obstacle;
      rep.road_step.push_back(p.step);
      rep.road_along.push_back(p.along_step);
      return;
    }
    ++rep.kerbs;
    rep.kerb_step.push_back(p.step);
    rep.not_obstacle += !p.grid_obstacle;
    rep.not_flagged += p.state != PointObstacle::Obstacle;
    rep.in_band += p.step >= 0.03 && p.step <= 0.06;
    rep.along_in_band += p.along_step >= 0.03 && p.along_step <= 0.06;
    rep.kerb_along.push_back(p.along_step);
  });
  max_step = params.grid.max_step_height;
  for (double s : rep.kerb_step) rep.below_step += s <= max_step;
  for (double s : rep.kerb_along) rep.along_below_step += s <= max_step;
  std::printf(
      "CASIA rings 0-1, 10 frames: %d kerb points; stepHeight <= 0.05 m at %d of them (%d in 3-6 cm); "
      "along the ring only (L = 0): %d (%d in 3-6 cm); not in an obstacle cell (stepHeight > 0.05 m and "
      "incline > 20.5 deg): %d. Median stepHeight kerb %.3f m, road %.3f m (along the ring only: %.3f, "
      "%.3f); road points in an obstacle cell: %d of %d. With the ground planes (the per-point rule): kerb "
      "points free %d, road points flagged %d\n",
      rep.kerbs, rep.below_step, rep.in_band, rep.along_below_step, rep.along_in_band, rep.not_obstacle,
      test::median(rep.kerb_step), test::median(rep.road_step), test::median(rep.kerb_along),
      test::median(rep.road_along), rep.road_flagged, rep.roads, rep.not_flagged, rep.road_flagged_by_rule);
  ASSERT_GT(rep.kerbs, 50);
  ASSERT_GT(rep.roads, 500);
  // The point, seen along the ring: the first neighbour beyond x = 5 cm is 5-6 cm away, where a kerb
  // rising a few centimetres over 10-20 cm (after the +-5-column average) has risen less than 5 cm: a 0.05 m
  // threshold misses most of these kerbs along the ring.
  EXPECT_GT(rep.along_below_step, rep.kerbs / 2);
  // The neighbours across the rings (0.45 m farther out, on the kerb top or beyond) see the rise: stepHeight
  // clears 0.05 m at nearly all of them.
  EXPECT_LT(rep.below_step, rep.kerbs / 10);
  // The grid rule needs the incline too: it misses at least what the step threshold misses.
  EXPECT_GE(rep.not_obstacle, rep.below_step);
  // The per-point rule frees what lies less than maxStepHeight above the road's plane: a 3-6 cm kerb is one
  // the robot of Table I's street limit can step onto, so it misses at least as many as the grid.
  EXPECT_GE(rep.not_flagged, rep.not_obstacle);
  // stepHeight still separates them from the road.
  EXPECT_GT(test::median(rep.kerb_step), 2 * test::median(rep.road_step));
}

/// How stepHeight ranks kerbs above road: the ROC AUC (road = the positive, traversable class, so the
/// score is -stepHeight) and the kerb specificity at the threshold that keeps `recall` of the road points.
struct KerbRanking {
  double auc = 0.0, specificity = 0.0;
};
KerbRanking rankKerbs(const std::vector<double>& road, const std::vector<double>& kerb, double recall) {
  std::vector<std::pair<float, bool>> samples;
  for (double s : road) samples.emplace_back(static_cast<float>(-s), true);
  for (double s : kerb) samples.emplace_back(static_cast<float>(-s), false);
  const RocCurve roc = RocCurve::compute(samples);
  KerbRanking out{roc.auc(), 0.0};
  for (const auto& [fpr, tpr] : roc.points())
    if (tpr >= recall) {
      out.specificity = 1.0 - fpr;
      break;
    }
  return out;
}

TEST(BasicObstacleDetector, StepHeightRanksTheCasiaKerbsAboveTheRoad) {
  // The CASIA report, next to the 2D score c (doc/features.md: AUC 0.972, specificity 0.908 at road
  // recall 0.98 on rings 0-6): stepHeight of each labelled road and kerb point's cell, every frame, the
  // shipped casia-vlp16 terrain.yaml, nothing tuned to the frames.
  TREAD_REQUIRE_SHARED_DATA("casia-curb-vlp16");
  // [0]: rings 0-1 (the low rings of the issue), [1]: rings 0-6 (the 2D figures' rings).
  std::vector<double> road[2], kerb[2], road_along, kerb_along;
  std::vector<double> road_by_ring[7];
  forEachCasiaKerbPoint([&](const CasiaKerbPoint& p) {
    if (p.road) road_by_ring[p.ring].push_back(p.step);
    for (int set = 0; set < 2; ++set)
      if (set == 1 || p.ring <= 1) (p.road ? road[set] : kerb[set]).push_back(p.step);
    if (p.ring <= 1) (p.road ? road_along : kerb_along).push_back(p.along_step);
  });
  std::printf("median road stepHeight by ring 0-6 [m]:");
  for (const auto& v : road_by_ring) std::printf(" %.3f", test::median(v));
  std::printf("\n");
  ASSERT_GT(kerb[0].size(), 50u);
  ASSERT_GT(kerb[1].size(), 300u);
  const KerbRanking low = rankKerbs(road[0], kerb[0], 0.98), all = rankKerbs(road[1], kerb[1], 0.98),
                    along_low = rankKerbs(road_along, kerb_along, 0.98);
  std::printf(
      "CASIA stepHeight, 10 frames: rings 0-1 (%zu road, %zu kerb): AUC %.4f, specificity %.3f at road "
      "recall "
      "0.98; along the ring only: AUC %.4f, specificity %.3f; rings 0-6 (%zu road, %zu kerb): AUC %.4f, "
      "specificity %.3f\n",
      road[0].size(), kerb[0].size(), low.auc, low.specificity, along_low.auc, along_low.specificity,
      road[1].size(), kerb[1].size(), all.auc, all.specificity);
  // On the low rings stepHeight nearly separates kerb from road; over rings 0-6 it still ranks them, but the
  // far rings' road points have neighbours across the rings metres away (doc/terrain3d.md), so a threshold
  // that keeps 98 % of the road keeps most kerbs too.
  EXPECT_GT(low.auc, 0.95);
  EXPECT_GT(low.specificity, 0.9);
  EXPECT_GT(all.auc, 0.9);
}

TEST(BasicObstacleDetector, SeparatesTheLabelledKittiScan) {
  TREAD_REQUIRE_SHARED_DATA("semantickitti-00");
  const auto scan = test::kittiScans().front();
  auto frame = readKittiScan(scan.string());
  ASSERT_TRUE(frame) << frame.status().message();
  ASSERT_TRUE(readSemanticKittiLabels(
      (test::kittiDir() / "labels" / (scan.stem().string() + ".label")).string(), *frame));
  BasicObstacleDetector det;  // the shipped defaults: HDL-64E, the paper's K, L, x and street thresholds
  det.process(frame->points, std::nullopt);
  std::vector<PointObstacle> state;
  det.pointObstacles(Eigen::Isometry3f::Identity(), state);
  // Per class: points inside the grid window, and how many are flagged.
  std::map<int, std::pair<int, int>> by_class;
  for (size_t i = 0; i < state.size(); ++i) {
    if (state[i] == PointObstacle::Unknown) continue;
    auto& [n, flagged] = by_class[frame->labels[i]];
    ++n;
    flagged += state[i] == PointObstacle::Obstacle;
  }
  const auto frac = [&](int cls) {
    const auto& [n, f] = by_class[cls];
    return n > 0 ? static_cast<double>(f) / n : -1.0;
  };
  std::printf(
      "KITTI scan 0, the points with a state (a cell in the 60 m window or a ground plane): flagged road "
      "%.3f, "
      "sidewalk %.3f, terrain %.3f, car %.3f, building %.3f, vegetation %.3f; %zu points outside the "
      "window\n",
      frac(40), frac(48), frac(72), frac(10), frac(50), frac(70), det.outsideGrid());
  EXPECT_LT(frac(40), 0.05);
  EXPECT_GT(frac(10), 0.5);
  EXPECT_GT(frac(50), 0.5);
}

}  // namespace
}  // namespace tread
