#include "tread/io/CalibrationFile.hpp"

#include <cmath>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "tread/io/AtomicFile.hpp"
#include "tread/io/DescriptionYaml.hpp"
#include "tread/io/YamlFile.hpp"

namespace tread {

Status saveCalibration(const std::string& path, const SensorCalibration& c) {
  YAML::Emitter out;
  out.SetDoublePrecision(9);
  out << YAML::BeginMap;
  out << YAML::Key << "sensor_id" << YAML::Value << c.sensor_id;
  out << YAML::Key << "preset" << YAML::Value << c.preset;
  out << YAML::Key << "beam_count" << YAML::Value << c.beam_count;
  out << YAML::Key << "angle_min" << YAML::Value << c.angle_min;
  out << YAML::Key << "angle_increment" << YAML::Value << c.angle_increment;
  out << YAML::Key << "mount" << YAML::Value;
  emitMountPose(out, c.mount);
  out << YAML::Key << "held" << YAML::Value << YAML::Flow << c.held;
  out << YAML::Key << "pitch_sigma" << YAML::Value << c.pitch_sigma;
  out << YAML::Key << "roll_sigma" << YAML::Value << c.roll_sigma;
  out << YAML::Key << "height_over_sin_tilt_sigma" << YAML::Value << c.height_over_sin_tilt_sigma;
  out << YAML::Key << "dtilt_dh" << YAML::Value << c.dtilt_dh;
  out << YAML::Key << "gauge_projection_norm" << YAML::Value << c.gauge_projection_norm;
  out << YAML::Key << "noise_sigma" << YAML::Value << c.noise_sigma;
  out << YAML::Key << "height_noise_sigma" << YAML::Value << c.height_noise_sigma;
  out << YAML::Key << "residual_rms_before" << YAML::Value << c.residual_rms_before;
  out << YAML::Key << "residual_rms_after" << YAML::Value << c.residual_rms_after;
  out << YAML::Key << "scans_used" << YAML::Value << c.scans_used;
  out << YAML::Key << "input_hash" << YAML::Value << c.input_hash;
  out << YAML::Key << "uncalibrated" << YAML::Value << YAML::Flow << c.uncalibrated;
  out << YAML::Key << "range_bias" << YAML::Value << YAML::Flow << c.range_bias;
  out << YAML::Key << "range_bias_variance" << YAML::Value << YAML::Flow << c.range_bias_variance;
  out << YAML::EndMap;
  return writeFileAtomic(path, std::string(out.c_str()) + "\n");
}

Expected<SensorCalibration> loadCalibration(const std::string& path) {
  auto node = loadYamlFile(path);
  if (!node) return node.status();
  YamlMapReader r(*node, path);
  SensorCalibration c;
  c.sensor_id = r.getString("sensor_id", "");
  c.preset = r.getString("preset", "");
  c.beam_count = r.getInt("beam_count", 0);
  c.angle_min = r.requireDouble("angle_min");
  c.angle_increment = r.requireDouble("angle_increment");
  auto mr = r.childReader("mount");
  c.mount = readMountPose(mr);
  if (Status s = mr.finish(); !s.isOk()) return s;
  YAML::Node held = r.child("held");
  if (held && held.IsSequence())
    for (const auto& h : held) c.held.push_back(h.as<std::string>());
  c.pitch_sigma = r.getNonNegative("pitch_sigma", 0.0);
  c.roll_sigma = r.getNonNegative("roll_sigma", 0.0);
  c.height_over_sin_tilt_sigma = r.getNonNegative("height_over_sin_tilt_sigma", 0.0);
  c.dtilt_dh = r.getDouble("dtilt_dh", 0.0);
  c.gauge_projection_norm = r.getNonNegative("gauge_projection_norm", 0.0);
  c.noise_sigma = r.getNonNegative("noise_sigma", 0.0);
  c.height_noise_sigma = r.getNonNegative("height_noise_sigma", 0.0);
  c.residual_rms_before = r.getNonNegative("residual_rms_before", 0.0);
  c.residual_rms_after = r.getNonNegative("residual_rms_after", 0.0);
  c.scans_used = r.getInt("scans_used", 0);
  c.input_hash = r.getString("input_hash", "");
  for (double u : r.getDoubles("uncalibrated")) c.uncalibrated.push_back(static_cast<int>(u));
  c.range_bias = r.getDoubles("range_bias");
  c.range_bias_variance = r.getDoubles("range_bias_variance");
  if (c.beam_count <= 0) r.fail("beam_count", "must be positive");
  if (static_cast<int>(c.range_bias.size()) != c.beam_count)
    r.fail("range_bias", "has " + std::to_string(c.range_bias.size()) + " entries, beam_count is " +
                             std::to_string(c.beam_count));
  if (!c.range_bias_variance.empty() && static_cast<int>(c.range_bias_variance.size()) != c.beam_count)
    r.fail("range_bias_variance", "has " + std::to_string(c.range_bias_variance.size()) +
                                      " entries, beam_count is " + std::to_string(c.beam_count));
  for (double b : c.range_bias)
    if (!std::isfinite(b)) {
      r.fail("range_bias", "holds a non-finite value");
      break;
    }
  if (Status s = r.finish(); !s.isOk()) return s;
  return c;
}

Status checkCalibrationMatches(const SensorCalibration& c, const SensorModel& s, const std::string& file) {
  if (c.beam_count != s.beamCount())
    return Status::badInput(file + ": calibration has " + std::to_string(c.beam_count) + " beams, sensor '" +
                            s.id() + "' has " + std::to_string(s.beamCount()));
  if (std::abs(c.angle_min - s.angleMin()) > 1e-6 ||
      std::abs(c.angle_increment - s.angleIncrement()) > 1e-9) {
    std::ostringstream m;
    m << file << ": calibration angle table (min " << c.angle_min << ", step " << c.angle_increment
      << ") differs from sensor '" << s.id() << "' (min " << s.angleMin() << ", step " << s.angleIncrement()
      << ")";
    return Status::badInput(m.str());
  }
  return Status::ok();
}

}  // namespace tread
