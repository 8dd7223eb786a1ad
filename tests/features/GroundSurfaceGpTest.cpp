#include "tread/features/GroundSurfaceGp.hpp"

#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "FeatureTestScenes.hpp"
#include "tread/features/FeatureExtractor.hpp"

namespace tread {
namespace {

/// @param beam_noise pass the beams' |d_z| so that each ground point carries its own height noise.
double maxFastExactDifference(const std::string& preset, bool beam_noise = false) {
  const SensorModel s = test::tiltedSensor(preset);
  const BeamPoints bp = test::benchmarkScan(s);
  FeatureExtractor fx(s.beamCount(), FeatureConfig{});
  fx.configureFor(s);
  std::vector<double> vertical;
  if (beam_noise)
    for (int i = 0; i < s.beamCount(); ++i) vertical.push_back(s.verticalComponent(i, s.mount()));
  BeamFeatures fast, exact;
  fx.compute(bp, fast, GpMode::Fast, vertical);
  fx.compute(bp, exact, GpMode::Exact, vertical);
  double worst = 0.0;
  int compared = 0;
  for (int i = 0; i < fast.size(); ++i) {
    if (!fast.valid[static_cast<size_t>(i)] || !exact.valid[static_cast<size_t>(i)]) continue;
    worst = std::max(worst, static_cast<double>(std::abs(fast.residual[static_cast<size_t>(i)] -
                                                         exact.residual[static_cast<size_t>(i)])));
    ++compared;
  }
  EXPECT_GT(compared, 100) << preset;
  std::printf("%s%s: max |mean_fast - mean_exact| = %.3f mm over %d beams\n", preset.c_str(),
              beam_noise ? " (beam noise)" : "", worst * 1e3, compared);
  return worst;
}

TEST(GroundSurfaceGp, FastMatchesExactWithinOneMillimetreOnPlanarBenchmarkScans) {
  EXPECT_LE(maxFastExactDifference("lms111"), 1e-3);
  EXPECT_LE(maxFastExactDifference("urg04lx"), 1e-3);
}

TEST(GroundSurfaceGp, FastMatchesExactWithinOneMillimetreWithEachBeamsOwnNoise) {
  EXPECT_LE(maxFastExactDifference("lms111", true), 1e-3);
  EXPECT_LE(maxFastExactDifference("urg04lx", true), 1e-3);
}

TEST(GroundSurfaceGp, BeamNoiseAveragesANoisyClusterInsteadOfFollowingIt) {
  // A flat floor z = 0 along 3 m of scan line, 1 cm apart: the first half seen by steep near beams (height
  // noise 12 mm), the second by shallow far ones (1 mm). Beams 1.0-1.3 m are not ground (split-and-merge
  // found no segment there), so their mean comes from both clusters across the guard. With sn alone the GP
  // trusts the noisy cluster as much as the clean one and follows its wiggles into the gap; told each point's
  // noise it averages them. Mean absolute error of the gap's surface over 40 noise draws.
  GroundGpConfig c;  // the defaults: sf 2 cm, l 0.5 m, sn 5 mm
  GroundSurfaceGp gp(c);
  std::mt19937 rng(7);
  std::normal_distribution<double> unit(0.0, 1.0);
  double err_plain = 0.0, err_beam = 0.0;
  int count = 0;
  for (int draw = 0; draw < 40; ++draw) {
    std::vector<Eigen::Vector3d> p;
    std::vector<double> s, var;
    std::vector<uint8_t> g;
    for (int i = 0; i <= 300; ++i) {
      const double x = 0.01 * i;
      const double sigma = x < 1.15 ? 0.012 : 0.001;
      p.emplace_back(x, 0.0, sigma * unit(rng));
      s.push_back(x);
      var.push_back(sigma * sigma);
      g.push_back(x >= 1.0 && x < 1.3 ? 0 : 1);
    }
    std::vector<double> plain(p.size()), beam(p.size()), beam_exact(p.size());
    gp.setExtraVariance({});
    ASSERT_TRUE(gp.predictFast(p, s, g, Eigen::Vector3d::Zero(), plain));
    gp.setExtraVariance(var);
    ASSERT_TRUE(gp.predictFast(p, s, g, Eigen::Vector3d::Zero(), beam));
    ASSERT_TRUE(gp.predictExact(p, s, g, Eigen::Vector3d::Zero(), beam_exact));
    for (size_t i = 0; i < p.size(); ++i) {
      EXPECT_NEAR(beam[i], beam_exact[i], 1e-3);
      if (g[i]) continue;
      err_plain += std::abs(plain[i]);
      err_beam += std::abs(beam[i]);
      ++count;
    }
  }
  err_plain /= count;
  err_beam /= count;
  std::printf("gap surface mean |error|: %.2f mm with sn alone, %.2f mm with each beam's noise\n",
              err_plain * 1e3, err_beam * 1e3);
  EXPECT_LT(err_beam, 0.6 * err_plain);
}

#ifndef TREAD_SANITIZE_BUILD
// The exact GP on an 1,800-beam ring is ~2 GFLOP: too slow under the sanitizers.
TEST(GroundSurfaceGp, FastMatchesExactWithinOneMillimetreOnTheRingBenchmarkScan) {
  EXPECT_LE(maxFastExactDifference("vlp16_ring"), 1e-3);
  // The closed ring's padded copies take their original point's weight.
  EXPECT_LE(maxFastExactDifference("vlp16_ring", true), 1e-3);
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
