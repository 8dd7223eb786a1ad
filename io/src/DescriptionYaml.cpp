#include "tread/io/DescriptionYaml.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "tread/core/Limits.hpp"
#include "tread/core/Polygon.hpp"
#include "tread/yaml/YamlMapReader.hpp"

namespace tread {
namespace {

// Accepted ranges (doc/descriptions.md, "Accepted values"). They are plausibility bounds: wide enough for any
// sensor or platform this toolkit is meant for, narrow enough that a typo (a value in mm, a sign slip, 1e300)
// is refused on load instead of producing nonsense geometry or an exception deep in the pipeline.
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kMaxRateHz = 1000.0;
constexpr double kMaxRange = 1000.0;          // [m]
constexpr double kMaxSigma = 1.0;             // range noise, height measurement [m]
constexpr double kMaxBaseCoordinate = 100.0;  // footprint and self-mask box coordinates [m]
constexpr double kMaxWheelRadius = 2.0;       // [m]
constexpr double kMaxStep = 1.0;              // [m]
constexpr double kMaxSlope = 1.5;             // [rad], 86 deg
constexpr double kMaxSpeed = 50.0;            // [m/s], 180 km/h
constexpr double kMaxDecel = 20.0;            // [m/s^2], twice g: more than any tyre gives
constexpr double kMaxReactionTime = 10.0;     // [s]

// The first error in reading order: a parent's error was read before its child's.
Status firstError(const YamlMapReader& parent, Status child) {
  if (!parent.status().isOk()) return parent.status();
  return child;
}

// `self_mask: {angles: [[first, last], ...], box: {min: [x, y, z], max: [x, y, z]}}`.
// @return the first error of the self_mask map or of its box.
Status readSelfMask(YamlMapReader& r, SelfBodyMask& mask) {
  const auto angles = r.getDoubleTuples("angles", 2, closedRange(-kTwoPi, kTwoPi));
  for (size_t i = 0; i < angles.size(); ++i) {
    if (angles[i][0] > angles[i][1]) {
      r.fail("angles", "entry " + std::to_string(i) +
                           " must have first <= last (a range across +-pi is two intervals)");
      break;
    }
    mask.angle_ranges.emplace_back(angles[i][0], angles[i][1]);
  }
  YamlMapReader br = r.childReader("box");
  if (r.has("box")) {
    const ValueRange coordinate = closedRange(-kMaxBaseCoordinate, kMaxBaseCoordinate);
    for (const char* key : {"min", "max"})
      if (!br.has(key)) br.fail(key, "is missing (the box needs min and max)");
    const std::vector<double> lo = br.getDoubles("min", coordinate);
    const std::vector<double> hi = br.getDoubles("max", coordinate);
    if (lo.size() != 3) br.fail("min", "must be [x, y, z]");
    if (hi.size() != 3) br.fail("max", "must be [x, y, z]");
    if (br.status().isOk()) {
      const Eigen::Vector3d a(lo[0], lo[1], lo[2]), b(hi[0], hi[1], hi[2]);
      if ((a.array() > b.array()).any())
        br.fail("max", "must be >= min in x, y and z");
      else
        mask.base_box = Eigen::AlignedBox3d(a, b);
    }
  }
  return firstError(r, br.finish());
}

Expected<SensorModel> parseSensorDescription(const YAML::Node& node, const std::string& file) {
  YamlMapReader r(node, file);
  const std::string preset_name = r.requireString("preset");
  if (!r.status().isOk()) return r.status();
  auto preset = findSensorPreset(preset_name);
  if (!preset) {
    r.failWith("preset", "key 'preset': " + preset.status().message());
    return r.status();
  }
  SensorPreset p = *preset;
  const std::string id = r.getString("id", preset_name);
  if (id.empty()) r.fail("id", "must not be empty");
  const int rings = static_cast<int>(p.ring_elevations.size());
  int ring = 0;
  if (p.kind == SensorKind::Ring) {
    ring = r.getInt("ring", 0, 0, rings - 1);
  } else if (r.getInt("ring", 0) != 0) {
    r.fail("ring", "applies to the *_ring presets only; " + p.name + " is planar");
  }
  const ValueRange angle = closedRange(-kTwoPi, kTwoPi);
  p.angle_min = r.getDouble("angle_min", p.angle_min, angle);
  p.angle_increment = r.getDouble("angle_increment", p.angle_increment, angle);
  p.beam_count = r.getInt("beam_count", p.beam_count, 1, kMaxBeamCount);
  if (p.angle_increment == 0.0) r.fail("angle_increment", "must not be zero");
  // A beam table spans at most one turn (the last beam may meet the first).
  if (std::abs(p.angle_increment) * (p.beam_count - 1) > kTwoPi * (1.0 + 1e-9))
    r.fail(r.has("angle_increment") ? "angle_increment" : "beam_count",
           "makes the beam table span more than one turn (|angle_increment| * (beam_count - 1) > 2 pi)");
  p.rate_hz = r.getDouble("rate_hz", p.rate_hz, positiveRange(kMaxRateHz));
  p.range_min = r.getDouble("range_min", p.range_min, closedRange(0.0, kMaxRange));
  p.range_max = r.getDouble("range_max", p.range_max, positiveRange(kMaxRange));
  if (p.range_max <= p.range_min)
    r.fail(r.has("range_max") ? "range_max" : "range_min", "must exceed range_min");
  p.range_noise_sigma = r.getDouble("range_noise_sigma", p.range_noise_sigma, closedRange(0.0, kMaxSigma));
  const double height_sigma = r.getDouble("mount_height_sigma", 0.002, closedRange(0.0, kMaxSigma));
  auto mr = r.childReader("mount");
  const MountPose mount = readMountPose(mr);
  if (Status s = firstError(r, mr.finish()); !s.isOk()) return s;
  SelfBodyMask mask;
  auto sr = r.childReader("self_mask");
  if (Status s = readSelfMask(sr, mask); !s.isOk()) return firstError(r, s);
  if (Status s = firstError(r, sr.finish()); !s.isOk()) return s;
  if (Status s = r.finish(); !s.isOk()) return s;
  SensorModel s = SensorModel::fromPreset(p, id, ring);
  s.setMount(mount);
  s.setMountHeightSigma(height_sigma);
  s.setSelfMask(std::move(mask));
  return s;
}

Expected<RobotModel> parseRobotDescription(const YAML::Node& node, const std::string& file) {
  YamlMapReader r(node, file);
  RobotModel m;
  m.name = r.requireString("name");
  m.wheel_radius = r.getDouble("wheel_radius", m.wheel_radius, positiveRange(kMaxWheelRadius));
  m.max_step_up = r.getDouble("max_step_up", m.max_step_up, closedRange(0.0, kMaxStep));
  m.max_step_down = r.getDouble("max_step_down", m.max_step_down, closedRange(0.0, kMaxStep));
  m.max_slope = r.getDouble("max_slope", m.max_slope, closedRange(0.0, kMaxSlope));
  m.max_speed = r.getDouble("max_speed", m.max_speed, positiveRange(kMaxSpeed));
  m.max_decel = r.getDouble("max_decel", m.max_decel, positiveRange(kMaxDecel));
  m.reaction_time = r.getDouble("reaction_time", m.reaction_time, closedRange(0.0, kMaxReactionTime));
  if (!r.has("footprint")) r.fail("footprint", "is missing");
  for (const auto& t :
       r.getDoubleTuples("footprint", 2, closedRange(-kMaxBaseCoordinate, kMaxBaseCoordinate)))
    m.footprint.emplace_back(t[0], t[1]);
  if (r.status().isOk()) {
    if (m.footprint.size() < 3)
      r.fail("footprint",
             "must list at least three [x, y] points (has " + std::to_string(m.footprint.size()) + ")");
    else if (const std::string why = simplePolygonProblem(m.footprint); !why.empty())
      r.fail("footprint", why);
  }
  // Optional: {street|grass|dirt|other: {max_step_height, max_incline}} (doc/descriptions.md).
  auto tr = r.childReader("terrain_thresholds");
  for (const char* cls : {"street", "grass", "dirt", "other"}) {
    if (!tr.has(cls)) continue;
    auto cr = tr.childReader(cls);
    TerrainObstacleLimit lim;
    lim.max_step_height = cr.requireDouble("max_step_height", closedRange(0.0, kMaxStep));
    lim.max_incline = cr.requireDouble("max_incline", closedRange(0.0, kMaxSlope));
    if (Status st = firstError(tr, cr.finish()); !st.isOk()) return firstError(r, st);
    m.terrain_thresholds[cls] = lim;
  }
  if (Status st = firstError(r, tr.finish()); !st.isOk()) return st;
  // Optional: {street|grass|dirt|other: terrain name} (doc/descriptions.md).
  auto tm = r.childReader("terrain_materials");
  for (const char* cls : {"street", "grass", "dirt", "other"}) {
    if (!tm.has(cls)) continue;
    // requireString refuses an empty name; the store's name rule is checked where a run uses the names
    // (runMaterialSource), since the rule belongs to svdd/'s BoundaryStore.
    m.terrain_materials[cls] = tm.requireString(cls);
  }
  if (Status st = firstError(r, tm.finish()); !st.isOk()) return st;
  YAML::Node sensors = r.child("sensors");
  if (sensors && !sensors.IsSequence()) r.fail("sensors", "must be a list of {name, sensor, mount}");
  if (!r.status().isOk()) return r.status();
  if (sensors) {
    for (size_t k = 0; k < sensors.size(); ++k) {
      YamlMapReader sr(sensors[k], file, "sensors[" + std::to_string(k) + "]");
      SensorMount sm;
      sm.name = sr.requireString("name");
      sm.sensor = sr.getString("sensor", "");
      sm.features = sr.getString("features", "");
      sm.training = sr.getString("training", "");
      sm.has_pose = sr.has("mount");
      auto mr = sr.childReader("mount");
      sm.pose = readMountPose(mr);
      if (Status st = firstError(sr, mr.finish()); !st.isOk()) return st;
      if (Status st = sr.finish(); !st.isOk()) return st;
      m.sensors.push_back(sm);
    }
  }
  if (Status s = r.finish(); !s.isOk()) return s;
  return m;
}

/// The one sensors entry with a sensor file (a mixed-sensor robot's 3D lidar entry has a mount only), or
/// null.
const SensorMount* scanSensorEntry(const RobotModel& robot) {
  const SensorMount* found = nullptr;
  for (const auto& m : robot.sensors) {
    if (m.sensor.empty()) continue;
    if (found) return nullptr;
    found = &m;
  }
  return found;
}

}  // namespace

Expected<SensorModel> loadRobotSensor(const std::string& robot_path, const RobotModel& robot) {
  const SensorMount* entry = scanSensorEntry(robot);
  if (!entry) {
    const auto with_file = std::count_if(robot.sensors.begin(), robot.sensors.end(),
                                         [](const SensorMount& m) { return !m.sensor.empty(); });
    return Status::badInput(robot_path + ": lists " + std::to_string(with_file) +
                            " sensors with a sensor file; name the one to use with --sensor SENSOR.yaml");
  }
  const SensorMount& sm = *entry;
  auto sensor = loadSensorDescription((std::filesystem::path(robot_path).parent_path() / sm.sensor).string());
  if (sensor && sm.has_pose) sensor->setMount(sm.pose);
  return sensor;
}

std::string robotSensorFile(const std::string& robot_path, const RobotModel& robot) {
  const SensorMount* entry = scanSensorEntry(robot);
  if (!entry) return "";
  return (std::filesystem::path(robot_path).parent_path() / entry->sensor).string();
}

std::string robotSensorMountFile(const std::string& robot_path, const RobotModel& robot) {
  const SensorMount* entry = scanSensorEntry(robot);
  if (entry && entry->has_pose) return robot_path;
  return robotSensorFile(robot_path, robot);
}

namespace {

/// A file the scan sensor's entry names (`member`), resolved against the robot file's folder; "" for none.
std::string scanSensorEntryFile(const std::string& robot_path, const RobotModel& robot,
                                std::string SensorMount::*member) {
  const SensorMount* entry = scanSensorEntry(robot);
  if (!entry || (entry->*member).empty()) return "";
  return (std::filesystem::path(robot_path).parent_path() / (entry->*member)).string();
}

}  // namespace

std::string robotFeaturesFile(const std::string& robot_path, const RobotModel& robot) {
  return scanSensorEntryFile(robot_path, robot, &SensorMount::features);
}

std::string robotTrainingFile(const std::string& robot_path, const RobotModel& robot) {
  return scanSensorEntryFile(robot_path, robot, &SensorMount::training);
}

std::vector<std::pair<std::string, std::string>> robotNamedFiles(const std::string& robot_path,
                                                                 const RobotModel& robot) {
  const std::filesystem::path folder = std::filesystem::path(robot_path).parent_path();
  std::vector<std::pair<std::string, std::string>> out;
  for (const SensorMount& m : robot.sensors)
    for (const auto& [what, named] :
         {std::pair{"sensor file", &m.sensor}, std::pair{"features file", &m.features},
          std::pair{"training file", &m.training}})
      if (!named->empty()) out.emplace_back(what, (folder / *named).string());
  return out;
}

Expected<SensorModel> loadSensorDescription(const std::string& path) {
  auto node = loadYamlFile(path);
  if (!node) return node.status();
  return parseSensorDescription(*node, path);
}

Expected<RobotModel> loadRobotDescription(const std::string& path) {
  auto node = loadYamlFile(path);
  if (!node) return node.status();
  return parseRobotDescription(*node, path);
}

}  // namespace tread
