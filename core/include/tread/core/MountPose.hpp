#pragma once
/// @file MountPose.hpp
/// A sensor's pose on the robot base, REP 103 frames (x forward, y left, z up; metres, radians).

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace tread {

/// Pose (x, y, z, roll, pitch, yaw) of a frame in its parent, fixed-axis roll-pitch-yaw:
/// R = Rz(yaw) * Ry(pitch) * Rx(roll). With this convention a positive pitch tilts the sensor's x axis
/// toward -z, that is nose-down toward the floor.
struct MountPose {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  double roll = 0.0;
  double pitch = 0.0;
  double yaw = 0.0;

  /// Rotation from the sensor frame to the parent (base) frame.
  Eigen::Matrix3d rotation() const {
    return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
        .toRotationMatrix();
  }
  Eigen::Vector3d translation() const { return {x, y, z}; }
  /// Transform taking sensor-frame points to the parent frame.
  Eigen::Isometry3d transform() const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = rotation();
    t.translation() = translation();
    return t;
  }
};

/// Roll, pitch, yaw (fixed-axis, R = Rz Ry Rx) of a rotation matrix.
inline Eigen::Vector3d rollPitchYaw(const Eigen::Matrix3d& r) {
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  return {roll, pitch, yaw};
}

}  // namespace tread
