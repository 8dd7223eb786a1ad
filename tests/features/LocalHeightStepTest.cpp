#include "tread/features/LocalHeightStep.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace tread {
namespace {

/// (s, z) pairs as the extractor's height profile holds them.
std::vector<Eigen::Vector2d> profileOf(const std::vector<double>& s, const std::vector<double>& z) {
  std::vector<Eigen::Vector2d> p;
  for (size_t i = 0; i < s.size(); ++i) p.emplace_back(s[i], z[i]);
  return p;
}

/// The definition, O(n^2): largest |z_j - z_i| over j != i with arc-length distance <= radius (wrapping if
/// closed); a point with no such j takes, with IsolatedStep::Nearest, the larger |z_j - z_i| over its
/// neighbours in line order (wrapping if closed), and with IsolatedStep::Zero 0.
std::vector<float> bruteForce(const std::vector<double>& s, const std::vector<double>& z, double radius,
                              double period, IsolatedStep isolated = IsolatedStep::Nearest) {
  const size_t n = s.size();
  std::vector<float> h(n, 0.0f);
  for (size_t i = 0; i < n; ++i) {
    double best = 0.0;
    bool any = false;
    for (size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      double ds = std::abs(s[j] - s[i]);
      if (period > 0.0) ds = std::min(ds, period - ds);
      if (ds <= radius) {
        any = true;
        best = std::max(best, std::abs(z[j] - z[i]));
      }
    }
    if (!any && isolated == IsolatedStep::Nearest && n > 1) {
      if (i > 0 || period > 0.0) best = std::max(best, std::abs(z[(i + n - 1) % n] - z[i]));
      if (i + 1 < n || period > 0.0) best = std::max(best, std::abs(z[(i + 1) % n] - z[i]));
    }
    h[i] = static_cast<float>(best);
  }
  return h;
}

TEST(LocalHeightStep, AKerbIsSeenFullHeightWithinTheRadiusAndNotBeyond) {
  // Points every 5 cm; the height steps from 0 to 0.1 m at s = 1 m; radius 0.22 m (no point at the edge).
  std::vector<double> s, z;
  for (int i = 0; i <= 40; ++i) {
    s.push_back(0.05 * i);
    z.push_back(i >= 20 ? 0.1 : 0.0);
  }
  std::vector<float> h(s.size());
  LocalHeightStep step;
  step.compute(profileOf(s, z), 0.22, 0.0, h);
  for (int i = 0; i <= 40; ++i) {
    // s_i lies within 0.22 m of the other side of the step: i in [16, 19] sees 0.1 ahead, [20, 23] behind.
    const bool near = i >= 16 && i <= 23;
    EXPECT_NEAR(h[static_cast<size_t>(i)], near ? 0.1 : 0.0, 1e-7) << "point " << i;
  }
}

TEST(LocalHeightStep, MatchesTheDefinitionOnIrregularOpenAndClosedLines) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> gap(0.0, 0.08), height(-0.05, 0.05);
  std::vector<double> s{0.0}, z{height(rng)};
  for (int i = 1; i < 400; ++i) {
    s.push_back(s.back() + (i % 97 == 0 ? 0.6 : gap(rng)));  // a few gaps wider than the window
    z.push_back(height(rng));
  }
  LocalHeightStep step;
  std::vector<float> h(s.size());
  for (IsolatedStep isolated : {IsolatedStep::Nearest, IsolatedStep::Zero}) {
    for (double radius : {0.0, 0.05, 0.4, 1.5}) {
      for (double period : {0.0, s.back() + 0.03}) {
        step.compute(profileOf(s, z), radius, period, h, isolated);
        const auto ref = bruteForce(s, z, radius, period, isolated);
        for (size_t i = 0; i < s.size(); ++i)
          ASSERT_FLOAT_EQ(h[i], ref[i]) << "radius " << radius << " period " << period << " point " << i;
      }
    }
  }
}

