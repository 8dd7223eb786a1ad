#pragma once
/// @file KittiOdometry.hpp
/// Readers of the KITTI odometry text files that registration needs: `poses.txt` (one 3x4 pose of camera 0
/// per frame) and `calib.txt` (the projection matrices P0..P3 and Tr, velodyne to camera 0).

#include <array>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "tread/core/Status.hpp"

namespace tread {

/// calib.txt of a KITTI odometry sequence: `P0:` .. `P3:` (3x4 camera projections) and `Tr:` (3x4, the
/// velodyne frame in camera 0), each a key and 12 numbers in row-major order.
struct KittiCalibration {
  std::array<Eigen::Matrix<double, 3, 4>, 4> projection{};        ///< P0..P3 (zero where the file has none)
  std::array<bool, 4> has_projection{};                           ///< which P_k the file holds
  Eigen::Isometry3d velo_to_cam = Eigen::Isometry3d::Identity();  ///< Tr: a velodyne point to camera 0

  /// The lidar pose of a frame in the lidar frame of frame 0: inv(Tr) * P_i * Tr, for a camera 0 pose P_i
  /// of poses.txt (the data README's formula).
  Eigen::Isometry3d lidarPose(const Eigen::Isometry3d& camera_pose) const {
    return velo_to_cam.inverse() * camera_pose * velo_to_cam;
  }
};

/// Reads poses.txt: one line per frame, 12 numbers (a 3x4 row-major pose of camera 0 at frame i in the frame
/// of frame 0).
/// @param path the file.
/// @return the poses in file order; BadInput "<path>: line N: ..." for a line that is empty, has another
///   count of numbers, a token that is not a finite number, or a rotation that is not orthonormal (within
///   1e-3, the files' 7 significant digits); BadInput naming the file when it holds no pose; NotFound /
///   IoError when it cannot be read.
Expected<std::vector<Eigen::Isometry3d>> readKittiPoses(const std::string& path);

/// Reads calib.txt.
/// @param path the file.
/// @return the calibration; BadInput "<path>: line N: ..." for a line without `key:`, an unknown or repeated
///   key, another count of numbers than 12, a token that is not a finite number, or a Tr whose rotation is
///   not orthonormal; BadInput naming the file when Tr is missing; NotFound / IoError when it cannot be read.
Expected<KittiCalibration> readKittiCalibration(const std::string& path);

}  // namespace tread
