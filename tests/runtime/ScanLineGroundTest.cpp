// ScanLineGround: the robust floor line of one scan and the heights above it.
#include "tread/runtime/ScanLineGround.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace tread {
namespace {

/// A scan line across y in [-1, 1] on a floor z = a + b y with noise, a 2 cm box at y in [0.2, 0.3], a wall
/// from y = 0.8 on, and every 50th beam invalid.
BeamPoints tiltedFloorScan(double a, double b, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  BeamPoints p;
  const int beams = 400;
  p.reset(beams);
  for (int k = 0; k < beams; ++k) {
    const double y = -1.0 + 2.0 * k / (beams - 1);
    double z = a + b * y + n(rng);
    if (y >= 0.2 && y <= 0.3) z += 0.02;
    if (y >= 0.8) z += 0.3 + y;
    p.point[static_cast<size_t>(k)] = Eigen::Vector3f(0.6f, static_cast<float>(y), static_cast<float>(z));
    p.height[static_cast<size_t>(k)] = static_cast<float>(z);
    p.valid[static_cast<size_t>(k)] = k % 50 != 7;
  }
  return p;
}

TEST(ScanLineGround, RecoversTheFloorLineUnderABoxAndAWall) {
  // An attitude error of 1 cm and a cross slope of 2 %: the line takes both, the box stays above it.
  const BeamPoints p = tiltedFloorScan(0.01, 0.02, 0.005, 3);
  ScanLineGround ground;
  std::vector<float> h;
  ASSERT_TRUE(ground.heightsAboveLine(p, h));
  ASSERT_EQ(h.size(), 400u);
  EXPECT_NEAR(ground.intercept(), 0.01, 0.0015);
  EXPECT_NEAR(ground.slope(), 0.02, 0.003);
  EXPECT_GT(ground.beamsInFit(), 250) << "the floor beams, not the wall";
  double box = 0.0, floor = 0.0;
  int nb = 0, nf = 0;
  for (int k = 0; k < 400; ++k) {
    const double y = -1.0 + 2.0 * k / 399;
    if (!p.valid[static_cast<size_t>(k)]) {
      EXPECT_TRUE(std::isnan(h[static_cast<size_t>(k)])) << "invalid beam " << k;
      continue;
    }
    if (y >= 0.2 && y <= 0.3) {
      box += h[static_cast<size_t>(k)];
      ++nb;
    } else if (y < 0.8) {
      floor += h[static_cast<size_t>(k)];
      ++nf;
    }
  }
  EXPECT_NEAR(box / nb, 0.02, 0.003);
  EXPECT_NEAR(floor / nf, 0.0, 0.001);
}

TEST(ScanLineGround, TooFewFloorBeamsGiveNoLineAndNoHeights) {
  BeamPoints p = tiltedFloorScan(0.0, 0.0, 0.005, 4);
  for (int k = 0; k < p.size(); ++k)  // everything but 8 beams far above the support plane
    if (k >= 8) p.point[static_cast<size_t>(k)].z() += 0.5f;
  ScanLineGround ground;
  std::vector<float> h;
  EXPECT_FALSE(ground.heightsAboveLine(p, h));
  ASSERT_EQ(h.size(), 400u);
  for (float v : h) EXPECT_TRUE(std::isnan(v));
  BeamPoints empty;
  EXPECT_FALSE(ground.heightsAboveLine(empty, h));
  EXPECT_TRUE(h.empty());
}

// With each beam's floor offset left out of the fit, the line follows the attitude alone: on a floor of two
// materials, one reading 5 mm high, the line is the attitude's, the high floor reads its 5 mm and a box on it
// its own height above the attitude (as on the calibration floor).
TEST(ScanLineGround, FloorOffsetsLeaveTheMaterialOutOfTheLine) {
  BeamPoints p = tiltedFloorScan(0.01, 0.0, 0.002, 5);
  std::vector<float> offsets(400, 0.0f);
  for (int k = 0; k < 400; ++k) {
    const double y = -1.0 + 2.0 * k / 399;
    // The high-reading floor from y = -0.1 on; the box on it keeps its reading (the offset is the floor's).
    if (y >= -0.1 && y < 0.8) {
      offsets[static_cast<size_t>(k)] = 0.005f;
      if (!(y >= 0.2 && y <= 0.3)) p.point[static_cast<size_t>(k)].z() += 0.005f;
    }
  }
  ScanLineGround ground;
  std::vector<float> h;
  ASSERT_TRUE(ground.heightsAboveLine(p, h, offsets));
  EXPECT_NEAR(ground.intercept(), 0.01, 0.001);
  EXPECT_NEAR(ground.slope(), 0.0, 0.002);
  double box = 0.0, high = 0.0;
  int nb = 0, nh = 0;
  for (int k = 0; k < 400; ++k) {
    const double y = -1.0 + 2.0 * k / 399;
    if (!p.valid[static_cast<size_t>(k)]) continue;
    if (y >= 0.2 && y <= 0.3) {
      box += h[static_cast<size_t>(k)];
      ++nb;
    } else if (y >= -0.1 && y < 0.8) {
      high += h[static_cast<size_t>(k)];
      ++nh;
    }
  }
  EXPECT_NEAR(box / nb, 0.02, 0.002);
  EXPECT_NEAR(high / nh, 0.005, 0.001);
  // Without the offsets the line takes part of the high floor, and the box reads lower than it is.
  ASSERT_TRUE(ground.heightsAboveLine(p, h));
  double box_plain = 0.0;
  for (int k = 0; k < 400; ++k) {
    const double y = -1.0 + 2.0 * k / 399;
    if (p.valid[static_cast<size_t>(k)] && y >= 0.2 && y <= 0.3) box_plain += h[static_cast<size_t>(k)];
  }
  EXPECT_LT(box_plain / nb, 0.02 - 0.0015);
}

}  // namespace
}  // namespace tread
