#include "tread/io/CalibrationFile.hpp"
#include "tread/io/ContentHash.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "tread/core/Limits.hpp"
#include "tread/io/AtomicFile.hpp"
#include "tread/yaml/YamlMapReader.hpp"
#include "tread/yaml/YamlText.hpp"

namespace tread {
namespace {

// Accepted ranges of the CALIB.yaml values (doc/calibration.md, "Accepted values"): plausibility bounds that
// refuse a corrupted or hand-edited file (a bias of 4294967296 m, a negative sigma) before it reaches the
// projection.
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kMaxRangeBias = 1.0;            // [m]; the calibrator itself rejects beams beyond 5 cm
constexpr double kMaxRangeBiasVariance = 400.0;  // [m^2]: prior 1 m^2 over the shallowest floor beam's d_z^2
constexpr double kMaxAngleSigma = std::numbers::pi;    // [rad]
constexpr double kMaxLengthSigma = 1.0;                // noise, height noise, gauge projection norm [m]
constexpr double kMaxHeightOverSinTiltSigma = 1000.0;  // [m]
constexpr double kMaxDtiltDh = 1e4;                    // [rad/m]: h >= 1 cm, tilt <= 89 deg
constexpr double kMaxResidualRms = 10.0;               // [m]
constexpr int kMaxScansUsed = 1000000000;

const std::vector<std::string>& mountParameterNames() {
  static const std::vector<std::string> names = {"x", "y", "z", "roll", "pitch", "yaw"};
  return names;
}

}  // namespace

Status saveCalibration(const std::string& path, const SensorCalibration& c) {
  YAML::Emitter out;
  out.SetDoublePrecision(9);
  out << YAML::BeginMap;
  out << YAML::Key << "sensor_id" << YAML::Value << YamlText{c.sensor_id};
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
  if (!r.has("beam_count")) r.fail("beam_count", "is missing");
  c.beam_count = r.getInt("beam_count", 0, 1, kMaxBeamCount);
  c.angle_min = r.requireDouble("angle_min", closedRange(-kTwoPi, kTwoPi));
  c.angle_increment = r.requireDouble("angle_increment", closedRange(-kTwoPi, kTwoPi));
  if (r.has("angle_increment") && c.angle_increment == 0.0) r.fail("angle_increment", "must not be zero");
  if (std::abs(c.angle_increment) * (c.beam_count - 1) > kTwoPi * (1.0 + 1e-9))
    r.fail("angle_increment",
           "makes the beam table span more than one turn (|angle_increment| * (beam_count - 1) > 2 pi)");
  auto mr = r.childReader("mount");
  c.mount = readMountPose(mr);
  if (Status s = mr.finish(); !s.isOk()) return r.status().isOk() ? s : r.status();
  c.held = r.getStrings("held");
  for (size_t i = 0; i < c.held.size(); ++i) {
    const auto& names = mountParameterNames();
    if (std::find(names.begin(), names.end(), c.held[i]) == names.end()) {
      r.fail("held", "entry " + std::to_string(i) + " '" + c.held[i] +
                         "' is not a mount parameter (x, y, z, roll, pitch or yaw)");
      break;
    }
    if (std::find(c.held.begin(), c.held.begin() + static_cast<long>(i), c.held[i]) !=
        c.held.begin() + static_cast<long>(i)) {
      r.fail("held", "lists '" + c.held[i] + "' twice");
      break;
    }
  }
  const ValueRange angle_sigma = closedRange(0.0, kMaxAngleSigma);
  const ValueRange length_sigma = closedRange(0.0, kMaxLengthSigma);
  c.pitch_sigma = r.getDouble("pitch_sigma", 0.0, angle_sigma);
  c.roll_sigma = r.getDouble("roll_sigma", 0.0, angle_sigma);
  c.height_over_sin_tilt_sigma =
      r.getDouble("height_over_sin_tilt_sigma", 0.0, closedRange(0.0, kMaxHeightOverSinTiltSigma));
  c.dtilt_dh = r.getDouble("dtilt_dh", 0.0, closedRange(-kMaxDtiltDh, kMaxDtiltDh));
  c.gauge_projection_norm = r.getDouble("gauge_projection_norm", 0.0, length_sigma);
  c.noise_sigma = r.getDouble("noise_sigma", 0.0, length_sigma);
  c.height_noise_sigma = r.getDouble("height_noise_sigma", 0.0, length_sigma);
  c.residual_rms_before = r.getDouble("residual_rms_before", 0.0, closedRange(0.0, kMaxResidualRms));
  c.residual_rms_after = r.getDouble("residual_rms_after", 0.0, closedRange(0.0, kMaxResidualRms));
  c.scans_used = r.getInt("scans_used", 0, 0, kMaxScansUsed);
  c.input_hash = r.getString("input_hash", "");
  c.uncalibrated = r.getInts("uncalibrated", 0, std::max(c.beam_count - 1, 0));
  c.range_bias = r.getDoubles("range_bias", closedRange(-kMaxRangeBias, kMaxRangeBias));
  c.range_bias_variance = r.getDoubles("range_bias_variance", closedRange(0.0, kMaxRangeBiasVariance));
  if (r.status().isOk() && static_cast<int>(c.range_bias.size()) != c.beam_count)
    r.fail("range_bias", "has " + std::to_string(c.range_bias.size()) + " entries, beam_count is " +
                             std::to_string(c.beam_count));
  if (r.status().isOk() && !c.range_bias_variance.empty() &&
      static_cast<int>(c.range_bias_variance.size()) != c.beam_count)
    r.fail("range_bias_variance", "has " + std::to_string(c.range_bias_variance.size()) +
                                      " entries, beam_count is " + std::to_string(c.beam_count));
  if (Status s = r.finish(); !s.isOk()) return s;
  return c;
}

Status checkCalibrationMatches(const SensorCalibration& c, const SensorModel& s, const std::string& file) {
  if (c.beam_count != s.beamCount())
    return Status::badInput(file + ": calibration has " + std::to_string(c.beam_count) + " beams, sensor '" +
                            s.id() + "' has " + std::to_string(s.beamCount()));
  if (!BinTable{c.beam_count, c.angle_min, c.angle_increment}.sameAs(s.table())) {
    std::ostringstream m;
    m << file << ": calibration angle table (min " << c.angle_min << ", step " << c.angle_increment
      << ") differs from sensor '" << s.id() << "' (min " << s.angleMin() << ", step " << s.angleIncrement()
      << ")";
    return Status::badInput(m.str());
  }
  // Another sensor's mount and bias table, on the same beam table, would be applied as this one's.
  if (!c.sensor_id.empty() && c.sensor_id != s.id())
    return Status::badInput(file + ": calibration of sensor '" + c.sensor_id + "', this run's sensor is '" +
                            s.id() + "'");
  return Status::ok();
}

std::string calibrationHash(const SensorCalibration& c) {
  std::ostringstream o;
  o.precision(17);
  o << c.sensor_id << ' ' << c.beam_count << ' ' << c.angle_min << ' ' << c.angle_increment << ' '
    << c.mount.x << ' ' << c.mount.y << ' ' << c.mount.z << ' ' << c.mount.roll << ' ' << c.mount.pitch << ' '
    << c.mount.yaw;
  for (const double b : c.range_bias) o << ' ' << b;
  return contentHash(o.str());
}

}  // namespace tread
