#pragma once
/// @file Simulator.hpp
/// Simulates a tilted 2D lidar on a moving robot: scans, odometry, IMU and per-beam ground truth.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tread/core/Labels.hpp"
#include "tread/core/LaserScan.hpp"
#include "tread/core/PoseTrack.hpp"
#include "tread/core/SensorModel.hpp"
#include "tread/core/Status.hpp"
#include "tread/io/Bag.hpp"
#include "tread/io/RosMessages.hpp"
#include "tread/sim/RotatingLidar.hpp"
#include "tread/sim/Scene.hpp"
#include "tread/sim/SceneGeometry.hpp"

namespace tread {

/// Per-beam ground truth of one scan (one entry per beam of the sensor's table).
struct BeamTruth {
  std::vector<uint8_t> cls;            ///< TruthClass; NoReturn when the published range is invalid
  std::vector<uint8_t> obstacle_type;  ///< index into Simulator::obstacleTypeNames()
  std::vector<uint8_t> material;       ///< index into Simulator::materialNames() (of the surface hit)
  std::vector<float> height;  ///< true hit height above the support surface (terrain) [m]; NaN if no hit
  std::vector<Eigen::Vector3f> hit;    ///< true hit point, world frame [m]; NaN if no hit
  std::vector<float> obstacle_height;  ///< nominal height (+) / depth (-) of the obstacle [m], 0 when none
  std::vector<uint8_t> mixed;          ///< 1 where the published range is a mixed pixel
  std::vector<int32_t> piece;          ///< SceneGeometry piece hit, -1 = terrain, -2 = nothing
  std::vector<uint8_t> face;           ///< 1 where the hit is on a vertical face
  std::vector<float> true_range;       ///< true range along the beam [m]; NaN if no hit
  void reset(int n);
};

/// One simulated scan with the messages published alongside it.
struct SimulatedFrame {
  LaserScan scan;
  OdometryMessage odom;
  ImuMessage imu;
  BeamTruth truth;
  PlanarPose true_pose;  ///< true base pose at the scan stamp (world frame)
};

/// Steps through a scene scan by scan. Deterministic: the same scene and seed give identical frames.
class Simulator {
 public:
  /// @param scene a validated scene. @param seed seeds noise, dropouts and vibration (not the bias table).
  /// @throw std::invalid_argument if the scene is inconsistent (validateScene fails).
  Simulator(const Scene& scene, uint64_t seed);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// Beam table and the TRUE mount.
  const SensorModel& sensor() const;
  /// Per beam, measured - true [m], for the floor under the robot at its start pose: the intrinsic table plus
  /// the floor material's offset and incidence terms (beams that miss the floor: intrinsic part only).
  const std::vector<double>& trueRangeBias() const;
  /// The intrinsic per-beam table alone [m].
  const std::vector<double>& intrinsicRangeBias() const;
  int64_t frameCount() const;
  /// Simulates the next scan. @return false at the end.
  bool next(SimulatedFrame& frame);
  /// The scene's 3D lidar (Scene::lidar3d), or nullptr when it has none.
  const RotatingLidar* lidar3d() const;
  /// Turns of the 3D lidar over the scene's duration (0 without one).
  int64_t cloudCount() const;
  /// Simulates the 3D lidar's next turn: cast from the robot's true pose with vibration at the turn's stamp
  /// (turn k at k / rate). Independent of next(): its own random stream, so the 2D frames are the same with
  /// and without the 3D lidar, and clouds and scans may be drawn in any interleaving.
  /// @return false at the end, or when the scene has no 3D lidar.
  bool nextCloud(SimulatedCloud& cloud);
  const std::vector<std::string>& obstacleTypeNames() const;
  const std::vector<std::string>& materialNames() const;
  const SceneGeometry& geometry() const;
  const Scene& scene() const;
  /// True base pose (x, y, yaw) at a time after the start [s].
  PlanarPose poseAt(double t) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The per-beam intrinsic bias table of a sensor serial: a smooth part plus a random part, |b| <= max_abs.
std::vector<double> intrinsicBiasTable(uint64_t serial, int beam_count, double max_abs);

/// Simulates a whole scene into a ROS 2 bag (/scan, /odom, /imu, /tf; with a 3D lidar also its PointCloud2
/// topic, in log-time order with the rest) plus BAG/truth/ (labels.tbt, sensor.yaml, classes.yaml,
/// objects.yaml, poses.tbt; with a 3D lidar also cloud_labels.tbt and lidar3d.yaml; doc/simulator.md).
/// @return BadInput / IoError naming the path; nothing is left on failure.
Status writeSimulation(const Scene& scene, uint64_t seed, const std::string& bag_path, BagStorage storage);

}  // namespace tread
