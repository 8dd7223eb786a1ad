#include "tread/core/PoseTrack.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

namespace tread {
namespace {

constexpr int64_t kS = 1'000'000'000;

PlanarPose pose(double t_s, double x, double y, double yaw) {
  return {static_cast<int64_t>(std::llround(t_s * 1e9)), x, y, yaw};
}

TEST(PoseTrack, InterpolatesPositionAndYawAlongTheShorterArc) {
  PoseTrack t;
  t.add(pose(0, 0, 0, 3.0));
  t.add(pose(1, 2, 4, -3.0));  // +3.0 -> -3.0 rad is 0.283 rad through +pi, not 6 rad the long way
  const auto p = t.at(kS / 2);
  ASSERT_TRUE(p);
  EXPECT_DOUBLE_EQ(p->x, 1.0);
  EXPECT_DOUBLE_EQ(p->y, 2.0);
  EXPECT_NEAR(std::abs(p->yaw), std::numbers::pi, 1e-9);
}

TEST(PoseTrack, OutsideTheTrackOnlyWithinTheExtrapolationAllowance) {
  PoseTrack t;
  t.add(pose(1, 0, 0, 0));
  t.add(pose(2, 1, 0, 0));
  EXPECT_FALSE(t.at(kS / 2));
  EXPECT_FALSE(t.at(3 * kS));
  ASSERT_TRUE(t.at(kS / 2, kS));
  EXPECT_DOUBLE_EQ(t.at(kS / 2, kS)->x, 0.0);  // held, not extrapolated
  EXPECT_DOUBLE_EQ(t.at(3 * kS, kS)->x, 1.0);
  EXPECT_FALSE(PoseTrack().at(0, kS));
}

TEST(PoseTrack, PredictExtrapolatesAtTheLastSegmentsVelocity) {
  PoseTrack t;
  t.add(pose(0, 0, 0, 0.0));
  t.add(pose(1, 1, 0, 0.5));
  const auto p = t.predict(kS + kS / 2, kS);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x, 1.5, 1e-12);
  EXPECT_NEAR(p->yaw, 0.75, 1e-12);
  EXPECT_FALSE(t.predict(3 * kS, kS));
  EXPECT_NEAR(t.predict(kS / 2, kS)->x, 0.5, 1e-12);  // inside the track: interpolation
}

TEST(PoseTrack, DistanceIsThePathLengthNotTheDisplacement) {
  PoseTrack t;
  t.add(pose(0, 0, 0, 0));
  t.add(pose(1, 3, 0, 0));
  t.add(pose(2, 3, 4, 0));
  t.add(pose(3, 0, 4, 0));
  EXPECT_DOUBLE_EQ(t.distanceAt(0), 0.0);
  EXPECT_DOUBLE_EQ(t.distanceAt(kS / 2), 1.5);
  EXPECT_DOUBLE_EQ(t.distanceAt(2 * kS), 7.0);
  EXPECT_DOUBLE_EQ(t.distanceAt(10 * kS), 10.0);  // clamped to the end
  EXPECT_DOUBLE_EQ(t.distanceAt(-kS), 0.0);
}

TEST(PoseTrack, OutOfOrderPosesAreDroppedAndCounted) {
  PoseTrack t;
  t.add(pose(1, 0, 0, 0));
  t.add(pose(0.5, 5, 5, 0));
  t.add(pose(2, 1, 0, 0));
  EXPECT_EQ(t.size(), 2u);
  EXPECT_EQ(t.droppedOutOfOrder(), 1);
  EXPECT_DOUBLE_EQ(t.distanceAt(2 * kS), 1.0);
}

TEST(PoseTrack, NonFinitePosesAreDroppedAndCountedSoThePathLengthStaysFinite) {
  PoseTrack t;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  t.add(pose(1, 0, 0, 0));
  t.add(pose(1.5, nan, 0, 0));
  t.add(pose(1.6, 0, std::numeric_limits<double>::infinity(), 0));
  t.add(pose(1.7, 0.5, 0, nan));
  t.add(pose(2, 1, 0, 0));
  EXPECT_EQ(t.size(), 2u);
  EXPECT_EQ(t.droppedNotFinite(), 3);
  EXPECT_EQ(t.droppedOutOfOrder(), 0);
  EXPECT_DOUBLE_EQ(t.distanceAt(2 * kS), 1.0);
  ASSERT_TRUE(t.at(1.5 * kS));
  EXPECT_DOUBLE_EQ(t.at(1.5 * kS)->x, 0.5);
}

TEST(PoseTrack, WindowBoundsMemoryAndKeepsTheCumulativeDistance) {
  PoseTrack t(10 * kS);
  for (int i = 0; i <= 1000; ++i) t.add(pose(0.1 * i, 0.01 * i, 0, 0));  // 100 s at 0.1 m/s
  EXPECT_LE(t.size(), 102u);  // 10 s of poses at 10 Hz, plus the one straddling the window edge
  EXPECT_GT(t.expired(), 800);
  EXPECT_GE(t.poses().front().stamp_ns, 89 * kS);
  // Path length still counts from the very first pose.
  EXPECT_NEAR(t.distanceAt(100 * kS), 10.0, 1e-9);
  EXPECT_NEAR(t.distanceAt(95 * kS), 9.5, 1e-9);
  // Before the window: the oldest kept pose answers.
  EXPECT_NEAR(t.distanceAt(0), t.distanceAt(t.poses().front().stamp_ns), 1e-12);
}

TEST(PoseTrack, MaxPosesBoundsATrackWithDenseStamps) {
  PoseTrack t(PoseTrack::kDefaultWindowNs, 50);
  for (int i = 0; i < 500; ++i) t.add(pose(1e-4 * i, 0, 0, 0));
  EXPECT_EQ(t.size(), 50u);
}

TEST(PoseTrack, UnboundedKeepsEverything) {
  PoseTrack t = PoseTrack::unbounded();
  for (int i = 0; i < 5000; ++i) t.add(pose(1.0 * i, 0, 0, 0));
  EXPECT_EQ(t.size(), 5000u);
  EXPECT_EQ(t.expired(), 0);
}

}  // namespace
}  // namespace tread
