#pragma once
/// @file Attitude.hpp
/// Chassis attitude relative to the support plane, from an IMU orientation.

#include <optional>

#include <Eigen/Geometry>

namespace tread {

/// Roll and pitch of the robot base relative to the support plane [rad] (REP 103, R = Ry(pitch) Rx(roll)).
struct Attitude {
  double roll = 0.0;
  double pitch = 0.0;
  Eigen::Matrix3d rotation() const {
    return (Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
        .toRotationMatrix();
  }
};

/// True when (x, y, z, w) is finite and its squared norm lies within 5 % of 1, i.e. a rotation up to rounding
/// and float storage; an all-zero quaternion (what drivers publish when they have no estimate) is not.
bool isUsableQuaternion(double x, double y, double z, double w);

/// Attitude from an IMU quaternion (x, y, z, w), yaw dropped. An all-zero, non-finite or far from unit
/// quaternion is invalid (drivers publish zeros when they have no estimate) and gives std::nullopt.
std::optional<Attitude> attitudeFromQuaternion(double x, double y, double z, double w);

/// Yaw (rotation about z, REP 103) of a quaternion (x, y, z, w): atan2(2(wz + xy), w^2 + x^2 - y^2 - z^2),
/// which for a unit quaternion is atan2(2(wz + xy), 1 - 2(y^2 + z^2)) and does not depend on the norm, so a
/// quaternion a few percent off unit gives the same yaw. Not checked: see isUsableQuaternion().
double yawFromQuaternion(double x, double y, double z, double w);

}  // namespace tread
