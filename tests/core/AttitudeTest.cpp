#include "tread/core/Attitude.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace tread {
namespace {

TEST(Attitude, ZeroQuaternionIsInvalid) {
  EXPECT_FALSE(attitudeFromQuaternion(0, 0, 0, 0));
  EXPECT_FALSE(attitudeFromQuaternion(std::nan(""), 0, 0, 1));
  auto a = attitudeFromQuaternion(0, std::sin(0.05), 0, std::cos(0.05));
  ASSERT_TRUE(a);
  EXPECT_NEAR(a->pitch, 0.1, 1e-9);
  EXPECT_NEAR(a->roll, 0.0, 1e-9);
}

}  // namespace
}  // namespace tread
