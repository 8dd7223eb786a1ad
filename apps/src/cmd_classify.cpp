// tread classify: per-beam traversable / obstacle predictions from a bag or a labelled dataset
// (doc/baseline.md, doc/eval.md for the predictions file). Methods: baseline (the conventional cascade); svdd
// comes later.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>

#include "Command.hpp"
#include "Progress.hpp"
#include "tread/baseline/CascadeClassifier.hpp"
#include "tread/core/Attitude.hpp"
#include "tread/core/ScanBinner.hpp"
#include "tread/core/ScanProjector.hpp"
#include "tread/eval/DatasetScanLines.hpp"
#include "tread/io/CalibrationFile.hpp"
#include "tread/io/DescriptionYaml.hpp"
#include "tread/io/PredictionsFile.hpp"
#include "tread/io/SensorLog.hpp"
#include "tread/io/YamlFile.hpp"

namespace tread::app {
namespace {

constexpr uint8_t kUnknownLabel = static_cast<uint8_t>(PredictedLabel::Unknown);

// How the IMU attitude enters the projection. The support plane follows the terrain's slope, the IMU follows
// gravity: "highpass" keeps only the fast part of the IMU attitude (chassis vibration) by subtracting its
// running mean, so a robot on a ramp still sees the ramp as its support plane.
enum class ImuMode { Off, Raw, Highpass };

struct ClassifyConfig {
  CascadeParams cascade;
  ImuMode imu = ImuMode::Highpass;
  double imu_time_constant = 1.0;  ///< [s] of the running mean removed in highpass mode
};

Expected<ClassifyConfig> loadConfig(const std::string& path) {
  ClassifyConfig c;
  auto root = loadYamlFile(path);
  if (!root) return root.status();
  if (!root->IsMap()) return Status::badInput(path + ": the baseline configuration must be a YAML map");
  YamlMapReader r(*root, path);
  CascadeParams& p = c.cascade;
  p.k = r.getNonNegative("k", p.k);
  p.neighbour_radius = r.getNonNegative("neighbour_radius", p.neighbour_radius);
  p.smoothing_bins = r.getInt("smoothing_bins", p.smoothing_bins);
  if (p.smoothing_bins < 0) r.fail("smoothing_bins", "must be >= 0");
  p.max_neighbour_bins = r.getInt("max_neighbour_bins", p.max_neighbour_bins);
  if (p.max_neighbour_bins < 1) r.fail("max_neighbour_bins", "must be at least 1");
  p.height_filter = r.getBool("height_filter", p.height_filter);
  p.slope_allowance = r.getBool("slope_allowance", p.slope_allowance);
  p.difference_filter = r.getBool("difference_filter", p.difference_filter);
  p.slope_filter = r.getBool("slope_filter", p.slope_filter);
  p.slope_baseline = r.getNonNegative("slope_baseline", p.slope_baseline);
  p.range_noise_sigma = r.getNonNegative("range_noise_sigma", p.range_noise_sigma);
  const std::string imu = r.getString("imu", "highpass");
  if (imu == "off")
    c.imu = ImuMode::Off;
  else if (imu == "raw")
    c.imu = ImuMode::Raw;
  else if (imu == "highpass")
    c.imu = ImuMode::Highpass;
  else
    r.fail("imu", "must be off, raw or highpass, not '" + imu + "'");
  c.imu_time_constant = r.getNonNegative("imu_time_constant", c.imu_time_constant);
  if (Status s = r.finish(); !s.isOk()) return s;
  return c;
}

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

class ClassifyCommand : public Command {
 public:
  std::string name() const override { return "classify"; }
  std::string description() const override {
    return "Classify every beam of a bag (or of a CASIA / SemanticKITTI folder) as traversable, obstacle or "
           "unknown";
  }

  void setup(CLI::App& sub) override {
    sub.add_option("--method", method_, "Classifier: baseline (the conventional cascade of height filters)")
        ->required();
    sub.add_option("--bag", bag_, "Input ROS 2 bag (folder, .db3 or .mcap)");
    sub.add_option("--casia", casia_, "Input CASIA frames folder (rings 0-6 as scan lines) instead of a bag");
    sub.add_option("--semantickitti", kitti_,
                   "Input SemanticKITTI folder (velodyne/, times.txt) instead of a bag");
    sub.add_option("--robot", robot_, "Robot description YAML (step and slope limits, wheel radius)")
        ->required();
    sub.add_option("--sensor", sensor_, "Sensor description YAML (beam table, nominal mount, noise)");
    sub.add_option("--calib", calib_, "CALIB.yaml: calibrated mount and per-beam range bias (bags only)");
    sub.add_option("--config", config_,
                   "Baseline parameters YAML (default: the built-in values of "
                   "baseline/config/baseline.yaml)");
    sub.add_option("--k", k_, "Override the noise multiplier k of the configuration (for tuning sweeps)");
    sub.add_option("--scan-topic", scan_topic_, "LaserScan topic")->capture_default_str();
    sub.add_option("--out", out_, "Output predictions file (doc/eval.md)")->required();
    sub.add_flag("--json", json_, "Print a JSON summary on stdout");
  }

