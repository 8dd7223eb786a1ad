// tread features: per-beam terrain features [d, r, h, c] of every scan of a bag (doc/features.md), and
// tread features fit-gp: learns the ground GP's hyperparameters from a bag by maximum marginal likelihood.
#include <cmath>
#include <iostream>
#include <optional>
#include <sstream>

#include "Command.hpp"
#include "FeatureConfigFile.hpp"
#include "Progress.hpp"
#include "tread/core/Attitude.hpp"
#include "tread/core/PoseTrack.hpp"
#include "tread/core/RobotModel.hpp"
#include "tread/core/ScanBinner.hpp"
#include "tread/core/ScanProjector.hpp"
#include "tread/features/FeatureExtractor.hpp"
#include "tread/features/GpHyperparameterFit.hpp"
#include "tread/io/BeamTableFile.hpp"
#include "tread/io/CalibrationFile.hpp"
#include "tread/io/DescriptionYaml.hpp"
#include "tread/io/SensorLog.hpp"

namespace tread::app {
namespace {

double yawOf(const std::array<double, 4>& q) {
  return std::atan2(2.0 * (q[3] * q[2] + q[0] * q[1]), 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]));
}

/// Inputs shared by both subcommands.
struct FeatureInputs {
  std::string bag, calib, robot, sensor, config, scan_topic = "/scan";
};

/// Streams a bag's scans through binning, projection (calibrated mount and range bias) and a callback.
class ScanPipeline {
 public:
  Status open(const FeatureInputs& in) {
    std::optional<RobotModel> robot;
    if (!in.robot.empty()) {
      auto loaded = loadRobotDescription(in.robot);
      if (!loaded) return loaded.status();
      robot = std::move(*loaded);
    }
    // The sensor: --sensor, else the one sensor the robot description lists.
    if (in.sensor.empty() && !robot)
      return Status::badInput("features: give --sensor SENSOR.yaml or --robot ROBOT.yaml");
    auto sensor = in.sensor.empty() ? loadRobotSensor(in.robot, *robot) : loadSensorDescription(in.sensor);
    if (!sensor) return sensor.status();
    sensor_ = std::move(*sensor);
    projector_.emplace(sensor_);
    if (!in.calib.empty()) {
      auto calib = loadCalibration(in.calib);
      if (!calib) return calib.status();
      if (Status s = checkCalibrationMatches(*calib, sensor_, in.calib); !s) return s;
      projector_->setMount(calib->mount);
      if (!calib->range_bias.empty()) projector_->setRangeBias(calib->range_bias);
    }
    config_ = FeatureConfig{};
    if (!in.config.empty()) {
      auto cfg = loadFeatureConfig(in.config);
      if (!cfg) return cfg.status();
      config_ = *cfg;
    }
    SensorLogTopics topics;
    topics.scan = in.scan_topic;
    auto reader = SensorLogReader::open(in.bag, topics);
    if (!reader) return reader.status();
    reader_ = std::move(*reader);
    bag_ = in.bag;
    return Status::ok();
  }

  /// Calls fn(points, travelled) for every scan. @return BadInput naming the bag and message on a bad
  /// message.
  template <typename Fn>
  Status run(Fn fn) {
    ScanBinner binner(sensor_);
    BinnedScan binned;
    BeamPoints points;
    PoseTrack odom;
    std::optional<Attitude> attitude;
    SensorLogEvent ev;
    Progress progress("features", reader_->scanCount());
    int64_t scans = 0;
    while (true) {
      auto more = reader_->next(ev);
      if (!more) return more.status();
      if (!*more) break;
      if (ev.kind == SensorLogEvent::Kind::Imu) {
        const auto& q = ev.imu.orientation;
        attitude = attitudeFromQuaternion(q[0], q[1], q[2], q[3]);
      } else if (ev.kind == SensorLogEvent::Kind::Odometry) {
        PlanarPose p;
        p.stamp_ns = ev.odom.stamp_ns;
        p.x = ev.odom.position[0];
        p.y = ev.odom.position[1];
        p.yaw = yawOf(ev.odom.orientation);
        odom.add(p);
      } else {
        if (Status s = binner.bin(ev.scan, binned); !s)
          return Status::badInput(bag_ + ": message " + std::to_string(ev.message_index) + ": " +
                                  s.message());
        projector_->project(binned, attitude, points);
        points.stamp_ns = ev.scan.stamp_ns;
        // Without odometry the travelled distance stays 0: d never becomes available (r still works).
        const double travelled = odom.empty() ? 0.0 : odom.distanceAt(ev.scan.stamp_ns);
        if (Status s = fn(points, travelled); !s) return s;
        progress.update(++scans);
      }
    }
    progress.finish();
    return Status::ok();
  }

