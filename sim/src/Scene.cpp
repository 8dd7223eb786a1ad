#include "tread/sim/Scene.hpp"

#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <stdexcept>

#include "tread/core/Limits.hpp"
#include "tread/io/DescriptionYaml.hpp"
#include "tread/yaml/YamlMapReader.hpp"

namespace tread {
namespace {

// The paper's robots move at most this fast (issue 3); faster paths are a scene error.
constexpr double kMaxSpeed = 1.2;
// Upper bounds of what a scene may ask for (doc/formats.md, "Bounds"): an hour of simulated time (36 000
// scans at 10 Hz) and a flight of 1000 steps.
constexpr double kMaxSimulatedSeconds = 3600.0;
// Bounds of the scene's numbers, so that a typo cannot ask for a planet-sized world, a hang or a noise that
// means nothing: a scene is a site a robot drives in.
const ValueRange kPosition = closedRange(-1000.0, 1000.0);  // [m] positions, region and waypoint coordinates
const ValueRange kSize = closedRange(0.0, 1000.0);          // [m] lengths, widths, radii
const ValueRange kHeight = closedRange(0.0, 100.0);         // [m] heights and depths
const ValueRange kAngle = closedRange(-1000.0, 1000.0);     // [rad]
const ValueRange kUnit = closedRange(-1.0, 1.0);            // biases [m], relative scale errors
const ValueRange kFraction = closedRange(0.0, 1.0);         // probabilities, sigmas [m or rad], roughness [m]
const ValueRange kSeconds = closedRange(0.0, kMaxSimulatedSeconds);
constexpr int kMaxStairSteps = 1000;
// A 3D lidar's rings: at most what terrain/'s organizer arranges (organizer.rings <= 256).
constexpr int kMaxLidarRings = 256;
constexpr double kMaxLidarRange = 1000.0;  // as a sensor description's range_max (doc/descriptions.md)

SceneMaterial readMaterial(YamlMapReader& r) {
  SceneMaterial m;
  m.name = r.requireString("name");
  m.bias_offset = r.getDouble("bias_offset", m.bias_offset, kUnit);
  m.bias_incidence = r.getDouble("bias_incidence", m.bias_incidence, kUnit);
  m.noise_sigma = r.getDouble("noise_sigma", m.noise_sigma, kFraction);
  m.intensity = r.getDouble("intensity", m.intensity, closedRange(0.0, 10.0));
  m.roughness = r.getDouble("roughness", m.roughness, kFraction);
  m.dropout = r.getDouble("dropout", m.dropout, kFraction);
  m.specular = r.getDouble("specular", m.specular, kFraction);
  m.vegetation_height = r.getDouble("vegetation_height", m.vegetation_height, closedRange(0.0, 5.0));
  m.vegetation_cell = r.getDouble("vegetation_cell", m.vegetation_cell, closedRange(0.0, 10.0));
  if (m.vegetation_height > 0.0 && m.vegetation_cell <= 0.0) r.fail("vegetation_cell", "must be positive");
  return m;
}

SceneObstacle readObstacle(YamlMapReader& r) {
  SceneObstacle o;
  o.type = r.requireString("type");
  const std::optional<ObstacleType> type = obstacleTypeFromName(o.type);
  if (r.status().isOk() && !(type && isPlaceable(*type)))
    r.fail("type",
           "'" + o.type +
               "' is not an obstacle type (box, curb_up, curb_down, stairs_down, drain, hole, wall, pole, "
               "ramp, strip)");
  o.x = r.getDouble("x", o.x, kPosition);
  o.y = r.getDouble("y", o.y, kPosition);
  o.yaw = r.getDouble("yaw", o.yaw, kAngle);
  o.length = r.getDouble("length", o.length, kSize);
  o.width = r.getDouble("width", o.width, kSize);
  o.height = r.getDouble("height", o.height, kHeight);
  o.depth = r.getDouble("depth", o.depth, kHeight);
  o.radius = r.getDouble("radius", o.radius, kSize);
  o.steps = r.getInt("steps", o.steps);
  o.bar_width = r.getDouble("bar_width", o.bar_width, kSize);
  o.bar_pitch = r.getDouble("bar_pitch", o.bar_pitch, kSize);
  o.material = r.requireString("material");
  if (o.steps < 1) r.fail("steps", "must be at least 1");
  if (type == ObstacleType::Strip && (o.bar_pitch <= 0.0 || o.bar_width > o.bar_pitch))
    r.fail("bar_pitch", "must be positive and at least bar_width");
  return o;
}

// The `lidar3d:` section: a preset and what the scene changes of it (doc/simulator.md, "3D lidar").
Status readLidar3d(YamlMapReader& r, const std::string& frame_2d, SceneLidar3d& l) {
  const std::string name = r.requireString("preset");
  if (Status st = r.status(); !st.isOk()) return st;
  auto preset = lidar3dPreset(name);
  if (!preset) {
    r.fail("preset", preset.status().message());
    return r.status();
  }
  l = *preset;
  l.rate_hz = r.getDouble("rate", l.rate_hz, closedRange(l.min_rate_hz, l.max_rate_hz));
  l.columns = static_cast<int>(std::lround(l.columns_per_second / l.rate_hz));
  l.noise_sigma = r.getDouble("noise_sigma", l.noise_sigma, closedRange(0.0, 1.0));
  l.range_min = r.getDouble("range_min", l.range_min, closedRange(0.0, kMaxLidarRange));
  l.range_max = r.getDouble("range_max", l.range_max, positiveRange(kMaxLidarRange));
  if (r.status().isOk() && !(l.range_max > l.range_min)) r.fail("range_max", "must be above range_min");
  l.topic = r.getString("topic", l.topic);
  if (r.status().isOk() && (l.topic.size() < 2 || l.topic.front() != '/'))
    r.fail("topic", "must be a topic name starting with '/'");
  for (const char* taken : {"/scan", "/odom", "/imu", "/tf"})
    if (r.status().isOk() && l.topic == taken) r.fail("topic", "is a topic of the 2D lidar's bag");
  l.frame_id = r.getString("frame_id", l.frame_id);
  if (r.status().isOk() &&
      (l.frame_id.empty() || l.frame_id == frame_2d || l.frame_id == "base_link" || l.frame_id == "odom"))
    r.fail("frame_id", "must name a frame of its own (not empty, the 2D lidar's, base_link or odom)");
  if (Status st = r.status(); !st.isOk()) return st;
  auto mr = r.childReader("mount");
  l.mount = readMountPose(mr);
  if (Status st = mr.finish(); !st.isOk()) return st;
  return r.finish();
}

}  // namespace

Expected<SceneLidar3d> lidar3dPreset(const std::string& name) {
  if (name != "vlp16") return Status::badInput("unknown 3D lidar preset '" + name + "' (known: vlp16)");
  // Velodyne VLP-16 datasheet: 16 channels, vertical field of view -15 .. +15 deg at 2 deg, 5-20 Hz, 0.2 deg
  // horizontal resolution at 10 Hz (so 18,000 column firings per second), 100 m range, +-3 cm typical
  // accuracy (0.02 m taken as the 1-sigma noise). The minimum range is the vlp16_ring preset's.
  SceneLidar3d l;
  l.preset = name;
  for (int r = 0; r < 16; ++r) l.elevations.push_back((-15.0 + 2.0 * r) * std::numbers::pi / 180.0);
  l.columns_per_second = 18000.0;
  l.min_rate_hz = 5.0;
  l.max_rate_hz = 20.0;
  l.rate_hz = 10.0;
  l.columns = 1800;
  l.noise_sigma = 0.02;
  l.range_min = 0.5;
  l.range_max = 100.0;
  return l;
}

const std::string& obstacleTypeName(ObstacleType type) {
  static const std::array<std::string, kObstacleTypeCount> names = {
      "none", "box",  "curb_up", "curb_down", "stairs_down", "drain",
      "hole", "wall", "pole",    "ramp",      "strip",       "slope"};
  return names[static_cast<size_t>(type)];
}

std::optional<ObstacleType> obstacleTypeFromName(const std::string& name) {
  for (int t = 0; t < kObstacleTypeCount; ++t)
    if (obstacleTypeName(static_cast<ObstacleType>(t)) == name) return static_cast<ObstacleType>(t);
  return std::nullopt;
}

bool isPlaceable(ObstacleType type) {
  return type != ObstacleType::None && type != ObstacleType::Slope;
}

int Scene::materialIndex(const std::string& n) const {
  for (size_t i = 0; i < materials.size(); ++i)
    if (materials[i].name == n) return static_cast<int>(i);
  return -1;
}

double presetTimeIncrement(const SensorModel& sensor) {
  const double per_turn = 2.0 * std::numbers::pi / std::abs(sensor.angleIncrement());
  if (sensor.rateHz() <= 0.0) return 0.0;
  return 1.0 / (sensor.rateHz() * per_turn);
}

std::string presetNoReturn(const std::string& preset) {
  // What the usual ROS drivers publish for a beam without an echo: urg_node passes the URG's error codes
  // (a few millimetres, below range_min), the XV-11 driver writes 0, sick_scan and rplidar_ros write +inf.
  if (preset == "urg04lx") return "below_min";
  if (preset == "xv11") return "zero";
  return "inf";
}

namespace {

// What loadScene's reader checks key by key, for a scene built in code; plus what only the whole says (the
// beam-table bound on one turn, names that would collide with the 2D lidar's topics and frames).
Status validateLidar3d(const SceneLidar3d& l, const std::string& frame_2d, const std::string& where) {
  const std::string at = where + ": lidar3d: ";
  const auto rings = static_cast<int>(l.elevations.size());
  if (rings < 1 || rings > kMaxLidarRings)
    return Status::badInput(at + "needs 1 .. " + std::to_string(kMaxLidarRings) + " rings");
  for (int r = 0; r < rings; ++r) {
    const double e = l.elevations[static_cast<size_t>(r)];
    if (!(std::abs(e) <= std::numbers::pi / 2) || (r > 0 && !(e > l.elevations[static_cast<size_t>(r - 1)])))
      return Status::badInput(at + "ring elevations must rise from ring 0, within +-pi/2");
  }
  if (!(l.rate_hz > 0.0 && l.rate_hz <= 1000.0)) return Status::badInput(at + "rate must be in (0, 1000] Hz");
  // One turn is one record of truth/cloud_labels.tbt, whose beam count the beam table bounds.
  if (l.columns < 1 || static_cast<int64_t>(l.columns) * rings > kMaxBeamCount)
    return Status::badInput(at + std::to_string(rings) + " rings x " + std::to_string(l.columns) +
                            " columns: a turn may hold 1 .. " + std::to_string(kMaxBeamCount) + " beams");
  if (!(l.noise_sigma >= 0.0 && l.noise_sigma <= 1.0))
    return Status::badInput(at + "noise_sigma must be in [0, 1] m");
  if (!(l.range_min >= 0.0 && l.range_max > l.range_min && l.range_max <= kMaxLidarRange))
    return Status::badInput(at + "needs 0 <= range_min < range_max <= 1000 m");
  if (l.topic.size() < 2 || l.topic.front() != '/')
    return Status::badInput(at + "topic must be a topic name starting with '/'");
  for (const char* taken : {"/scan", "/odom", "/imu", "/tf"})
    if (l.topic == taken) return Status::badInput(at + "topic " + l.topic + " is the 2D lidar bag's own");
  if (l.frame_id.empty() || l.frame_id == frame_2d || l.frame_id == "base_link" || l.frame_id == "odom")
    return Status::badInput(at + "frame_id must be a frame of its own (not '" + l.frame_id + "')");
  return Status::ok();
}

}  // namespace

Status validateScene(const Scene& s) {
  const std::string where = s.file.empty() ? "scene '" + s.name + "'" : s.file;
  if (s.materials.empty()) return Status::badInput(where + ": no materials");
  if (s.materialIndex(s.floor_material) < 0)
    return Status::badInput(where + ": floor material '" + s.floor_material + "' is not defined");
  for (const auto& r : s.regions)
    if (s.materialIndex(r.material) < 0)
      return Status::badInput(where + ": region material '" + r.material + "' is not defined");
  for (const auto& o : s.obstacles)
    if (s.materialIndex(o.material) < 0)
      return Status::badInput(where + ": obstacle material '" + o.material + "' is not defined");
  if (s.path.size() < 2) return Status::badInput(where + ": the path needs at least two waypoints");
  for (size_t i = 1; i < s.path.size(); ++i)
    if (!(s.path[i].speed > 0.0 && s.path[i].speed <= kMaxSpeed))
      return Status::badInput(where + ": waypoint " + std::to_string(i) + " speed must be in (0, 1.2] m/s");
  if (s.sensor.model.beamCount() <= 0) return Status::badInput(where + ": sensor has no beams");
  if (s.sensor.no_return != "inf" && s.sensor.no_return != "zero" && s.sensor.no_return != "below_min")
    return Status::badInput(where + ": sensor no_return must be inf, zero or below_min");
  if (s.duration < 0.0) return Status::badInput(where + ": duration must not be negative");
  // The simulated time bounds the frames the simulator allocates and writes (doc/formats.md, "Bounds"): the
  // duration, or the path's (legs at their speed, waits, turns at yaw_rate).
  double path_time = 0.0;
  for (size_t i = 0; i < s.path.size(); ++i) {
    path_time += s.path[i].wait;
    if (i > 0)
      path_time +=
          std::hypot(s.path[i].x - s.path[i - 1].x, s.path[i].y - s.path[i - 1].y) / s.path[i].speed +
          (s.yaw_rate > 0.0 ? std::numbers::pi / s.yaw_rate : 0.0);  // a turn of at most pi
  }
  const double simulated = s.duration > 0.0 ? s.duration : path_time;
  if (!(simulated <= kMaxSimulatedSeconds))
    return Status::badInput(where + ": simulates " + std::to_string(simulated) + " s, more than the " +
                            std::to_string(static_cast<int>(kMaxSimulatedSeconds)) + " s accepted");
  if (s.lidar3d) {
    if (Status st = validateLidar3d(*s.lidar3d, s.sensor.frame_id, where); !st.isOk()) return st;
  }
  for (const auto& o : s.obstacles)
    if (o.steps > kMaxStairSteps)
      return Status::badInput(where + ": stairs of " + std::to_string(o.steps) + " steps, more than the " +
                              std::to_string(kMaxStairSteps) + " accepted");
  return Status::ok();
}

namespace {

// The `path:` block (drive waypoints) of a scene or of a drive file given to `simulate --path`.
Status readPath(YamlMapReader& r, const std::string& path, Scene& s) {
  YamlMapReader pr = r.childReader("path");
  s.yaw_rate = pr.getDouble("yaw_rate", 1.0, closedRange(0.0, 100.0));
  s.start_yaw = pr.getDouble("start_yaw", 0.0, kAngle);
  YAML::Node wps = pr.child("waypoints");
  if (!wps || !wps.IsSequence() || wps.size() < 2) {
    pr.fail("waypoints",
            "must list at least two waypoints (a static robot: two at the same place with a wait)");
    return pr.status();
  }
  s.path.clear();
  for (size_t i = 0; i < wps.size(); ++i) {
    YamlMapReader wr(wps[i], path, "path.waypoints[" + std::to_string(i) + "]");
    SceneWaypoint w;
    w.x = wr.requireDouble("x", kPosition);
    w.y = wr.requireDouble("y", kPosition);
    w.speed = wr.getNonNegative("speed", w.speed);
    w.wait = wr.getDouble("wait", 0.0, kSeconds);
    if (i > 0 && !(w.speed > 0.0 && w.speed <= kMaxSpeed)) wr.fail("speed", "must be in (0, 1.2] m/s");
    if (Status st = wr.finish(); !st.isOk()) return st;
    s.path.push_back(w);
  }
  if (s.yaw_rate <= 0.0) pr.fail("yaw_rate", "must be positive");
  if (Status st = pr.finish(); !st.isOk()) return st;
  return Status::ok();
}

}  // namespace

Expected<Scene> loadScene(const std::string& path) {
  auto doc = loadYamlFile(path);
  if (!doc) return doc.status();
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  YamlMapReader r(*doc, path);
  Scene s;
  s.file = path;
  s.name = r.getString("name", std::filesystem::path(path).stem().string());
  s.duration = r.getDouble("duration", 0.0, kSeconds);

  // Materials first: everything else names them.
  YAML::Node mats = r.child("materials");
  if (!mats || !mats.IsSequence() || mats.size() == 0) {
    r.fail("materials", "must be a non-empty list of materials");
    return r.status();
  }
  for (size_t i = 0; i < mats.size(); ++i) {
    YamlMapReader mr(mats[i], path, "materials[" + std::to_string(i) + "]");
    SceneMaterial m = readMaterial(mr);
    if (Status st = mr.finish(); !st.isOk()) return st;
    if (s.materialIndex(m.name) >= 0) {
      mr.fail("name", "repeats material '" + m.name + "'");
      return mr.status();
    }
    s.materials.push_back(m);
  }
  auto needMaterial = [&s](YamlMapReader& rr, const std::string& key, const std::string& name) {
    if (rr.status().isOk() && s.materialIndex(name) < 0)
      rr.fail(key, "names material '" + name + "' that is not in materials");
  };

  {
    YamlMapReader fr = r.childReader("floor");
    s.floor_material = fr.requireString("material");
    needMaterial(fr, "material", s.floor_material);
    s.terrain.slope_x = fr.getDouble("slope_x", 0.0, closedRange(-10.0, 10.0));
    s.terrain.slope_y = fr.getDouble("slope_y", 0.0, closedRange(-10.0, 10.0));
    s.terrain.undulation_amplitude = fr.getDouble("undulation_amplitude", 0.0, closedRange(0.0, 10.0));
    s.terrain.undulation_wavelength = fr.getDouble("undulation_wavelength", 4.0, closedRange(0.0, 1e4));
    if (s.terrain.undulation_amplitude > 0.0 && s.terrain.undulation_wavelength <= 0.0)
      fr.fail("undulation_wavelength", "must be positive");
    YAML::Node regs = fr.child("regions");
    if (regs && !regs.IsSequence()) fr.fail("regions", "must be a list");
    if (Status st = fr.status(); !st.isOk()) return st;
    if (regs) {
      for (size_t i = 0; i < regs.size(); ++i) {
        YamlMapReader rr(regs[i], path, "floor.regions[" + std::to_string(i) + "]");
        SceneRegion g;
        g.material = rr.requireString("material");
        needMaterial(rr, "material", g.material);
        g.x_min = rr.requireDouble("x_min", kPosition);
        g.x_max = rr.requireDouble("x_max", kPosition);
        g.y_min = rr.requireDouble("y_min", kPosition);
        g.y_max = rr.requireDouble("y_max", kPosition);
        if (g.x_max < g.x_min) rr.fail("x_max", "must not be below x_min (negative size)");
        if (g.y_max < g.y_min) rr.fail("y_max", "must not be below y_min (negative size)");
        if (Status st = rr.finish(); !st.isOk()) return st;
        s.regions.push_back(g);
      }
    }
    if (Status st = fr.finish(); !st.isOk()) return st;
  }

  YAML::Node obs = r.child("obstacles");
  if (obs && !obs.IsSequence()) r.fail("obstacles", "must be a list");
  if (obs && obs.IsSequence()) {
    for (size_t i = 0; i < obs.size(); ++i) {
      YamlMapReader orr(obs[i], path, "obstacles[" + std::to_string(i) + "]");
      SceneObstacle o = readObstacle(orr);
      needMaterial(orr, "material", o.material);
      if (Status st = orr.finish(); !st.isOk()) return st;
      s.obstacles.push_back(o);
    }
  }

  if (Status st = readPath(r, path, s); !st.isOk()) return st;

  {
    YamlMapReader vr = r.childReader("vibration");
    s.vibration.pitch_sigma = vr.getDouble("pitch_sigma", 0.0, kFraction);
    s.vibration.roll_sigma = vr.getDouble("roll_sigma", 0.0, kFraction);
    s.vibration.frequency = vr.getDouble("frequency", 8.0, closedRange(0.0, 1000.0));
    s.vibration.imu_noise = vr.getDouble("imu_noise", 0.0, kFraction);
    if (Status st = vr.finish(); !st.isOk()) return st;
    YamlMapReader odr = r.childReader("odometry");
    s.odometry.scale_error = odr.getDouble("scale_error", 0.0, kUnit);
    s.odometry.yaw_drift = odr.getDouble("yaw_drift", 0.0, closedRange(-10.0, 10.0));
    s.odometry.noise = odr.getDouble("noise", 0.0, kFraction);
    if (Status st = odr.finish(); !st.isOk()) return st;
  }

  {
    YamlMapReader sr = r.childReader("sensor");
    const std::string preset_name = sr.requireString("preset");
    if (Status st = sr.status(); !st.isOk()) return st;
    auto preset = findSensorPreset(preset_name);
    if (!preset) {
      sr.fail("preset", preset.status().message());
      return sr.status();
    }
    const int ring = sr.getInt("ring", 0);
    if (preset->kind == SensorKind::Ring &&
        (ring < 0 || ring >= static_cast<int>(preset->ring_elevations.size())))
      sr.fail("ring", "out of range for preset " + preset_name);
    if (Status st = sr.status(); !st.isOk()) return st;
    s.sensor.model = SensorModel::fromPreset(*preset, sr.getString("id", preset_name), ring);
    s.sensor.model.setPresetName(preset_name);
    auto mr = sr.childReader("mount");
    s.sensor.model.setMount(readMountPose(mr));
    if (Status st = mr.finish(); !st.isOk()) return st;
    const int serial = sr.getInt("serial", 1);
    if (serial < 0) sr.fail("serial", "must not be negative");
    s.sensor.serial = static_cast<uint64_t>(serial);
    s.sensor.intrinsic_bias = sr.getDouble("intrinsic_bias", 0.03, kFraction);
    s.sensor.noise_sigma = sr.getDouble("noise_sigma", preset->range_noise_sigma, kFraction);
    s.sensor.model.setRangeNoiseSigma(s.sensor.noise_sigma);
    s.sensor.no_return = sr.getString("no_return", presetNoReturn(preset_name));
    if (s.sensor.no_return != "inf" && s.sensor.no_return != "zero" && s.sensor.no_return != "below_min")
      sr.fail("no_return", "must be inf, zero or below_min");
    s.sensor.mixed_pixel_probability = sr.getDouble("mixed_pixel_probability", 0.5, kFraction);
    s.sensor.mixed_pixel_gap = sr.getDouble("mixed_pixel_gap", 0.05, closedRange(0.0, 100.0));
    s.sensor.time_increment = sr.getDouble("time_increment", presetTimeIncrement(s.sensor.model), kFraction);
    s.sensor.frame_id = sr.getString("frame_id", "laser");
    if (Status st = sr.finish(); !st.isOk()) return st;
  }

  if (r.has("lidar3d")) {
    YamlMapReader lr = r.childReader("lidar3d");
    SceneLidar3d l;
    if (Status st = readLidar3d(lr, s.sensor.frame_id, l); !st.isOk()) return st;
    s.lidar3d = std::move(l);
  }

  {
    const std::string robot_file = r.requireString("robot");
    if (Status st = r.status(); !st.isOk()) return st;
    const std::filesystem::path rp = std::filesystem::path(robot_file).is_absolute()
                                         ? std::filesystem::path(robot_file)
                                         : dir / robot_file;
    auto robot = loadRobotDescription(rp.string());
    if (!robot) {
      r.fail("robot", "cannot be loaded: " + robot.status().message());
      return r.status();
    }
    s.robot = *robot;
  }
  if (Status st = r.finish(); !st.isOk()) return st;
  if (Status st = validateScene(s); !st.isOk()) return st;
  return s;
}

Scene flatFloorScene(const std::string& preset, double mount_height, double tilt, double seconds,
                     uint64_t sensor_serial) {
  auto p = findSensorPreset(preset);
  if (!p) throw std::invalid_argument(p.status().message());
  Scene s;
  s.name = "flat_" + preset;
  SceneMaterial floor;
  floor.name = "floor";
  floor.intensity = 0.6;
  s.materials.push_back(floor);
  s.floor_material = "floor";
  SceneWaypoint w;
  w.wait = seconds;
  s.path = {w, w};
  s.duration = seconds;
  s.sensor.model = SensorModel::fromPreset(*p, preset);
  s.sensor.model.setPresetName(preset);
  MountPose m;
  m.x = 0.2;
  m.z = mount_height;
  m.pitch = tilt;
  s.sensor.model.setMount(m);
  s.sensor.serial = sensor_serial;
  s.sensor.noise_sigma = p->range_noise_sigma;
  s.sensor.no_return = presetNoReturn(preset);
  s.sensor.time_increment = presetTimeIncrement(s.sensor.model);
  s.robot.name = "static";
  s.robot.footprint = {{-0.3, -0.25}, {0.3, -0.25}, {0.3, 0.25}, {-0.3, 0.25}};
  return s;
}

Status loadScenePath(const std::string& path, Scene& scene) {
  auto doc = loadYamlFile(path);
  if (!doc) return doc.status();
  YamlMapReader r(*doc, path);
  Scene s = scene;
  if (Status st = readPath(r, path, s); !st.isOk()) return st;
  if (Status st = r.finish(); !st.isOk()) return st;
  scene = std::move(s);
  return Status::ok();
}

}  // namespace tread