  int run(CLI::App&) override {
    if (method_ != "baseline")
      return reportStatus(Status::badInput("--method: unknown method '" + method_ + "' (known: baseline)"));
    const int inputs = !bag_.empty() + !casia_.empty() + !kitti_.empty();
    if (inputs != 1)
      return reportStatus(Status::badInput("give exactly one input: --bag, --casia or --semantickitti"));
    if (!calib_.empty() && bag_.empty())
      return reportStatus(Status::badInput("--calib applies to --bag input only"));
    if (!bag_.empty() && sensor_.empty())
      return reportStatus(Status::badInput("--bag needs --sensor SENSOR.yaml"));
    ClassifyConfig config;
    if (!config_.empty()) {
      auto c = loadConfig(config_);
      if (!c) return reportStatus(c.status());
      config = *c;
    }
    if (k_) {
      if (!(*k_ >= 0.0)) return reportStatus(Status::badInput("--k: must be >= 0"));
      config.cascade.k = *k_;
    }
    auto robot = loadRobotDescription(robot_);
    if (!robot) return reportStatus(robot.status());
    robot_model_ = *robot;
    Predictions pred;
    pred.meta["method"] = "baseline";
    pred.meta["robot"] = robot_;
    pred.meta["k"] = fmt(config.cascade.k);
    if (!config_.empty()) pred.meta["config"] = config_;
    Status s = !bag_.empty() ? classifyBag(config, pred) : classifyDataset(config, pred);
    if (!s.isOk()) return reportStatus(s);
    if (Status w = writePredictions(out_, pred); !w.isOk()) return reportStatus(w);
    int64_t obstacles = 0, unknown = 0, beams = 0;
    for (const auto& sc : pred.scans)
      for (uint8_t l : sc.label) {
        ++beams;
        obstacles += l == static_cast<uint8_t>(PredictedLabel::Obstacle);
        unknown += l == kUnknownLabel;
      }
    if (json_) {
      std::cout << "{\"out\": \"" << out_ << "\", \"method\": \"baseline\", \"k\": " << config.cascade.k
                << ", \"scans\": " << pred.scans.size() << ", \"beams\": " << beams
                << ", \"obstacle\": " << obstacles << ", \"unknown\": " << unknown << "}\n";
    } else {
      std::cout << "classify: " << pred.scans.size() << " scans, " << beams << " beams: " << obstacles
                << " obstacle, " << unknown << " unknown -> " << out_ << "\n";
    }
    return kExitOk;
  }

 private:
  Status classifyBag(const ClassifyConfig& config, Predictions& pred) {
    auto sensor_desc = loadSensorDescription(sensor_);
    if (!sensor_desc) return sensor_desc.status();
    SensorModel sensor = *sensor_desc;
    ScanProjector projector(sensor);
    MountPose mount = sensor.mount();
    if (!calib_.empty()) {
      auto calib = loadCalibration(calib_);
      if (!calib) return calib.status();
      if (Status s = checkCalibrationMatches(*calib, sensor, calib_); !s.isOk()) return s;
      mount = calib->mount;
      projector.setMount(mount);
      if (!calib->range_bias.empty()) projector.setRangeBias(calib->range_bias);
      pred.meta["calib"] = calib_;
    }
    const double sigma =
        config.cascade.range_noise_sigma > 0.0 ? config.cascade.range_noise_sigma : sensor.rangeNoiseSigma();
    const std::vector<float> sigma_h = CascadeClassifier::heightSigmas(sensor, mount, sigma);
    const CascadeClassifier classifier(robot_model_, config.cascade);
    SensorLogTopics topics;
    topics.scan = scan_topic_;
    auto reader = SensorLogReader::open(bag_, topics);
    if (!reader) return reader.status();
    pred.beam_count = sensor.beamCount();
    pred.meta["input"] = bag_;
    pred.meta["sensor"] = sensor_;
    ScanBinner binner(sensor);
    BinnedScan binned;
    BeamPoints points;
    std::optional<Attitude> attitude;
    std::optional<Attitude> mean;  // running mean of the IMU attitude (highpass mode)
    int64_t last_imu_ns = 0;
    Progress progress("classify", (*reader)->scanCount());
    SensorLogEvent ev;
    int64_t done = 0;
    for (;;) {
      auto more = (*reader)->next(ev);
      if (!more) return more.status();
      if (!*more) break;
      if (ev.kind == SensorLogEvent::Kind::Imu && config.imu != ImuMode::Off) {
        const auto& q = ev.imu.orientation;
        const auto a = attitudeFromQuaternion(q[0], q[1], q[2], q[3]);
        if (!a) continue;
        if (config.imu == ImuMode::Raw) {
          attitude = a;
          continue;
        }
        if (!mean) {
          mean = a;
        } else {
          const double dt = std::max(0.0, 1e-9 * static_cast<double>(ev.imu.stamp_ns - last_imu_ns));
          const double w =
              config.imu_time_constant > 0.0 ? 1.0 - std::exp(-dt / config.imu_time_constant) : 1.0;
          mean->roll += w * (a->roll - mean->roll);
          mean->pitch += w * (a->pitch - mean->pitch);
        }
        last_imu_ns = ev.imu.stamp_ns;
        attitude = Attitude{a->roll - mean->roll, a->pitch - mean->pitch};
        continue;
      }
      if (ev.kind != SensorLogEvent::Kind::Scan) continue;
      if (Status s = binner.bin(ev.scan, binned); !s.isOk())
        return s.withContext(bag_ + ": " + scan_topic_ + " message " + std::to_string(ev.message_index));
      projector.project(binned, attitude, points);
      PredictionScan ps;
      ps.stamp_ns = ev.scan.stamp_ns;
      classifier.classify(points, sigma_h, ps.label, ps.score);
      if (pred.find(ps.stamp_ns) >= 0)
        return Status::badInput(bag_ + ": " + scan_topic_ + " message " + std::to_string(ev.message_index) +
                                ": repeated scan stamp " + std::to_string(ps.stamp_ns));
      pred.by_stamp[ps.stamp_ns] = static_cast<int>(pred.scans.size());
      pred.scans.push_back(std::move(ps));
      progress.update(++done);
    }
    progress.finish();
    return Status::ok();
  }

