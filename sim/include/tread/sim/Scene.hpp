#pragma once
/// @file Scene.hpp
/// A simulated world: materials, floor, obstacles, robot path and the sensor (doc/simulator.md lists every
/// key).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tread/core/MountPose.hpp"
#include "tread/core/RobotModel.hpp"
#include "tread/core/SensorModel.hpp"
#include "tread/core/Status.hpp"

namespace tread {

/// How a surface answers the laser.
struct SceneMaterial {
  std::string name;
  double bias_offset = 0.0;  ///< range bias offset of this material [m] (measured - true)
  double bias_incidence =
      0.0;                   ///< range bias added at grazing incidence: bias_incidence * (1 - cos(alpha)) [m]
  double noise_sigma = 0.0;  ///< range noise [m]; 0 = the sensor preset's datasheet figure
  double intensity = 0.5;    ///< reflectivity, scales the published intensity
  double roughness = 0.0;    ///< RMS micro-height of the surface [m] (added to the hit along the normal)
  double dropout = 0.0;      ///< probability that a beam hitting it returns nothing (dark surface)
  double specular = 0.0;     ///< extra no-return probability at grazing incidence: specular * (1 - cos alpha)
  double vegetation_height = 0.0;  ///< grass: tops stand up to this above the load-bearing surface [m]
  double vegetation_cell = 0.02;   ///< grass: horizontal size of the random height field's cells [m]
};

/// Base terrain: z = slope_x * x + slope_y * y + A sin(2 pi x / w) sin(2 pi y / w).
struct SceneTerrain {
  double slope_x = 0.0;                ///< dz/dx
  double slope_y = 0.0;                ///< dz/dy
  double undulation_amplitude = 0.0;   ///< A [m]
  double undulation_wavelength = 4.0;  ///< w [m]
};

/// An axis-aligned rectangle of floor with its own material (later regions win).
struct SceneRegion {
  std::string material;
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;
};

/// What an obstacle is. The values are fixed: they are the truth tables' obstacle_type column and index
/// SceneGeometry::obstacleTypeNames(). None (no obstacle) and Slope (terrain too steep) label beams; a scene
/// cannot place them.
enum class ObstacleType : uint8_t {
  None = 0,
  Box,
  CurbUp,
  CurbDown,
  StairsDown,
  Drain,
  Hole,
  Wall,
  Pole,
  Ramp,
  Strip,
  Slope,
};
inline constexpr int kObstacleTypeCount = static_cast<int>(ObstacleType::Slope) + 1;

/// How scenes and truth tables spell a type: "none", "box", "curb_up", "curb_down", "stairs_down", "drain",
/// "hole", "wall", "pole", "ramp", "strip", "slope".
const std::string& obstacleTypeName(ObstacleType type);
/// The type of that spelling, or nullopt for a name that is none of them.
std::optional<ObstacleType> obstacleTypeFromName(const std::string& name);
/// True for the types a scene can place (every type but None and Slope).
bool isPlaceable(ObstacleType type);

/// An obstacle. Every type is a 2.5D prism over the terrain in a local frame centred at (x, y), rotated by
/// yaw: local x in [-length/2, length/2], local y in [-width/2, width/2] (pole: a disc of `radius`). box,
/// wall, curb_up, pole: top at terrain + height. curb_down, drain, hole: bottom at terrain - depth.
/// stairs_down: `steps` treads of length / steps, each `depth` lower than the previous.
/// ramp: rises linearly from 0 at local x = -length/2 to `height` at +length/2.
/// strip: bars of `bar_width` every `bar_pitch` along local x, `height` high (a braille strip).
struct SceneObstacle {
  /// box, curb_up, curb_down, stairs_down, drain, hole, wall, pole, ramp, strip (obstacleTypeName of a
  /// placeable ObstacleType); loadScene checks it, SceneGeometry resolves it once to the enum.
  std::string type;
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
  double length = 0.1;
  double width = 0.1;
  double height = 0.0;      ///< positive obstacles [m]
  double depth = 0.0;       ///< negative obstacles (curb_down, drain, hole, each stair) [m]
  double radius = 0.05;     ///< pole
  int steps = 3;            ///< stairs_down
  double bar_width = 0.02;  ///< strip
  double bar_pitch = 0.05;  ///< strip
  std::string material;
};

/// A path waypoint: drive to (x, y) at `speed`, then stand still for `wait` seconds.
struct SceneWaypoint {
  double x = 0.0;
  double y = 0.0;
  double speed = 0.5;  ///< speed on the leg that ends here [m/s], at most 1.2
  double wait = 0.0;   ///< static interval after arriving [s]
};

/// Chassis vibration while driving (scaled by speed / 1 m/s) and the IMU's own noise.
struct SceneVibration {
  double pitch_sigma = 0.0;  ///< [rad] at 1 m/s
  double roll_sigma = 0.0;   ///< [rad] at 1 m/s
  double frequency = 8.0;    ///< main vibration frequency [Hz]
  double imu_noise = 0.0;    ///< IMU attitude noise [rad]
};

/// Odometry error model.
struct SceneOdometry {
  double scale_error = 0.0;  ///< relative distance error
  double yaw_drift = 0.0;    ///< yaw error per metre travelled [rad/m]
  double noise = 0.0;        ///< random-walk position noise per sqrt(metre) [m]
};

/// The simulated sensor: a preset, its TRUE mount and its intrinsic bias table.
struct SceneSensor {
  SensorModel model;                     ///< beam table from the preset, mount = the true mount
  uint64_t serial = 1;                   ///< seeds the per-beam intrinsic bias table
  double intrinsic_bias = 0.03;          ///< largest |intrinsic bias| [m]
  double noise_sigma = 0.0;              ///< range noise [m] (frozen: the preset's datasheet figure)
  std::string no_return = "inf";         ///< how a no-return is published: "inf", "zero" or "below_min"
  double mixed_pixel_probability = 0.5;  ///< chance a beam at a depth edge returns a mixed range
  double mixed_pixel_gap = 0.05;         ///< depth jump to a neighbour that makes an edge [m]
  double time_increment = 0.0;           ///< time between beams [s] (preset: scan period / beams per turn)
  std::string frame_id = "laser";
};

/// A rotating multi-ring (3D) lidar on the same robot, optional (scene key `lidar3d`, doc/simulator.md, "3D
/// lidar"). One turn fires `columns` columns of all rings, published as one PointCloud2.
struct SceneLidar3d {
  std::string preset;               ///< preset name ("vlp16")
  std::vector<double> elevations;   ///< per ring, ascending [rad]: ring 0 is the lowest (the drivers' `ring`)
  double columns_per_second = 0.0;  ///< the preset's column firings per second: columns = this / rate
  double min_rate_hz = 0.0, max_rate_hz = 0.0;  ///< rotation rates the preset supports
  double rate_hz = 10.0;                        ///< turns (clouds) per second
  int columns = 0;                              ///< firings per turn (columns_per_second / rate_hz, rounded)
  double noise_sigma = 0.0;  ///< range noise, 1 sigma [m] (the preset's figure unless the scene sets it)
  double range_min = 0.0;    ///< nearer returns are dropped [m]
  double range_max = 0.0;    ///< farther returns are dropped [m]
  MountPose mount;           ///< the TRUE mount on the base frame
  std::string topic = "/points";
  std::string frame_id = "velodyne";
};

/// The built-in 3D lidar presets: "vlp16" (16 rings at -15 .. +15 deg every 2 deg, 18,000 columns per second:
/// 1800 per turn at 10 Hz, 5-20 Hz, 0.02 m noise, 0.5-100 m), with rate, columns and the mount at their
/// defaults. @return BadInput naming the known presets for another name.
Expected<SceneLidar3d> lidar3dPreset(const std::string& name);

/// A whole simulated world.
struct Scene {
  std::string name;
  std::string file;  ///< where it was loaded from ("" for built-in scenes)
  std::vector<SceneMaterial> materials;
  std::string floor_material;
  SceneTerrain terrain;
  std::vector<SceneRegion> regions;
  std::vector<SceneObstacle> obstacles;
  std::vector<SceneWaypoint>
      path;                ///< at least two waypoints (a static robot: two at the same place, a wait)
  double yaw_rate = 1.0;   ///< turning rate in place at waypoints [rad/s]
  double start_yaw = 0.0;  ///< heading at the first waypoint [rad]
  SceneVibration vibration;
  SceneOdometry odometry;
  SceneSensor sensor;
  std::optional<SceneLidar3d> lidar3d;  ///< the optional 3D lidar (none: the bag holds the 2D lidar only)
  RobotModel robot;
  double duration = 0.0;  ///< [s]; 0 = the path's duration

