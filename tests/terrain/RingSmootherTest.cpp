// RingSmoother: the O(1)-per-point sliding-window average along each ring against its O(k) definition, with
// holes, the seam of the closed ring, tiny rings and the levelling rotation.
#include "tread/terrain/RingSmoother.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

namespace tread {
namespace {

const float kNoPoint = std::numeric_limits<float>::quiet_NaN();

/// The definition: the mean of the valid cells c - h .. c + h (mod columns, each column once).
Eigen::Vector3f bruteForce(const std::vector<Eigen::Vector3f>& ring, int c, int h) {
  const int n = static_cast<int>(ring.size());
  h = std::min(h, (n - 1) / 2);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int count = 0;
  for (int k = -h; k <= h; ++k) {
    const auto& p = ring[static_cast<size_t>(((c + k) % n + n) % n)];
    if (!p.allFinite()) continue;
    sum += p.cast<double>();
    ++count;
  }
  return (sum / count).cast<float>();
}

std::vector<Eigen::Vector3f> randomRings(int rings, int columns, double hole_fraction, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-30.0f, 30.0f);
  std::bernoulli_distribution hole(hole_fraction);
  std::vector<Eigen::Vector3f> v(static_cast<size_t>(rings * columns));
  for (auto& p : v)
    p = hole(rng) ? Eigen::Vector3f(kNoPoint, kNoPoint, kNoPoint) : Eigen::Vector3f(u(rng), u(rng), u(rng));
  return v;
}

TEST(RingSmoother, MatchesTheWindowMeanWithHolesAndTheSeam) {
  for (int h : {0, 1, 5, 12}) {
    for (int columns : {1, 2, 3, 10, 11, 2083}) {
      SCOPED_TRACE("h " + std::to_string(h) + ", columns " + std::to_string(columns));
      const int rings = 3;
      const auto in = randomRings(rings, columns, 0.3, static_cast<unsigned>(h * 1000 + columns));
      std::vector<Eigen::Vector3f> out(in.size());
      RingSmoother(h).smooth(in, rings, columns, Eigen::Matrix3f::Identity(), out);
      for (int r = 0; r < rings; ++r) {
        const std::vector<Eigen::Vector3f> ring(in.begin() + r * columns, in.begin() + (r + 1) * columns);
        for (int c = 0; c < columns; ++c) {
          const auto& got = out[static_cast<size_t>(r * columns + c)];
          if (!ring[static_cast<size_t>(c)].allFinite()) {
            ASSERT_TRUE(std::isnan(got.x()) && std::isnan(got.y()) && std::isnan(got.z())) << c;
            continue;
          }
          ASSERT_LT((got - bruteForce(ring, c, h)).norm(), 1e-4f) << "ring " << r << " column " << c;
        }
      }
    }
  }
}

TEST(RingSmoother, ARunningSumDoesNotDriftOverALongRingFarFromTheOrigin) {
  // 2,083 columns of points 80 m away with 1 mm noise: every mean within 1e-5 m of the definition.
  std::mt19937 rng(5);
  std::normal_distribution<float> noise(0.0f, 0.001f);
  std::vector<Eigen::Vector3f> in(2083);
  for (size_t c = 0; c < in.size(); ++c)
    in[c] = Eigen::Vector3f(80.0f + noise(rng), -60.0f + noise(rng), noise(rng));
  std::vector<Eigen::Vector3f> out(in.size());
  RingSmoother(5).smooth(in, 1, 2083, Eigen::Matrix3f::Identity(), out);
  for (int c = 0; c < 2083; ++c)
    ASSERT_LT((out[static_cast<size_t>(c)] - bruteForce(in, c, 5)).norm(), 1e-5f) << c;
}

TEST(RingSmoother, RotatesTheAveragedPoints) {
  const auto in = randomRings(2, 50, 0.1, 9);
  const Eigen::Matrix3f rot = Eigen::AngleAxisf(0.2f, Eigen::Vector3f::UnitY()).toRotationMatrix() *
                              Eigen::AngleAxisf(-0.1f, Eigen::Vector3f::UnitX()).toRotationMatrix();
  std::vector<Eigen::Vector3f> plain(in.size()), rotated(in.size());
  RingSmoother(3).smooth(in, 2, 50, Eigen::Matrix3f::Identity(), plain);
  RingSmoother(3).smooth(in, 2, 50, rot, rotated);
  for (size_t c = 0; c < in.size(); ++c) {
    if (!in[c].allFinite()) continue;
    ASSERT_LT((rotated[c] - rot * plain[c]).norm(), 1e-4f);
  }
  // Half window 0: the points themselves (rotated).
  std::vector<Eigen::Vector3f> same(in.size());
  RingSmoother(0).smooth(in, 2, 50, Eigen::Matrix3f::Identity(), same);
  for (size_t c = 0; c < in.size(); ++c)
    if (in[c].allFinite()) {
      ASSERT_EQ(same[c], in[c]);
    }
}

TEST(RingSmoother, RefusesANegativeWindowAndShortBuffers) {
  EXPECT_THROW(RingSmoother(-1), std::invalid_argument);
  std::vector<Eigen::Vector3f> in(10), out(9);
  EXPECT_THROW(RingSmoother(1).smooth(in, 2, 5, Eigen::Matrix3f::Identity(), out), std::invalid_argument);
}

}  // namespace
}  // namespace tread
