#include "tread/features/RollingWindow.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace tread {
namespace {

BeamPoints flatScan(int n, float z) {
  BeamPoints p;
  p.reset(n);
  for (int i = 0; i < n; ++i) {
    p.point[static_cast<size_t>(i)] = Eigen::Vector3f(1.0f, 0.0f, z);
    p.height[static_cast<size_t>(i)] = z;
    p.valid[static_cast<size_t>(i)] = 1;
  }
  return p;
}

RollingWindowConfig smallConfig() {
  RollingWindowConfig c;
  c.size = 4;
  c.min_entries = 3;
  c.advance_distance = 0.1;
  c.sigma_floor = 0.001;
  return c;
}

TEST(RollingWindow, HandComputedMahalanobisDistance) {
  RollingWindow w(1, smallConfig());
  // Heights 0.00, 0.01, 0.02 at 0.1 m intervals: mean 0.01, sample sd 0.01.
  const float hs[] = {0.00f, 0.01f, 0.02f};
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(w.advance(flatScan(1, hs[k]), 0.1 * k));
  EXPECT_NEAR(w.mean(0), 0.01, 1e-7);
  EXPECT_NEAR(w.sigma(0), 0.01, 1e-7);
  std::vector<float> d(1);
  std::vector<uint8_t> ok(1);
  w.evaluate(flatScan(1, 0.04f), d, ok);
  ASSERT_EQ(ok[0], 1);
  EXPECT_NEAR(d[0], 9.0, 1e-3);  // (0.04 - 0.01)^2 / 0.01^2
}

TEST(RollingWindow, AdvancesWithDistanceNotScans) {
  RollingWindow w(1, smallConfig());
  // A parked robot: a thousand scans, no motion -> one entry, d never available.
  for (int k = 0; k < 1000; ++k) w.advance(flatScan(1, 0.0f), 0.0);
  EXPECT_EQ(w.count(0), 1);
  std::vector<float> d(1);
  std::vector<uint8_t> ok(1);
  w.evaluate(flatScan(1, 0.3f), d, ok);
  EXPECT_EQ(ok[0], 0);
  EXPECT_EQ(d[0], 0.0f);
  // Moving 0.05 m per scan: one entry every other scan.
  for (int k = 1; k <= 10; ++k) w.advance(flatScan(1, 0.0f), 0.05 * k);
  EXPECT_EQ(w.count(0), 4);  // 1 + 5 pushes, capped at size 4
}

TEST(RollingWindow, InvalidRangesNeitherEnterNorGetAFeature) {
  RollingWindow w(2, smallConfig());
  BeamPoints p = flatScan(2, 0.0f);
  p.valid[1] = 0;
  p.height[1] = std::nanf("");
  for (int k = 0; k < 5; ++k) w.advance(p, 0.1 * k);
  EXPECT_EQ(w.count(0), 4);
  EXPECT_EQ(w.count(1), 0);
  std::vector<float> d(2);
  std::vector<uint8_t> ok(2);
  w.evaluate(p, d, ok);
  EXPECT_EQ(ok[0], 1);
  EXPECT_EQ(ok[1], 0);
  EXPECT_TRUE(std::isfinite(d[1]));
}

TEST(RollingWindow, SigmaFloorKeepsFlatHistoryFinite) {
  RollingWindow w(1, smallConfig());
  for (int k = 0; k < 4; ++k) w.advance(flatScan(1, 0.0f), 0.1 * k);
  EXPECT_DOUBLE_EQ(w.sigma(0), 0.001);
  std::vector<float> d(1);
  std::vector<uint8_t> ok(1);
  w.evaluate(flatScan(1, 0.002f), d, ok);
  EXPECT_NEAR(d[0], 4.0, 1e-3);
}

TEST(RollingWindow, KeepOutHookKeepsObstacleValuesOut) {
  RollingWindow w(2, smallConfig());
  const std::vector<uint8_t> keep_out = {0, 1};
  for (int k = 0; k < 3; ++k) w.advance(flatScan(2, 0.0f), 0.1 * k, keep_out);
  EXPECT_EQ(w.count(0), 3);
  EXPECT_EQ(w.count(1), 0);
}

TEST(RollingWindow, RunningMomentsMatchARecomputationAfterLongUse) {
  RollingWindowConfig c = smallConfig();
  c.size = 16;
  c.recompute_every = 1000000;  // rely on Welford add/remove alone
  RollingWindow w(1, c);
  std::mt19937 rng(3);
  std::normal_distribution<float> n(0.0f, 0.004f);
  std::vector<float> last;
  for (int k = 0; k < 20000; ++k) {
    const float z = 0.5f + n(rng);
    ASSERT_TRUE(w.advance(flatScan(1, z), 1.0 * k));
    last.push_back(z);
  }
  double mean = 0.0;
  for (size_t j = last.size() - 16; j < last.size(); ++j) mean += last[j];
  mean /= 16.0;
  double var = 0.0;
  for (size_t j = last.size() - 16; j < last.size(); ++j) var += (last[j] - mean) * (last[j] - mean);
  EXPECT_NEAR(w.mean(0), mean, 1e-9);
  EXPECT_NEAR(w.sigma(0), std::sqrt(var / 15.0), 1e-7);
}

TEST(RollingWindow, RejectsBadConfiguration) {
  RollingWindowConfig c = smallConfig();
  c.min_entries = 1;
  EXPECT_THROW(RollingWindow(3, c), std::invalid_argument);
  EXPECT_THROW(RollingWindow(0, smallConfig()), std::invalid_argument);
}

}  // namespace
}  // namespace tread
