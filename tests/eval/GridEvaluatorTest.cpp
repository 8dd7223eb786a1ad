#include "tread/eval/GridEvaluator.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <gtest/gtest.h>

namespace tread {
namespace {

constexpr int64_t kStep = 100'000'000;  // 10 Hz [ns]
constexpr int kPoses = 41;              // x = 0 .. 2 m at 0.5 m/s

GridTruthObject box(int id, double x0, double x1, double y0, double y1, bool obstacle, double height) {
  GridTruthObject o;
  o.id = id;
  o.type = "box";
  o.height = height;
  o.obstacle = obstacle;
  o.footprint = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  return o;
}

// The odometry frame of the test: the world turned by 90 deg and shifted by (1, 2), so that a grid only
// lines up with the objects when the evaluator carries it through world_T_odom.
Eigen::Vector2d odomOf(const Eigen::Vector2d& w) {
  return {-w.y() + 1.0, w.x() + 2.0};
}

// A robot 0.5 x 0.4 m (front at x = 0.25) driving along y = 0 from x = 0.02 to x = 2.02 at 0.5 m/s (pose i
// at s = 0.05 i); s_stop at 0.5 m/s with 1 m/s^2 and no reaction time: 0.125 m.
// Objects: 0, a 2 cm box at x 1.3-1.4 on the path (reached at pose 21, x = 1.07, s = 1.05: the front at
// 1.32 is the first past 1.30);
// 1, a box 2 m beside the path; 2, a 1 cm box that is no obstacle; 3, a box behind the start.
// Beams: 0 hits the floor at (0.51, 0.01); 1 hits the box's face (1.3, 0) at poses 17-20, else the floor at
// (1.01, 0.11).
GridTruth handMadeTruth() {
  GridTruth t;
  t.dir = "hand-made";
  t.robot.name = "r";
  t.robot.footprint = {{-0.25, -0.2}, {0.25, -0.2}, {0.25, 0.2}, {-0.25, 0.2}};
  t.robot.wheel_radius = 0.05;
  t.robot.max_speed = 1.0;
  t.robot.max_decel = 1.0;
  t.robot.reaction_time = 0.0;
  t.objects = {box(0, 1.3, 1.4, -0.05, 0.05, true, 0.02), box(1, 1.3, 1.4, 2.0, 2.1, true, 0.02),
               box(2, 0.5, 0.6, 1.0, 1.1, false, 0.01), box(3, -1.05, -0.95, -0.05, 0.05, true, 0.02)};
  t.labels.header.kind = "truth";
  t.labels.header.beam_count = 2;
  t.labels.header.columns = {
      {"class", BeamColumnType::U8}, {"hit_x", BeamColumnType::F32}, {"hit_y", BeamColumnType::F32}};
  for (int i = 0; i < kPoses; ++i) {
    GridTruthPose p;
    p.stamp_ns = i * kStep;
    p.world = Eigen::Vector3d(0.02 + 0.05 * i, 0.0, 0.0);
    const Eigen::Vector2d o = odomOf(p.world.head<2>());
    p.odom = Eigen::Vector3d(o.x(), o.y(), std::numbers::pi / 2);
    t.poses.push_back(p);
    BeamTableRecord rec;
    rec.stamp_ns = p.stamp_ns;
    const bool on_box = i >= 17 && i <= 20;
    rec.columns = {
        {0.0f, on_box ? 1.0f : 0.0f}, {0.51f, on_box ? 1.3f : 1.01f}, {0.01f, on_box ? 0.0f : 0.11f}};
    t.labels.by_stamp[rec.stamp_ns] = static_cast<int>(t.labels.records.size());
    t.labels.records.push_back(rec);
  }
  return t;
}

// A 10 m grid in the odometry frame with the cells at the given world points set to `value`.
GridFrame gridAt(int pose, const std::vector<std::pair<Eigen::Vector2d, int>>& cells) {
  GridFrame g;
  g.stamp_ns = pose * kStep;
  g.resolution = 0.05;
  g.width = g.height = 200;
  g.origin = Eigen::Vector3d(-5.0, -5.0, 0.0);
  g.data.assign(200 * 200, 0);
  for (const auto& [w, value] : cells) {
    const Eigen::Vector2d o = odomOf(w);
    const int c = static_cast<int>(std::floor((o.x() + 5.0) / 0.05));
    const int r = static_cast<int>(std::floor((o.y() + 5.0) / 0.05));
    if (c < 0 || c >= 200 || r < 0 || r >= 200)
      throw std::out_of_range("gridAt: a cell outside the 10 m grid");
    g.data[static_cast<size_t>(r) * 200 + c] = static_cast<int8_t>(value);
  }
  return g;
}

Predictions handMadePredictions() {
  Predictions p;
  p.beam_count = 2;
  for (int i = 0; i < kPoses; ++i) {
    PredictionScan s;
    s.stamp_ns = i * kStep;
    const float floor0 = i == 5 ? -0.1f : 0.3f;  // one false alarm on the floor at (0.51, 0.01)
    float beam1 = 0.4f;
    if (i == 17) beam1 = 0.2f;    // on the box, called traversable
    if (i == 18) beam1 = -0.05f;  // on the box, obstacle, in time (s = 0.90, 0.15 m to go, s_stop 0.125)
    if (i == 20) beam1 = -0.9f;   // on the box, obstacle, too late
    s.score = {floor0, beam1};
    s.label = {static_cast<uint8_t>(floor0 < 0 ? 1 : 0), static_cast<uint8_t>(beam1 < 0 ? 1 : 0)};
    p.scans.push_back(s);
  }
  return p;
}

const Eigen::Vector2d kOnBox(1.35, 0.0), kFloor(0.51, 0.01), kOutside(2.6, 0.0);

TEST(GridEvaluator, ObjectsAreReachedWhereTheFrontMeetsThemOnThePath) {
  const GridTruth truth = handMadeTruth();
  const GridEvaluator ev(truth);
  const GridEvaluation e = ev.result("x");
  ASSERT_EQ(e.objects.size(), 4u);
  EXPECT_EQ(e.objects[0].not_scored, "");
  EXPECT_NEAR(e.objects[0].reach_s, 1.05, 1e-9);
  EXPECT_EQ(e.objects[0].reach_stamp_ns, 21 * kStep);
  EXPECT_EQ(e.objects[1].not_scored, "beside the path");
  EXPECT_EQ(e.objects[2].not_scored, "not an obstacle");
  EXPECT_EQ(e.objects[3].not_scored, "never ahead");
  // Footprint cells: the footprint sweeps x -0.23 .. 2.27, so centres x -0.225 .. 2.225 (50) by y -0.175 ..
  // 0.175 (8) = 400; the cells within a wheel (0.05) plus half a cell diagonal of the on-path box: 6 x 6
  // around it less the 4 corners = 32.
  EXPECT_EQ(ev.corridorCells(), 368);
}

TEST(GridEvaluator, AGridDetectsInTimeOnlyBeforeTheStoppingDistance) {
  const GridTruth truth = handMadeTruth();
  {
    // Occupied at pose 18 (s = 0.90: 0.15 m to the box, s_stop 0.125): in time, 0.025 m to spare. A floor
    // cell at 0.65 counts as false-occupied; one at 64 and one outside the corridor do not.
    GridEvaluator ev(truth);
    ASSERT_TRUE(
        ev.addGrid(gridAt(10, {{kFloor, 65}, {Eigen::Vector2d(1.01, 0.11), 64}, {kOutside, 100}})).isOk());
    ASSERT_TRUE(ev.addGrid(gridAt(18, {{kOnBox, 70}})).isOk());
    const GridEvaluation e = ev.result("early");
    EXPECT_TRUE(e.objects[0].grid_detected);
    EXPECT_NEAR(e.objects[0].grid_spare, 0.025, 1e-9);
    EXPECT_NEAR(e.objects[0].grid_first_distance, 0.15, 1e-9);
    EXPECT_EQ(e.grids, 2);
    EXPECT_EQ(e.corridor_cells, 368);
    EXPECT_EQ(e.grid_false_occupied, 1);
    EXPECT_NEAR(e.gridFalseOccupiedFraction(), 1.0 / 368.0, 1e-12);
    ASSERT_EQ(e.rows.size(), 1u);  // only the on-path 2 cm box is scored
    EXPECT_EQ(e.rows[0].objects, 1);
    EXPECT_EQ(e.rows[0].grid_detected, 1);
  }
  {
    // Occupied first at pose 19 (0.10 m to go < s_stop): seen, but too late to stop.
    GridEvaluator ev(truth);
    ASSERT_TRUE(ev.addGrid(gridAt(19, {{kOnBox, 100}})).isOk());
    const GridEvaluation e = ev.result("late");
    EXPECT_FALSE(e.objects[0].grid_detected);
    EXPECT_NEAR(e.objects[0].grid_first_distance, 0.10, 1e-9);
    EXPECT_FALSE(e.objects[0].grid_first_late);
    EXPECT_EQ(e.rows[0].grid_detected, 0);
    EXPECT_EQ(e.grid_false_occupied, 0);
  }
  {
    // At max_speed (1 m/s: s_stop 0.5 m) the pose-18 grid is late too.
    GridEvaluatorParams at_max;
    at_max.stop_at_max_speed = true;
    GridEvaluator ev(truth, at_max);
    ASSERT_TRUE(ev.addGrid(gridAt(18, {{kOnBox, 70}})).isOk());
    EXPECT_FALSE(ev.result("max").objects[0].grid_detected);
  }
}

TEST(GridEvaluator, SingleScanFiguresAtTheLabelsAndAtTheGridsRate) {
  const GridTruth truth = handMadeTruth();
  GridEvaluator ev(truth);
  ASSERT_TRUE(ev.addGrid(gridAt(10, {{kFloor, 100}})).isOk());
  ASSERT_TRUE(ev.addPredictions(handMadePredictions(), "p.tbt").isOk());
  GridEvaluation e = ev.result("x");
  ASSERT_TRUE(e.has_scans);
  EXPECT_TRUE(e.objects[0].scan_detected);
  EXPECT_FLOAT_EQ(e.objects[0].scan_min_score, -0.05f);  // the -0.9 of pose 20 came too late
  EXPECT_EQ(e.scan_false_occupied, 1);                   // the floor cell at (0.5, 0)
  // The grid's one false-occupied cell allows one: the second-lowest cell score (0.4 at (1.01, 0.11))
  // becomes the threshold, the cell at -0.1 is the one occupied, and the box (-0.05) is detected.
  EXPECT_FLOAT_EQ(e.threshold_at_grid_rate, 0.4f);
  EXPECT_EQ(e.scan_false_occupied_at_threshold, 1);
  EXPECT_EQ(e.rows[0].scan_detected, 1);
  EXPECT_EQ(e.rows[0].scan_detected_at_grid_rate, 1);
  // A grid with no false-occupied cell allows none: threshold -0.1, and -0.05 no longer counts.
  GridEvaluator clean(truth);
  ASSERT_TRUE(clean.addPredictions(handMadePredictions(), "p.tbt").isOk());
  e = clean.result("clean");
  EXPECT_FLOAT_EQ(e.threshold_at_grid_rate, -0.1f);
  EXPECT_EQ(e.scan_false_occupied_at_threshold, 0);
  EXPECT_EQ(e.rows[0].scan_detected_at_grid_rate, 0);
  EXPECT_EQ(e.rows[0].scan_detected, 1);
}

TEST(GridEvaluator, BadGridsAndPredictionsAreBadInput) {
  const GridTruth truth = handMadeTruth();
  GridEvaluator ev(truth);
  ASSERT_TRUE(ev.addGrid(gridAt(10, {})).isOk());
  EXPECT_EQ(ev.addGrid(gridAt(9, {})).code(), StatusCode::BadInput);  // out of time order
  GridFrame short_data = gridAt(11, {});
  short_data.data.pop_back();
  EXPECT_EQ(ev.addGrid(short_data).code(), StatusCode::BadInput);
  Predictions wrong = handMadePredictions();
  wrong.beam_count = 3;
  const Status s = ev.addPredictions(wrong, "p.tbt");
  EXPECT_EQ(s.code(), StatusCode::BadInput);
  EXPECT_NE(s.message().find("p.tbt"), std::string::npos) << s.message();
  Predictions stray = handMadePredictions();
  stray.scans[3].stamp_ns += 1;
  EXPECT_EQ(ev.addPredictions(stray, "p.tbt").code(), StatusCode::BadInput);
}

}  // namespace
}  // namespace tread