  const SensorModel& sensor() const { return sensor_; }
  FeatureConfig& config() { return config_; }

 private:
  SensorModel sensor_;
  std::optional<ScanProjector> projector_;
  FeatureConfig config_;
  std::unique_ptr<SensorLogReader> reader_;
  std::string bag_;
};

/// @param required whether --bag is required by the parser (the parent command checks them
/// itself so that `features fit-gp` does not need them twice).
void addInputs(CLI::App& sub, FeatureInputs& in, bool required) {
  auto* bag = sub.add_option("--bag", in.bag,
                             "ROS 2 bag (sqlite3 or MCAP) with LaserScan, Odometry and optionally Imu");
  sub.add_option("--calib", in.calib, "CALIB.yaml from `tread calibrate` (mount and range bias)");
  sub.add_option("--robot", in.robot, "robot description YAML");
  sub.add_option("--sensor", in.sensor,
                 "sensor description YAML (default: the one sensor --robot lists, at the robot's mount)");
  if (required) bag->required();
  sub.add_option("--scan-topic", in.scan_topic, "LaserScan topic")->capture_default_str();
}

class FeaturesCommand : public Command {
 public:
  std::string name() const override { return "features"; }
  std::string description() const override {
    return "per-beam terrain features of every scan: d (rolling window), r (GPR ground residual), "
           "h (local step), c (single-scan score)";
  }
  void setup(CLI::App& sub) override {
    addInputs(sub, in_, false);
    sub.add_option("--config", in_.config, "features.yaml (default: built-in defaults)");
    sub.add_option("--out", out_, "features beam table (kind features)");
    sub.add_option("--csv", csv_, "also write the table as CSV");
    sub.add_flag("--exact", exact_, "use the exact GP reference instead of the fast path (slow)");
    sub.add_flag("--json", json_, "print a JSON summary on stdout");
    fit_ = sub.add_subcommand("fit-gp", "learn the GP hyperparameters by maximum marginal likelihood");
    addInputs(*fit_, fin_, true);
    fit_->add_option("--config", fin_.config, "features.yaml to start from (default: built-in defaults)");
    fit_->add_option("--out", fit_out_, "features.yaml to write (default: --config)");
    fit_->add_option("--max-scans", max_scans_, "scans used (spread over the bag)")->capture_default_str();
    fit_->add_option("--max-points", max_points_, "ground points per scan (subsampled)")
        ->capture_default_str();
    fit_->add_flag("--json", json_, "print the result as JSON");
  }

  int run(CLI::App& sub) override {
    if (fit_->parsed()) return runFit();
    if (in_.bag.empty() || out_.empty())
      return reportStatus(Status::badInput("features: --bag and --out are required (see --help)"));
    ScanPipeline pipe;
    if (Status s = pipe.open(in_); !s) return reportStatus(s);
    const SensorModel& sensor = pipe.sensor();
    FeatureExtractor fx(sensor.beamCount(), pipe.config());
    fx.configureFor(sensor);
    BeamTableHeader header;
    header.kind = "features";
    header.beam_count = sensor.beamCount();
    for (const char* n : {"d", "r", "residual", "height", "x", "y", "z", "step", "score"})
      header.columns.push_back({n, BeamColumnType::F32});
    for (const char* n : {"valid", "d_valid", "ground", "reason"})
      header.columns.push_back({n, BeamColumnType::U8});
    header.meta["bag"] = in_.bag;
    header.meta["sensor"] = sensor.id();
    header.meta["gp"] = exact_ ? "exact" : "fast";
    header.meta["reason_codes"] = "0 ok, 1 invalid_range, 2 no_ground, 3 window_cold";
    auto writer = BeamTableWriter::create(out_, header);
    if (!writer) return reportStatus(writer.status());
    BeamTableRecord rec;
    rec.columns.assign(header.columns.size(), std::vector<float>(static_cast<size_t>(sensor.beamCount())));
    BeamFeatures f;
    int64_t scans = 0, valid = 0, d_valid = 0, no_ground = 0;
    Status st = pipe.run([&](const BeamPoints& points, double travelled) {
      fx.process(points, travelled, f, exact_ ? GpMode::Exact : GpMode::Fast);
      rec.stamp_ns = points.stamp_ns;
      for (int i = 0; i < f.size(); ++i) {
        const auto b = static_cast<size_t>(i);
        rec.columns[0][b] = f.d[b];
        rec.columns[1][b] = f.r[b];
        rec.columns[2][b] = f.residual[b];
        rec.columns[3][b] = f.height[b];
        rec.columns[4][b] = f.point[b].x();
        rec.columns[5][b] = f.point[b].y();
        rec.columns[6][b] = f.point[b].z();
        rec.columns[7][b] = f.step[b];
        rec.columns[8][b] = f.score[b];
        rec.columns[9][b] = f.valid[b];
        rec.columns[10][b] = f.d_valid[b];
        rec.columns[11][b] = f.ground[b];
        rec.columns[12][b] = static_cast<float>(f.reason[b]);
        valid += f.valid[b];
        d_valid += f.d_valid[b];
        no_ground += f.reason[b] == FeatureReason::NoGround;
      }
      ++scans;
      return writer->append(rec);
    });
    if (!st) return reportStatus(st);
    if (Status s = writer->close(); !s) return reportStatus(s);
    if (!csv_.empty()) {
      auto table = readBeamTable(out_);
      if (!table) return reportStatus(table.status());
      if (Status s = writeBeamTableCsv(csv_, *table); !s) return reportStatus(s);
    }
    if (json_) {
      std::cout << "{\"scans\":" << scans << ",\"beams\":" << sensor.beamCount() << ",\"valid\":" << valid
                << ",\"d_valid\":" << d_valid << ",\"no_ground\":" << no_ground << ",\"out\":\"" << out_
                << "\"}\n";
    } else {
      std::cerr << "features: " << scans << " scans, " << valid << " beams with r, " << d_valid
                << " with d -> " << out_ << "\n";
    }
    return kExitOk;
  }