  Status classifyDataset(const ClassifyConfig& config, Predictions& pred) {
    const bool casia = !casia_.empty();
    const std::string dir = casia ? casia_ : kitti_;
    auto ds = DatasetScanLines::open(dir, casia ? "casia" : "semantickitti");
    if (!ds) return ds.status();
    // Dataset points are in the sensor frame; the sensor description gives the mount that puts them on the
    // road.
    MountPose mount;
    double sigma = ds->grid().rangeNoiseSigma();
    if (!sensor_.empty()) {
      auto sd = loadSensorDescription(sensor_);
      if (!sd) return sd.status();
      mount = sd->mount();
      sigma = sd->rangeNoiseSigma();
      pred.meta["sensor"] = sensor_;
    } else {
      return Status::badInput(std::string(casia ? "--casia" : "--semantickitti") +
                              " needs --sensor SENSOR.yaml giving the mount above the road");
    }
    if (config.cascade.range_noise_sigma > 0.0) sigma = config.cascade.range_noise_sigma;
    pred.beam_count = ds->grid().beamCount();
    pred.meta["input"] = dir;
    const CascadeClassifier classifier(robot_model_, config.cascade);
    const Eigen::Matrix3f rot = mount.rotation().cast<float>();
    const Eigen::Vector3f trans = mount.translation().cast<float>();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    BeamPoints points;
    std::vector<float> sigma_h;
    Progress progress("classify", static_cast<int64_t>(ds->frames().size()));
    for (size_t k = 0; k < ds->frames().size(); ++k) {
      auto lines = ds->read(k, false);
      if (!lines) return lines.status();
      for (const DatasetScanLine& l : *lines) {
        const int n = static_cast<int>(l.valid.size());
        points.reset(n);
        points.stamp_ns = l.stamp_ns;
        sigma_h.assign(static_cast<size_t>(n), 0.0f);
        for (size_t i = 0; i < l.valid.size(); ++i) {
          if (!l.valid[i]) {
            points.point[i] = Eigen::Vector3f(nan, nan, nan);
            points.height[i] = nan;
            points.range[i] = nan;
            points.valid[i] = 0;
            continue;
          }
          const float range = l.point[i].norm();
          const Eigen::Vector3f p = rot * l.point[i] + trans;
          points.point[i] = p;
          points.height[i] = p.z();
          points.range[i] = range;
          points.valid[i] = range > 0.0f ? 1 : 0;
          // sigma_h = sigma |d_z| with d_z the beam direction's vertical component in the base frame.
          sigma_h[i] =
              range > 0.0f ? static_cast<float>(sigma * std::abs((rot * l.point[i]).z() / range)) : 0.0f;
        }
        PredictionScan ps;
        ps.stamp_ns = l.stamp_ns;
        classifier.classify(points, sigma_h, ps.label, ps.score);
        pred.scans.push_back(std::move(ps));
      }
      progress.update(static_cast<int64_t>(k + 1));
    }
    progress.finish();
    return Status::ok();
  }

  std::string method_, bag_, casia_, kitti_, robot_, sensor_, calib_, config_, out_;
  std::string scan_topic_ = "/scan";
  std::optional<double> k_;
  bool json_ = false;
  RobotModel robot_model_;
};

const bool registered = registerCommand([] { return std::make_unique<ClassifyCommand>(); });

}  // namespace
}  // namespace tread::app
