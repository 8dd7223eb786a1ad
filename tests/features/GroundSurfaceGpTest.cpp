#include "tread/features/GroundSurfaceGp.hpp"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "FeatureTestScenes.hpp"
#include "tread/features/FeatureExtractor.hpp"

namespace tread {
namespace {

double maxFastExactDifference(const std::string& preset) {
  const SensorModel s = test::tiltedSensor(preset);
  const BeamPoints bp = test::benchmarkScan(s);
  FeatureExtractor fx(s.beamCount(), FeatureConfig{});
  fx.configureFor(s);
  BeamFeatures fast, exact;
  fx.compute(bp, fast, GpMode::Fast);
  fx.compute(bp, exact, GpMode::Exact);
  double worst = 0.0;
  int compared = 0;
  for (int i = 0; i < fast.size(); ++i) {
    if (!fast.valid[static_cast<size_t>(i)] || !exact.valid[static_cast<size_t>(i)]) continue;
    worst = std::max(worst, static_cast<double>(std::abs(fast.residual[static_cast<size_t>(i)] -
                                                         exact.residual[static_cast<size_t>(i)])));
    ++compared;
  }
  EXPECT_GT(compared, 100) << preset;
  std::printf("%s: max |mean_fast - mean_exact| = %.3f mm over %d beams\n", preset.c_str(), worst * 1e3,
              compared);
  return worst;
}

TEST(GroundSurfaceGp, FastMatchesExactWithinOneMillimetreOnPlanarBenchmarkScans) {
  EXPECT_LE(maxFastExactDifference("lms111"), 1e-3);
  EXPECT_LE(maxFastExactDifference("urg04lx"), 1e-3);
}

#ifndef TREAD_SANITIZE_BUILD
// The exact GP on an 1,800-beam ring is ~2 GFLOP: too slow under the sanitizers.
TEST(GroundSurfaceGp, FastMatchesExactWithinOneMillimetreOnTheRingBenchmarkScan) {
  EXPECT_LE(maxFastExactDifference("vlp16_ring"), 1e-3);
}
#endif

TEST(GroundSurfaceGp, GuardKeepsABumpFromPullingTheSurfaceOntoItself) {
  // 201 points on a flat line z = 0, one bump of 1 cm in the middle, all of it training data.
  std::vector<Eigen::Vector3d> p;
  std::vector<double> s;
  std::vector<uint8_t> g;
  for (int i = 0; i <= 200; ++i) {
    p.emplace_back(0.01 * i, 0.0, i == 100 ? 0.01 : 0.0);
    s.push_back(0.01 * i);
    g.push_back(1);
  }
  GroundGpConfig c;
  c.hyper = {0.02, 0.3, 0.002};
  GroundSurfaceGp gp(c);
  std::vector<double> fast(p.size()), exact(p.size());
  ASSERT_TRUE(gp.predictFast(p, s, g, Eigen::Vector3d::Zero(), fast));
  ASSERT_TRUE(gp.predictExact(p, s, g, Eigen::Vector3d::Zero(), exact));
  // All the other training targets are 0, so the guarded mean at the bump is 0 exactly.
  EXPECT_NEAR(exact[100], 0.0, 1e-12);
  EXPECT_NEAR(fast[100], 0.0, 1e-9);
  // Without the guard the GP would follow the bump: sanity-check that with a plain fit.
  SquaredExponentialGp plain(c.hyper);
  std::vector<Eigen::Vector2d> xy;
  std::vector<double> z;
  for (const auto& q : p) {
    xy.emplace_back(q.x(), q.y());
    z.push_back(q.z());
  }
  ASSERT_TRUE(plain.fit(xy, z, 0.0));
  EXPECT_GT(plain.mean(xy[100]), 1e-4);
}

TEST(GroundSurfaceGp, TooFewGroundPointsGiveNoSurface) {
  std::vector<Eigen::Vector3d> p = {{0, 0, 0}, {0.1, 0, 0}};
  std::vector<double> s = {0.0, 0.1};
  std::vector<uint8_t> g = {1, 1};
  GroundSurfaceGp gp(GroundGpConfig{});
  std::vector<double> m(2, -7.0);
  EXPECT_FALSE(gp.predictFast(p, s, g, Eigen::Vector3d::Zero(), m));
  EXPECT_FALSE(gp.predictExact(p, s, g, Eigen::Vector3d::Zero(), m));
  EXPECT_EQ(m[0], -7.0);
}

}  // namespace
}  // namespace tread
