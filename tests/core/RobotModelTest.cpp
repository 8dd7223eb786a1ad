#include "tread/core/RobotModel.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace tread {
namespace {

TEST(RobotModel, FootprintContains) {
  RobotModel r;
  r.footprint = {{-0.2, -0.2}, {0.2, -0.2}, {0.2, 0.2}, {-0.2, 0.2}};
  EXPECT_TRUE(r.footprintContains({0.0, 0.0}));
  EXPECT_FALSE(r.footprintContains({0.3, 0.0}));
}

}  // namespace
}  // namespace tread
