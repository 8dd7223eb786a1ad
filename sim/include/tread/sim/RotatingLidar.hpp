#pragma once
/// @file RotatingLidar.hpp
/// The optional rotating multi-ring (3D) lidar of a scene (`lidar3d`, doc/simulator.md, "3D lidar"): one turn
/// cast against the scene's surfaces, published as a sensor_msgs/PointCloud2 with per-beam ground truth.

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tread/core/PoseTrack.hpp"
#include "tread/io/RosMessages.hpp"
#include "tread/sim/Scene.hpp"
#include "tread/sim/SceneGeometry.hpp"

namespace tread {

class SimRandom;  // sim/src/SimRandom.hpp: the simulator's portable random numbers

/// Ground truth of every beam of one turn; beam b = column * rings + ring (the firing order).
struct CloudTruth {
  std::vector<uint8_t> cls;            ///< TruthClass; NoReturn for a beam that is not in the cloud
  std::vector<uint8_t> obstacle_type;  ///< index into SceneGeometry::obstacleTypeNames() (0 none)
  std::vector<uint8_t> material;       ///< index into Scene::materials of the surface hit
  std::vector<Eigen::Vector3f> hit;    ///< true hit point, world frame [m]; NaN where nothing was hit
  std::vector<float> true_range;       ///< true range along the beam [m]; NaN where nothing was hit
  std::vector<int32_t> point;          ///< index of the beam's point in the cloud, -1 when it is not there
  void reset(int beams);
};

/// One simulated turn of the 3D lidar.
struct SimulatedCloud {
  /// Fields x, y, z, intensity (FLOAT32) and ring (UINT16), unorganized (height 1), little-endian, 18 bytes a
  /// point; the returned beams only, in beam order, in the sensor frame; stamped at the start of the turn.
  PointCloud2Message cloud;
  CloudTruth truth;
  int64_t log_time_ns = 0;  ///< when a driver publishes it: the end of the turn (stamp + one period)
  PlanarPose true_pose;     ///< true base pose at the stamp (world frame)
  Eigen::Isometry3d sensor_pose = Eigen::Isometry3d::Identity();  ///< sensor -> world the turn was cast from
};

/// Casts turns of one SceneLidar3d. Every ray goes through SceneGeometry::cast; the whole turn is cast from
/// one sensor pose (the caller's: the robot's true pose with vibration at the turn's stamp), so the motion
/// during the 0.1 s turn is not modelled. Deterministic: its own random stream, seeded at construction, so
/// that adding the 3D lidar does not change a single draw of the 2D lidar's.
class RotatingLidar {
 public:
  /// @param lidar a validated lidar3d section. @param seed the random stream of its noise and dropouts.
  /// @throw std::invalid_argument for a lidar without rings or columns.
  RotatingLidar(const SceneLidar3d& lidar, uint64_t seed);
  ~RotatingLidar();
  RotatingLidar(RotatingLidar&&) noexcept;
  RotatingLidar& operator=(RotatingLidar&&) noexcept;

  const SceneLidar3d& lidar() const { return lidar_; }
  int rings() const { return static_cast<int>(lidar_.elevations.size()); }
  int columns() const { return lidar_.columns; }
  int beamCount() const { return rings() * columns(); }
  /// Period of one turn [ns] (1 / rate, rounded to the nanosecond).
  int64_t periodNs() const { return period_ns_; }
  /// Azimuth of a column [rad]: -pi + (column + 1/2) 2 pi / columns, the column centres of terrain/'s
  /// organizer, so that a level sensor's points fall one per organizer cell.
  double azimuth(int column) const;
  /// Unit direction of a beam in the sensor frame (x forward, z up: elevation above the sensor's xy plane).
  Eigen::Vector3d direction(int column, int ring) const;

  /// Casts one turn from `sensor_pose` (sensor -> world) into `out` (cloud, truth, sensor_pose; the caller
  /// sets log_time_ns and true_pose). Range: true + N(0, noise_sigma) + the material's roughness term
  /// (roughness N(0,1) / max(cos a, 0.2), a the incidence angle); a beam is dropped from the cloud (truth
  /// class NoReturn) when it hits nothing within range_max, is lost (probability dropout + specular (1 - cos
  /// a) of the material) or measures outside [range_min, range_max]. Intensity = the material's `intensity`.
  void castTurn(const SceneGeometry& geometry, const Scene& scene, const Eigen::Isometry3d& sensor_pose,
                int64_t stamp_ns, SimulatedCloud& out);

 private:
  SceneLidar3d lidar_;
  int64_t period_ns_ = 0;
  std::vector<Eigen::Vector3d> directions_;  ///< per beam, sensor frame
  std::unique_ptr<SimRandom> rng_;
  std::vector<RayHit> hits_;  ///< castTurn's scratch
};

}  // namespace tread
