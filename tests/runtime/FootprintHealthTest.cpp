#include "tread/runtime/FootprintHealth.hpp"

#include <gtest/gtest.h>

#include "tread/runtime/FixedMaterialSource.hpp"

namespace tread {
namespace {

FootprintHealthParams params() {
  FootprintHealthParams p;
  p.footprint.footprint = {{-0.3, -0.2}, {0.3, -0.2}, {0.3, 0.2}, {-0.3, 0.2}};
  p.footprint.margin = 0.0;
  p.min_beams = 50;
  p.window_beams = 50;
  return p;
}

/// Scan k at x = 0.1 k: ten beams on the robot's path 1 m ahead, every one with the given label.
void addScan(FootprintHealth& h, int k, uint8_t label) {
  ScanResult r;
  r.stamp_ns = 1'000'000'000LL + k * 100'000'000LL;
  r.has_pose = true;
  r.has_features = true;
  r.travelled = 0.1 * k;
  r.features.reset(10);
  r.point_odom.resize(10);
  BeamDecisions d;
  d.reset(10);
  for (size_t b = 0; b < 10; ++b) {
    r.point_odom[b] = Eigen::Vector3f(static_cast<float>(0.1 * k + 1.0), -0.1f + 0.02f * b, 0.0f);
    r.features.valid[b] = 1;
    d.label[b] = label;
  }
  h.addScan(r, d);
  h.onPose(r.stamp_ns, {0.1 * k, 0.0, 0.0}, 0.1 * k);
}

TEST(FootprintHealth, CountsFootprintBeamsLabelledObstacleAndRaisesTheAlarmOnce) {
  FootprintHealth h(params(), fixedMaterial(0));
  const uint8_t trav = labelCode(PredictedLabel::Traversable), obst = labelCode(PredictedLabel::Obstacle);
  for (int k = 0; k < 40; ++k) addScan(h, k, trav);
  ASSERT_EQ(h.byMaterial().size(), 1u);
  const int64_t before = h.byMaterial()[0].footprint_beams;
  EXPECT_GT(before, 200) << "the beams 1 m ahead were driven over 1 m later";
  EXPECT_EQ(h.byMaterial()[0].false_alarms, 0);
  EXPECT_TRUE(h.takeAlarms().empty());
  // The terrain changes: every beam is now labelled obstacle, though the robot drives over them.
  for (int k = 40; k < 70; ++k) addScan(h, k, obst);
  const MaterialHealth& m = h.byMaterial()[0];
  EXPECT_GT(m.false_alarms, 100);
  EXPECT_GT(m.recent_rate, 0.5);
  const auto alarms = h.takeAlarms();
  ASSERT_EQ(alarms.size(), 1u) << "one alarm while the rate stays high";
  EXPECT_EQ(alarms[0].material, 0);
  EXPECT_TRUE(h.takeAlarms().empty());
  EXPECT_NEAR(m.rate(), static_cast<double>(m.false_alarms) / m.footprint_beams, 1e-12);
}

TEST(FootprintHealth, BeamsNeverDrivenOverAreNotCounted) {
  FootprintHealth h(params(), fixedMaterial(0));
  for (int k = 0; k < 5; ++k) addScan(h, k, labelCode(PredictedLabel::Obstacle));
  EXPECT_EQ(h.byMaterial()[0].footprint_beams, 0) << "the robot stopped 0.6 m short of the first hits";
  EXPECT_THROW(FootprintHealth(FootprintHealthParams{}, fixedMaterial(0)), std::invalid_argument);
}

}  // namespace
}  // namespace tread