 private:
  int runFit() {
    ScanPipeline pipe;
    if (Status s = pipe.open(fin_); !s) return reportStatus(s);
    const std::string out = fit_out_.empty() ? fin_.config : fit_out_;
    if (out.empty()) return reportStatus(Status::badInput("features fit-gp: give --out or --config"));
    FeatureExtractor fx(pipe.sensor().beamCount(), pipe.config());
    fx.configureFor(pipe.sensor());
    std::vector<GpTrainingSet> sets;
    BeamFeatures f;
    int64_t k = 0;
    Status st = pipe.run([&](const BeamPoints& points, double) {
      // Every 10th scan, up to max_scans: consecutive scans of a slow robot repeat each other.
      if (k++ % 10 != 0 || static_cast<int>(sets.size()) >= max_scans_) return Status::ok();
      fx.compute(points, f);
      GpTrainingSet set;
      const int stride = std::max(1, f.ground_count / std::max(max_points_, 1));
      int g = 0;
      for (int i = 0; i < f.size(); ++i) {
        if (!f.ground[static_cast<size_t>(i)] || (g++ % stride) != 0) continue;
        set.xy.emplace_back(f.point[static_cast<size_t>(i)].x(), f.point[static_cast<size_t>(i)].y());
        set.z.push_back(f.point[static_cast<size_t>(i)].z());
      }
      if (set.xy.size() >= 10) sets.push_back(std::move(set));
      return Status::ok();
    });
    if (!st) return reportStatus(st);
    if (sets.empty())
      return reportStatus(Status::badInput(fin_.bag + ": no scan with ground points to fit the GP on"));
    const GpFitResult res = GpHyperparameterFit::fit(sets, pipe.config().gp.hyper);
    if (!res.converged) return reportStatus(Status::internal("features fit-gp: the optimiser failed"));
    FeatureConfig cfg = pipe.config();
    cfg.gp.hyper = res.hyper;
    if (Status s = saveFeatureConfig(out, cfg); !s) return reportStatus(s);
    if (json_) {
      std::cout << "{\"signal_sigma\":" << res.hyper.signal_sigma
                << ",\"length_scale\":" << res.hyper.length_scale
                << ",\"noise_sigma\":" << res.hyper.noise_sigma
                << ",\"log_likelihood\":" << res.log_likelihood << ",\"scans\":" << sets.size()
                << ",\"out\":\"" << out << "\"}\n";
    } else {
      std::cerr << "fit-gp: sf " << res.hyper.signal_sigma << " m, l " << res.hyper.length_scale << " m, sn "
                << res.hyper.noise_sigma << " m from " << sets.size() << " scans -> " << out << "\n";
    }
    return kExitOk;
  }

  FeatureInputs in_, fin_;
  std::string out_, csv_, fit_out_;
  bool exact_ = false, json_ = false;
  int max_scans_ = 20, max_points_ = 300;
  CLI::App* fit_ = nullptr;
};

const bool registered = registerCommand([] { return std::make_unique<FeaturesCommand>(); });

}  // namespace
}  // namespace tread::app
