#include "tread/features/FeatureExtractor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "FeatureTestScenes.hpp"

namespace tread {
namespace {

/// A straight scan line along y at x = 1 with `n` beams 1 cm apart at the given heights.
BeamPoints lineScan(const std::vector<float>& z) {
  BeamPoints p;
  p.reset(static_cast<int>(z.size()));
  for (size_t i = 0; i < z.size(); ++i) {
    p.point[i] = Eigen::Vector3f(1.0f, 0.01f * static_cast<float>(i), z[i]);
    p.height[i] = z[i];
    p.valid[i] = 1;
  }
  return p;
}

void expectNoNaN(const BeamFeatures& f) {
  for (int i = 0; i < f.size(); ++i) {
    const auto b = static_cast<size_t>(i);
    EXPECT_TRUE(std::isfinite(f.d[b]) && std::isfinite(f.r[b]) && std::isfinite(f.residual[b]) &&
                std::isfinite(f.height[b]) && f.point[b].allFinite() && std::isfinite(f.step[b]) &&
                std::isfinite(f.score[b]))
        << "beam " << i;
  }
}

TEST(FeatureExtractor, HandComputedResidualOfABumpOnAFlatFloor) {
  // Flat floor z = 0 with one 1 cm bump: the ground residuals are 0 except the bump, so m_t = 0 and s_t is
  // the floor (3 mm); the guarded mean at the bump is 0, hence r = (0.01 / 0.003)^2 = 11.1.
  std::vector<float> z(201, 0.0f);
  z[100] = 0.01f;
  FeatureConfig cfg;
  cfg.gp.hyper = {0.02, 0.3, 0.002};
  FeatureExtractor fx(201, cfg);
  BeamFeatures f;
  fx.compute(lineScan(z), f, GpMode::Exact);
  ASSERT_EQ(f.valid[100], 1);
  EXPECT_EQ(f.ground[100], 1);  // 1 cm is within the split tolerance: the bump lies inside the ground segment
  EXPECT_NEAR(f.residual_sigma, 0.003, 1e-12);
  EXPECT_NEAR(f.residual[100], 0.01, 1e-6);
  EXPECT_NEAR(f.r[100], (0.01 / 0.003) * (0.01 / 0.003), 0.05);
  // A floor beam within one guard radius (0.15 m) of the bump has the bump left out of its mean: every ground
  // point its mean sees is 0, so its residual is exactly 0.
  for (int i = 86; i <= 114; ++i)
    if (i != 100) {
      EXPECT_NEAR(f.residual[static_cast<size_t>(i)], 0.0, 1e-9) << "beam " << i;
    }
  // Farther away the bump is seen across the guard gap and rings through it a little (the GP's equivalent
  // kernel at this density), but stays a fraction of the bump.
  for (int i = 0; i <= 200; ++i)
    if (i != 100) {
      EXPECT_LT(std::abs(f.residual[static_cast<size_t>(i)]), 0.2 * 0.01) << "beam " << i;
    }
  // Local step: the bump stands 1 cm above every point within step.radius (0.4 m) of it, and so do they
  // below it; beyond 0.4 m the floor is flat. Score at the bump: sqrt(|0.01 - 0| * 0.01) = 0.01 m.
  EXPECT_NEAR(f.step[100], 0.01, 1e-6);
  EXPECT_NEAR(f.step[70], 0.01, 1e-6);
  EXPECT_EQ(f.step[20], 0.0f);
  EXPECT_NEAR(f.score[100], 0.01, 1e-6);
  EXPECT_LT(f.score[70], 0.2 * 0.01);
  fx.compute(lineScan(z), f, GpMode::Fast);
  EXPECT_NEAR(f.r[100], (0.01 / 0.003) * (0.01 / 0.003), 0.05);
}

TEST(FeatureExtractor, FacingAWallGivesNoGroundAndNoNaN) {
  // Every point 0.5 m up (a wall across the path): no segment near the floor.
  FeatureExtractor fx(100, FeatureConfig{});
  BeamFeatures f;
  fx.process(lineScan(std::vector<float>(100, 0.5f)), 0.0, f);
  EXPECT_EQ(f.ground_count, 0);
  for (int i = 0; i < f.size(); ++i) {
    EXPECT_EQ(f.valid[static_cast<size_t>(i)], 0);
    EXPECT_EQ(f.reason[static_cast<size_t>(i)], FeatureReason::NoGround);
    EXPECT_FLOAT_EQ(f.height[static_cast<size_t>(i)], 0.5f);
  }
  expectNoNaN(f);
}

TEST(FeatureExtractor, AllBeamsInvalid) {
  BeamPoints p;
  p.reset(50);
  FeatureExtractor fx(50, FeatureConfig{});
  BeamFeatures f;
  fx.process(p, 0.0, f);
  for (int i = 0; i < 50; ++i) {
    EXPECT_EQ(f.valid[static_cast<size_t>(i)], 0);
    EXPECT_EQ(f.reason[static_cast<size_t>(i)], FeatureReason::InvalidRange);
  }
  expectNoNaN(f);
}

TEST(FeatureExtractor, SingleValidBeam) {
  BeamPoints p;
  p.reset(50);
  p.point[7] = Eigen::Vector3f(1, 0, 0);
  p.height[7] = 0.0f;
  p.valid[7] = 1;
  FeatureExtractor fx(50, FeatureConfig{});
  BeamFeatures f;
  fx.process(p, 0.0, f);
  EXPECT_EQ(f.valid[7], 0);
  EXPECT_EQ(f.reason[7], FeatureReason::NoGround);
  EXPECT_EQ(f.reason[6], FeatureReason::InvalidRange);
  expectNoNaN(f);
}

TEST(FeatureExtractor, WindowThatNeverFillsLeavesDUnavailable) {
  std::vector<float> z(120, 0.0f);
  FeatureExtractor fx(120, FeatureConfig{});
  BeamFeatures f;
  for (int k = 0; k < 50; ++k) fx.process(lineScan(z), 0.0, f);  // parked: no odometry motion
  for (int i = 0; i < f.size(); ++i) {
    EXPECT_EQ(f.valid[static_cast<size_t>(i)], 1);  // r still works
    EXPECT_EQ(f.d_valid[static_cast<size_t>(i)], 0);
    EXPECT_EQ(f.reason[static_cast<size_t>(i)], FeatureReason::WindowCold);
  }
  expectNoNaN(f);
}

TEST(FeatureExtractor, DBecomesAvailableOnceTheRobotHasMoved) {
  std::vector<float> z(120, 0.0f);
  FeatureConfig cfg;
  FeatureExtractor fx(120, cfg);
  BeamFeatures f;
  for (int k = 0; k <= cfg.window.min_entries; ++k) fx.process(lineScan(z), 0.05 * k, f);
  for (int i = 0; i < f.size(); ++i) {
    EXPECT_EQ(f.d_valid[static_cast<size_t>(i)], 1);
    EXPECT_EQ(f.reason[static_cast<size_t>(i)], FeatureReason::Ok);
  }
}

TEST(FeatureExtractor, BoxOnTheBenchmarkScanStandsOutInR) {
  const SensorModel s = test::tiltedSensor("urg04lx");
  std::vector<uint8_t> box;
  const BeamPoints bp = test::benchmarkScan(s, &box);
  FeatureExtractor fx(s.beamCount(), FeatureConfig{});
  fx.configureFor(s);
  BeamFeatures f;
  fx.compute(bp, f);
  std::vector<double> box_r, floor_r;
  for (int i = 0; i < f.size(); ++i) {
    const auto b = static_cast<size_t>(i);
    if (!f.valid[b]) continue;
    (box[b] ? box_r : floor_r).push_back(f.r[b]);
  }
  ASSERT_GT(floor_r.size(), 100u);
  ASSERT_GT(box_r.size(), 5u);
  std::sort(floor_r.begin(), floor_r.end());
  std::sort(box_r.begin(), box_r.end());
  const double box_median = box_r[box_r.size() / 2];
  const double floor_p90 = floor_r[floor_r.size() * 9 / 10];
  std::printf("box r median %.2f (n %zu), floor r median %.3f p90 %.2f\n", box_median, box_r.size(),
              floor_r[floor_r.size() / 2], floor_p90);
  EXPECT_GT(box_median, floor_p90);
}

}  // namespace
}  // namespace tread