TEST(LocalHeightStep, AnIsolatedPointTakesTheStepToItsNearestNeighbours) {
  // The far end of a tilted scan line: returns 0.5 m apart, farther than the 0.15 m radius, on floor that
  // rises by 2 and then 3 cm. Zero would call each of them perfectly flat.
  const std::vector<double> s{0.0, 0.5, 1.0}, z{0.0, 0.02, 0.05};
  LocalHeightStep step;
  std::vector<float> h(s.size());
  step.compute(profileOf(s, z), 0.15, 0.0, h);
  EXPECT_NEAR(h[0], 0.02, 1e-7);
  EXPECT_NEAR(h[1], 0.03, 1e-7);
  EXPECT_NEAR(h[2], 0.03, 1e-7);
  step.compute(profileOf(s, z), 0.15, 1.5, h);  // closed: the ends are neighbours across the closing gap
  EXPECT_NEAR(h[0], 0.05, 1e-7);
  EXPECT_NEAR(h[1], 0.03, 1e-7);
  EXPECT_NEAR(h[2], 0.05, 1e-7);
  step.compute(profileOf(s, z), 0.15, 0.0, h, IsolatedStep::Zero);
  for (float v : h) EXPECT_EQ(v, 0.0f);
  // A point with a neighbour within the radius is judged by its window alone, even where that window is flat
  // (a step of 0 because its neighbour lies level with it is not an isolated point's 0).
  const std::vector<double> s2{0.0, 0.1, 0.8}, z2{0.0, 0.0, 0.2};
  step.compute(profileOf(s2, z2), 0.15, 0.0, h);
  EXPECT_EQ(h[0], 0.0f);
  EXPECT_EQ(h[1], 0.0f);
  EXPECT_NEAR(h[2], 0.2, 1e-7);
}

TEST(LocalHeightStep, EdgeCasesMatchTheDefinition) {
  LocalHeightStep step;
  auto check = [&](const std::vector<double>& s, const std::vector<double>& z, double radius, double period,
                   double ref_period, const char* what) {
    std::vector<float> h(s.size());
    step.compute(profileOf(s, z), radius, period, h);
    const auto ref = bruteForce(s, z, radius, ref_period);
    for (size_t i = 0; i < s.size(); ++i) EXPECT_FLOAT_EQ(h[i], ref[i]) << what << ", point " << i;
  };
  // Repeated arc lengths (points that project onto the same place) are all inside each other's window.
  check({0.0, 0.0, 0.0, 0.1, 0.1, 0.5}, {0.0, 0.02, -0.01, 0.05, 0.0, 0.3}, 0.05, 0.0, 0.0, "duplicates");
  check({0.0, 0.0, 0.0, 0.1, 0.1, 0.5}, {0.0, 0.02, -0.01, 0.05, 0.0, 0.3}, 0.0, 0.0, 0.0, "duplicates, r 0");
  // A ring closing exactly at its last point, and one whose window is wider than half the ring.
  const std::vector<double> ring_s{0.0, 0.3, 0.6, 0.9}, ring_z{0.0, 0.1, 0.4, -0.2};
  check(ring_s, ring_z, 0.35, 0.9, 0.9, "period = last s");
  check(ring_s, ring_z, 0.7, 1.2, 1.2, "radius > period / 2");
  check({0.0, 0.5}, {0.0, 0.2}, 0.4, 0.8, 0.8, "two-point ring");
  // A period shorter than the line is no closed line: the window does not wrap.
  check(ring_s, ring_z, 0.35, 0.5, 0.0, "period < last s");
}

TEST(LocalHeightStep, EmptyAndSinglePointLines) {
  LocalHeightStep step;
  std::vector<double> s, z;
  std::vector<float> h;
  step.compute(profileOf(s, z), 0.4, 0.0, h);  // nothing to do, no crash
  s = {0.0};
  z = {0.3};
  h = {-1.0f};
  step.compute(profileOf(s, z), 0.4, 1.0, h);
  EXPECT_EQ(h[0], 0.0f);
}

}  // namespace
}  // namespace tread
