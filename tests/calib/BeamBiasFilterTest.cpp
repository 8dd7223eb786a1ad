#include "tread/calib/BeamBiasFilter.hpp"

#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

namespace tread {
namespace {

TEST(BeamBiasFilter, LargePriorGivesTheMeanAndItsVariance) {
  BeamBiasFilter f(2, 1e6);
  std::mt19937_64 g(7);
  std::normal_distribution<double> z(0.004, 0.003);
  double sum = 0.0;
  const int n = 500;
  for (int k = 0; k < n; ++k) {
    const double v = z(g);
    sum += v;
    f.update(1, v, 0.003 * 0.003);
  }
  EXPECT_NEAR(f.height(1), sum / n, 1e-9);
  EXPECT_NEAR(f.variance(1), 0.003 * 0.003 / n, 1e-12);
  EXPECT_EQ(f.count(1), n);
  // The untouched bin keeps its prior.
  EXPECT_EQ(f.height(0), 0.0);
  EXPECT_EQ(f.variance(0), 1e6);
  EXPECT_EQ(f.count(0), 0);
}

TEST(BeamBiasFilter, SmallPriorShrinksTowardZeroAsEquationsOneAndTwoSay) {
  // With prior variance v0 and n measurements of equal noise s^2 the filter is the Bayesian posterior:
  // h = sum z / (n + s^2 / v0), v = 1 / (1 / v0 + n / s^2).
  const double v0 = 1e-6, s2 = 4e-6;
  BeamBiasFilter f(1, v0);
  for (int k = 0; k < 4; ++k) f.update(0, 0.01, s2);
  EXPECT_NEAR(f.height(0), 4 * 0.01 / (4 + s2 / v0), 1e-12);
  EXPECT_NEAR(f.variance(0), 1.0 / (1.0 / v0 + 4 / s2), 1e-15);
}

TEST(BeamBiasFilter, RejectsBadConstruction) {
  EXPECT_THROW(BeamBiasFilter(-1), std::invalid_argument);
  EXPECT_THROW(BeamBiasFilter(3, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace tread
