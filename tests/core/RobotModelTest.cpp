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

TEST(RobotModel, StoppingDistanceIsBrakingPlusReactionTravel) {
  // 1 m/s, 0.5 m/s^2, 0.2 s: 1 / (2 * 0.5) = 1 m braking plus 0.2 m before the brakes act.
  EXPECT_DOUBLE_EQ(stoppingDistance(1.0, 0.5, 0.2), 1.2);
  EXPECT_DOUBLE_EQ(stoppingDistance(0.0, 0.5, 0.2), 0.0);
  // Twice the speed: four times the braking distance, twice the reaction travel.
  EXPECT_DOUBLE_EQ(stoppingDistance(2.0, 0.5, 0.2), 4.4);
  RobotModel r;
  r.max_decel = 2.0;
  r.reaction_time = 0.1;
  EXPECT_DOUBLE_EQ(r.stoppingDistanceAt(0.4), 0.16 / 4.0 + 0.04);
}

TEST(RobotModel, FrontIsTheFootprintsLargestX) {
  RobotModel r;
  EXPECT_EQ(r.frontX(), 0.0);
  r.footprint = {{-0.3, -0.2}, {0.25, -0.2}, {0.4, 0.0}, {0.25, 0.2}, {-0.3, 0.2}};
  EXPECT_DOUBLE_EQ(r.frontX(), 0.4);
}

}  // namespace
}  // namespace tread
