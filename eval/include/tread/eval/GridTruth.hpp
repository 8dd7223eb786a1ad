#pragma once
/// @file GridTruth.hpp
/// What the grid evaluation needs of a simulator truth folder (doc/simulator.md, "Ground truth"): the objects
/// (objects.yaml), the robot they were judged for, the true and odometry pose of every scan (poses.tbt) and
/// the per-beam truth hit points (labels.tbt).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tread/core/RobotModel.hpp"
#include "tread/core/Status.hpp"
#include "tread/io/BeamTableFile.hpp"

namespace tread {

/// One object of the scene, in the world frame.
struct GridTruthObject {
  int id = 0;
  std::string type;                        ///< box, wall, stairs_down, ...
  double height = 0.0;                     ///< nominal height (+) or depth (-) [m]
  bool obstacle = false;                   ///< an obstacle for the truth's robot
  std::vector<Eigen::Vector2d> footprint;  ///< convex outline [m]
};

/// The true base pose and the odometry pose published with one scan.
struct GridTruthPose {
  int64_t stamp_ns = 0;
  Eigen::Vector3d world{0, 0, 0};  ///< x, y, yaw
  Eigen::Vector3d odom{0, 0, 0};   ///< x, y, yaw in the odometry frame
};

/// A truth folder as the grid evaluation reads it.
struct GridTruth {
  std::string dir;   ///< the truth folder
  RobotModel robot;  ///< objects.yaml's robot: name, footprint, wheel radius, stopping figures
  std::vector<GridTruthObject> objects;
  std::vector<GridTruthPose> poses;  ///< in stamp order
  BeamTable labels;                  ///< labels.tbt (columns class, hit_x, hit_y, ...)
};

/// Reads objects.yaml, poses.tbt and labels.tbt of a simulator truth folder (`BAG/truth/` or the bag folder
/// holding it).
/// @return NotFound / BadInput naming the file: a missing file (a truth folder written before objects.yaml
///   and poses.tbt existed), an unknown key, a wrong type, a footprint of fewer than three points or not
///   convex, poses out of stamp order, a table of the wrong kind or without its columns.
Expected<GridTruth> loadGridTruth(const std::string& dir);

}  // namespace tread
