#pragma once
/// @file RobotModel.hpp
/// A robot platform: footprint, wheels and what it can traverse.

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tread/core/MountPose.hpp"

namespace tread {

/// A named sensor mount on the robot.
struct SensorMount {
  std::string name;    ///< e.g. "front_lidar"
  std::string sensor;  ///< sensor description file (relative to the robot YAML), or empty
  /// features.yaml for this sensor on this robot (relative to the robot YAML), or empty: the default of every
  /// command's --config, since the feature parameters depend on the mount and the ranges it sees
  std::string features;
  /// training.yaml of `tread train` for this sensor on this robot (relative to the robot YAML), or empty: the
  /// default of train's --config, since how many samples a boundary needs depends on what the drive holds
  std::string training;
  MountPose pose;
  bool has_pose = false;  ///< the robot YAML gives the mount (else pose is all zero)
};

/// maxStepHeight and maxIncline of one terrain class for this robot (robot YAML `terrain_thresholds`).
struct TerrainObstacleLimit {
  double max_step_height = 0.05;  ///< [m]
  double max_incline = 0.0;       ///< [rad]
};

/// Platform description (robot YAML): the limits that define "traversable" for this robot.
struct RobotModel {
  std::string name;                        ///< e.g. "tetra-ds"
  std::vector<Eigen::Vector2d> footprint;  ///< polygon in the base frame, counter-clockwise [m]
  double wheel_radius = 0.05;              ///< [m]
  double max_step_up = 0.01;               ///< largest traversable step up [m]
  double max_step_down = 0.01;             ///< largest traversable drop [m]
  double max_slope = 0.15;                 ///< largest traversable slope [rad]
  double max_speed = 0.5;                  ///< top driving speed [m/s]
  double max_decel = 1.0;                  ///< braking deceleration it can always reach [m/s^2]
  double reaction_time = 0.1;              ///< from a cell turning occupied to the brakes acting [s]
  std::vector<SensorMount> sensors;
  /// Terrain-adaptive 3D obstacle thresholds by terrain class name (street, grass, dirt, other); the classes
  /// the YAML does not list keep the paper's Table I values (doc/terrain3d.md).
  std::map<std::string, TerrainObstacleLimit> terrain_thresholds;
  /// The boundary terrain name of each terrain class on a mixed-sensor robot (robot YAML
  /// `terrain_materials`, class name -> terrain name of the boundary store); an unlisted class is named by
  /// itself (doc/runtime.md, "Mixed-sensor robots").
  std::map<std::string, std::string> terrain_materials;

  /// True if the base-frame point lies inside the footprint polygon (even-odd rule).
  bool footprintContains(const Eigen::Vector2d& p) const;
  /// The footprint's front: its largest base-frame x [m] (0 for an empty footprint).
  double frontX() const;
  /// This robot's stopping distance at `speed` (stoppingDistance with its max_decel and reaction_time) [m].
  double stoppingDistanceAt(double speed) const;
};

/// Distance travelled from the moment an obstacle becomes known until standstill: the reaction time at
/// constant speed, then constant braking: s_stop = v^2 / (2 a) + v t_r [m].
/// @param speed v [m/s], >= 0. @param decel a [m/s^2], > 0. @param reaction_time t_r [s], >= 0.
double stoppingDistance(double speed, double decel, double reaction_time);

}  // namespace tread
