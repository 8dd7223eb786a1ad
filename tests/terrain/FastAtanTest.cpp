// FastAtan: the polynomial atan2 against libm over every direction and every rise over run.
#include "tread/terrain/FastAtan.hpp"

#include <gtest/gtest.h>

namespace tread {
namespace {

TEST(FastAtan, Atan2WithinOneHundredThousandthOfARadianEverywhere) {
  double worst = 0.0;
  for (int k = 0; k <= 200000; ++k) {
    const double a = -std::numbers::pi + 2 * std::numbers::pi * k / 200000;
    for (double r : {1e-3, 1.0, 80.0}) {
      const auto x = static_cast<float>(r * std::cos(a)), y = static_cast<float>(r * std::sin(a));
      worst =
          std::max(worst, std::abs(std::remainder(fastAtan2(y, x) - std::atan2(y, x), 2 * std::numbers::pi)));
    }
  }
  EXPECT_LT(worst, 1e-5);
  // The axes and the corners exactly where libm has them (up to float rounding of pi).
  EXPECT_FLOAT_EQ(fastAtan2(0.0f, 1.0f), 0.0f);
  EXPECT_FLOAT_EQ(fastAtan2(1.0f, 0.0f), std::numbers::pi_v<float> / 2);
  EXPECT_FLOAT_EQ(fastAtan2(-1.0f, 0.0f), -std::numbers::pi_v<float> / 2);
  EXPECT_FLOAT_EQ(fastAtan2(0.0f, -1.0f), std::numbers::pi_v<float>);
  EXPECT_EQ(fastAtan2(0.0f, 0.0f), 0.0f);
  EXPECT_LT(std::abs(fastAtan2(1.0f, 1.0f) - std::numbers::pi_v<float> / 4), 2e-6f);
}

TEST(FastAtan, RiseAngleMatchesAtan2OverTheFirstQuadrant) {
  double worst = 0.0;
  for (int i = 0; i <= 2000; ++i)
    for (int j = 0; j <= 200; ++j) {
      const float dz = 0.001f * static_cast<float>(i), run = 0.01f * static_cast<float>(j);
      const float got = riseAngle(dz, run);
      ASSERT_GE(got, 0.0f);
      ASSERT_LE(got, std::numbers::pi_v<float> / 2 + 1e-6f);
      worst = std::max(worst, std::abs(static_cast<double>(got) - std::atan2(dz, run)));
    }
  EXPECT_LT(worst, 1e-5);
  EXPECT_EQ(riseAngle(0.0f, 0.0f), 0.0f);
}

}  // namespace
}  // namespace tread
