// Imu and Odometry messages as the pipeline's samples (io/MessageConversion.hpp).
#include "tread/io/MessageConversion.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tread {
namespace {

ImuMessage levelImu() {
  ImuMessage m;
  m.stamp_ns = 5;
  m.orientation = {0, 0, 0, 1};  // identity: what a ROS 2 message holds before a driver writes it
  m.angular_velocity = {0.1, -0.2, 0.3};
  return m;
}

TEST(MessageConversion, AnImuOrientationIsAnAttitudeUnlessMarkedUnavailable) {
  ImuMessage m = levelImu();
  ImuSample s = toImuSample(m);
  ASSERT_TRUE(s.attitude.has_value());
  EXPECT_EQ(s.stamp_ns, 5);
  // sensor_msgs/Imu.msg: orientation_covariance[0] = -1 means "no orientation estimate; ignore it".
  m.orientation_covariance[0] = kImuFieldUnavailable;
  s = toImuSample(m);
  EXPECT_FALSE(s.attitude.has_value());
  EXPECT_DOUBLE_EQ(s.angular_velocity.z(), 0.3);  // the gyro is still read
}

TEST(MessageConversion, AnAngularVelocityMarkedUnavailableIsNoRotation) {
  ImuMessage m = levelImu();
  m.angular_velocity_covariance[0] = kImuFieldUnavailable;
  const ImuSample s = toImuSample(m);
  EXPECT_TRUE(s.attitude.has_value());
  EXPECT_EQ(s.angular_velocity, Eigen::Vector3d::Zero());
}

TEST(MessageConversion, AnAllZeroQuaternionHasNoAttitudeAndAZeroStampTakesTheLogTime) {
  ImuMessage m = levelImu();
  m.orientation = {0, 0, 0, 0};
  m.stamp_ns = 0;
  const ImuSample s = toImuSample(m, 42);
  EXPECT_FALSE(s.attitude.has_value());
  EXPECT_EQ(s.stamp_ns, 42);
}

TEST(MessageConversion, AnOdometryOrientationThatIsNoRotationHasNoYaw) {
  OdometryMessage m;
  m.stamp_ns = 7;
  m.orientation = {0, 0, 0, 0};
  EXPECT_TRUE(std::isnan(toOdometrySample(m).pose.yaw));
  m.orientation = {0, 0, std::sin(0.25), std::cos(0.25)};  // yaw 0.5 rad
  EXPECT_NEAR(toOdometrySample(m).pose.yaw, 0.5, 1e-12);
}

}  // namespace
}  // namespace tread