  /// Index of a material by name, or -1.
  int materialIndex(const std::string& name) const;
};

/// Loads and checks a scene YAML (paths inside are relative to its folder).
/// @return BadInput naming the file, line and key: unknown key, negative size, a path with fewer than two
///   waypoints, an unknown material, speed outside (0, 1.2] m/s, ...; NotFound when the file is missing.
Expected<Scene> loadScene(const std::string& path);

/// Replaces the scene's drive by the `path:` block of a drive file (the scene's own schema: yaw_rate,
/// start_yaw, waypoints), so that one world can be driven along several paths (a training drive and a test
/// drive never share a path). The scene is unchanged on failure.
/// @return BadInput naming the file, line and key, as loadScene; NotFound when the file is missing.
Status loadScenePath(const std::string& path, Scene& scene);

/// Checks a scene built in code the same way loadScene does. @return BadInput naming the field.
Status validateScene(const Scene& scene);

/// A static robot on one flat floor of material "floor" (no bias offset), for calibration tests.
/// @param preset sensor preset name. @param mount_height sensor height above the floor [m].
/// @param tilt sensor pitch toward the floor [rad]. @param seconds duration. @param sensor_serial bias seed.
/// @throw std::invalid_argument for an unknown preset.
Scene flatFloorScene(const std::string& preset, double mount_height, double tilt, double seconds,
                     uint64_t sensor_serial);

/// Default time between beams of a preset: scan period / beams in a full turn.
double presetTimeIncrement(const SensorModel& sensor);
/// How the real driver of a preset publishes a no-return ("inf", "zero", "below_min").
std::string presetNoReturn(const std::string& preset);

}  // namespace tread
