#include "tread/core/MountPose.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace tread {
namespace {

TEST(MountPose, PositivePitchIsNoseDown) {
  MountPose m{0, 0, 0, 0, 0.3, 0};
  const Eigen::Vector3d fwd = m.rotation() * Eigen::Vector3d::UnitX();
  EXPECT_LT(fwd.z(), 0.0);
  const Eigen::Vector3d rpy = rollPitchYaw(MountPose{0, 0, 0, 0.1, 0.2, 0.3}.rotation());
  EXPECT_NEAR(rpy.x(), 0.1, 1e-12);
  EXPECT_NEAR(rpy.y(), 0.2, 1e-12);
  EXPECT_NEAR(rpy.z(), 0.3, 1e-12);
}

}  // namespace
}  // namespace tread
