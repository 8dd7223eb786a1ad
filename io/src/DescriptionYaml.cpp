#include "tread/io/DescriptionYaml.hpp"

#include <cmath>
#include <filesystem>

namespace tread {

MountPose readMountPose(YamlMapReader& r) {
  MountPose m;
  m.x = r.getDouble("x", 0.0);
  m.y = r.getDouble("y", 0.0);
  m.z = r.getDouble("z", 0.0);
  m.roll = r.getDouble("roll", 0.0);
  m.pitch = r.getDouble("pitch", 0.0);
  m.yaw = r.getDouble("yaw", 0.0);
  return m;
}

void emitMountPose(YAML::Emitter& out, const MountPose& m) {
  out << YAML::Flow << YAML::BeginMap << YAML::Key << "x" << YAML::Value << m.x << YAML::Key << "y"
      << YAML::Value << m.y << YAML::Key << "z" << YAML::Value << m.z << YAML::Key << "roll" << YAML::Value
      << m.roll << YAML::Key << "pitch" << YAML::Value << m.pitch << YAML::Key << "yaw" << YAML::Value
      << m.yaw << YAML::EndMap;
}

Expected<SensorModel> parseSensorDescription(const YAML::Node& node, const std::string& file) {
  YamlMapReader r(node, file);
  const std::string preset_name = r.requireString("preset");
  const std::string id = r.getString("id", preset_name);
  const int ring = r.getInt("ring", 0);
  if (!r.status().isOk()) return r.status();
  auto preset = findSensorPreset(preset_name);
  if (!preset) {
    r.fail("preset", preset.status().message());
    return r.status();
  }
  SensorPreset p = *preset;
  p.angle_min = r.getDouble("angle_min", p.angle_min);
  p.angle_increment = r.getDouble("angle_increment", p.angle_increment);
  p.beam_count = r.getInt("beam_count", p.beam_count);
  p.rate_hz = r.getNonNegative("rate_hz", p.rate_hz);
  p.range_min = r.getNonNegative("range_min", p.range_min);
  p.range_max = r.getNonNegative("range_max", p.range_max);
  p.range_noise_sigma = r.getNonNegative("range_noise_sigma", p.range_noise_sigma);
  const double height_sigma = r.getNonNegative("mount_height_sigma", 0.002);
  auto mr = r.childReader("mount");
  const MountPose mount = readMountPose(mr);
  if (Status s = mr.finish(); !s.isOk()) return s;
  if (p.beam_count <= 0) r.fail("beam_count", "must be positive");
  if (p.angle_increment == 0.0) r.fail("angle_increment", "must not be zero");
  if (p.range_max <= p.range_min) r.fail("range_max", "must exceed range_min");
  if (p.kind == SensorKind::Ring && (ring < 0 || ring >= static_cast<int>(p.ring_elevations.size())))
    r.fail("ring", "out of range for preset " + p.name);
  if (Status s = r.finish(); !s.isOk()) return s;
  SensorModel s = SensorModel::fromPreset(p, id, ring);
  s.setMount(mount);
  s.setMountHeightSigma(height_sigma);
  return s;
}

Expected<SensorModel> loadRobotSensor(const std::string& robot_path, const RobotModel& robot) {
  if (robot.sensors.size() != 1)
    return Status::badInput(robot_path + ": lists " + std::to_string(robot.sensors.size()) +
                            " sensors; name the one to use with --sensor SENSOR.yaml");
  const SensorMount& sm = robot.sensors.front();
  if (sm.sensor.empty())
    return Status::badInput(robot_path + ": sensors[0] names no sensor file; give --sensor SENSOR.yaml");
  auto sensor = loadSensorDescription((std::filesystem::path(robot_path).parent_path() / sm.sensor).string());
  if (sensor && sm.has_pose) sensor->setMount(sm.pose);
  return sensor;
}

Expected<SensorModel> loadSensorDescription(const std::string& path) {
  auto node = loadYamlFile(path);
  if (!node) return node.status();
  return parseSensorDescription(*node, path);
}

Expected<RobotModel> parseRobotDescription(const YAML::Node& node, const std::string& file) {
  YamlMapReader r(node, file);
  RobotModel m;
  m.name = r.requireString("name");
  m.wheel_radius = r.getNonNegative("wheel_radius", m.wheel_radius);
  m.max_step_up = r.getNonNegative("max_step_up", m.max_step_up);
  m.max_step_down = r.getNonNegative("max_step_down", m.max_step_down);
  m.max_slope = r.getNonNegative("max_slope", m.max_slope);
  YAML::Node fp = r.child("footprint");
  if (!fp || !fp.IsSequence() || fp.size() < 3) {
    r.fail("footprint", "must be a list of at least three [x, y] points");
  } else {
    for (const auto& pt : fp) {
      if (!pt.IsSequence() || pt.size() != 2) {
        r.fail("footprint", "entries must be [x, y]");
        break;
      }
      m.footprint.emplace_back(pt[0].as<double>(), pt[1].as<double>());
    }
  }
  YAML::Node sensors = r.child("sensors");
  if (sensors && sensors.IsSequence()) {
    int k = 0;
    for (const auto& s : sensors) {
      YamlMapReader sr(s, file, "sensors[" + std::to_string(k++) + "]");
      SensorMount sm;
      sm.name = sr.requireString("name");
      sm.sensor = sr.getString("sensor", "");
      sm.has_pose = sr.has("mount");
      auto mr = sr.childReader("mount");
      sm.pose = readMountPose(mr);
      if (Status st = mr.finish(); !st.isOk()) return st;
      if (Status st = sr.finish(); !st.isOk()) return st;
      m.sensors.push_back(sm);
    }
  }
  if (Status s = r.finish(); !s.isOk()) return s;
  return m;
}

Expected<RobotModel> loadRobotDescription(const std::string& path) {
  auto node = loadYamlFile(path);
  if (!node) return node.status();
  return parseRobotDescription(*node, path);
}

}  // namespace tread
