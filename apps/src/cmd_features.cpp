// tread features: per-beam terrain features [d, r, h, c] of every scan of a bag (doc/features.md), and
// tread features fit-gp: learns the ground GP's hyperparameters from a bag by maximum marginal likelihood.
#include <iostream>

#include "Command.hpp"
#include "PipelineInputs.hpp"
#include "Progress.hpp"
#include "tread/features/FeatureConfigFile.hpp"
#include "tread/features/FeatureExtractor.hpp"
#include "tread/features/GpHyperparameterFit.hpp"
#include "tread/io/BeamTableFile.hpp"
#include "tread/io/FeaturesFile.hpp"
#include "tread/io/JsonWriter.hpp"
#include "tread/runtime/BagReplay.hpp"

namespace tread::app {
namespace {

/// Replays the bag of `in` through a pipeline, calling fn(result) for every scan; `stats` gets the pipeline's
/// totals (its fault counts) when the replay ends, also on an error.
template <typename Fn>
Status replayFeatures(const LoadedInputs& inputs, const PipelineInputs& in, const std::string& label, Fn fn,
                      PipelineStats& stats) {
  auto replay = openBagReplay(in.bag, in.topics());
  if (!replay) return replay.status();
  auto pipeline = makePipeline(inputs);
  Progress progress(label, (*replay)->scanCount());
  (*replay)->onProgress([&](int64_t done, int64_t) { progress.update(done); });
  Status s = (*replay)->run(*pipeline, [&](const ScanResult& r, const SensorLogEvent&) { return fn(r); });
  progress.finish();
  stats = pipeline->stats();
  return s;
}

/// One scan's features as a features-file record (doc/formats.md).
void toRecord(const ScanResult& r, FeatureScanRecord& rec) {
  const BeamFeatures& f = r.features;
  rec.stamp_ns = r.stamp_ns;
  rec.d = f.d;
  rec.r = f.r;
  rec.residual = f.residual;
  rec.height = f.height;
  rec.step = f.step;
  rec.score = f.score;
  rec.valid = f.valid;
  rec.d_valid = f.d_valid;
  rec.ground = f.ground;
  const auto n = static_cast<size_t>(f.size());
  rec.x.resize(n);
  rec.y.resize(n);
  rec.z.resize(n);
  rec.reason.resize(n);
  for (size_t b = 0; b < n; ++b) {
    rec.x[b] = f.point[b].x();
    rec.y[b] = f.point[b].y();
    rec.z[b] = f.point[b].z();
    rec.reason[b] = static_cast<uint8_t>(f.reason[b]);
  }
}

class FeaturesCommand : public Command {
 public:
  std::string name() const override { return "features"; }
  std::string description() const override {
    return "per-beam terrain features of every scan: d (rolling window), r (GPR ground residual), "
           "h (local step), c (single-scan score)";
  }
  void setup(CLI::App& sub) override {
    // Not ->required(): the fit-gp subcommand has options of its own, and CLI11 would require these there.
    InputOptions which;
    which.bag_alternatives = "fit-gp";
    in_.addOptions(sub, which);
    sub.add_option("--out", out_, "features beam table (kind features; required unless fit-gp)");
    sub.add_option("--csv", csv_, "also write the table as CSV");
    sub.add_flag("--exact", exact_, "use the exact GP reference instead of the fast path (slow)");
    sub.add_flag("--json", json_, "print a JSON summary on stdout");
    fit_ = sub.add_subcommand("fit-gp", "learn the GP hyperparameters by maximum marginal likelihood");
    InputOptions fit_which;
    fit_which.features_config = false;
    fin_.addOptions(*fit_, fit_which)->required();
    fit_->add_option("--config", fin_.features_config,
                     "features.yaml to start from (default: built-in defaults)");
    fit_->add_option("--out", fit_out_, "features.yaml to write (default: --config)");
    fit_->add_option("--max-scans", max_scans_, "scans used (spread over the bag)")
        ->check(CLI::Range(1, 1000000))
        ->capture_default_str();
    fit_->add_option("--max-points", max_points_, "ground points per scan (subsampled)")
        ->check(CLI::Range(1, 1000000))
        ->capture_default_str();
    fit_->add_flag("--json", json_, "print the result as JSON");
  }

  int run(CLI::App&) override {
    if (fit_->parsed()) return runFit();
    if (in_.bag.empty() || out_.empty())
      return reportStatus(Status::badInput("features: --bag and --out are required (see --help)"));
    // Every input and both outputs, before anything is opened or written (io/OutputPath.hpp).
    PathCheck paths;
    in_.addTo(paths);
    paths.output("--out", out_).output("--csv", csv_);
    if (Status s = paths.check(); !s) return reportStatus(s);
    auto inputs = loadInputs(in_, "features", false);
    if (!inputs) return reportStatus(inputs.status());
    if (Status s = checkRobotFiles(paths, in_, *inputs); !s) return reportStatus(s);
    if (!inputs->robot && inputs->config.features.step.wheel_radius)  // no robot resolved the window
      std::cerr << "warning: features: step.radius is wheel_radius but no --robot is given: the step window "
                << "is " << inputs->config.features.step.radius << " m\n";
    inputs->config.gp_mode = exact_ ? GpMode::Exact : GpMode::Fast;
    const SensorModel& sensor = inputs->sensor;
    const std::map<std::string, std::string> meta = {
        {"bag", in_.bag},
        {"sensor", sensor.id()},
        {"gp", exact_ ? "exact" : "fast"},
        {"reason_codes", "0 ok, 1 invalid_range, 2 no_ground, 3 window_cold"}};
    auto writer = FeaturesFileWriter::create(out_, sensor.beamCount(), meta);
    if (!writer) return reportStatus(writer.status());
    FeatureScanRecord rec;
    int64_t scans = 0, valid = 0, d_valid = 0, no_ground = 0;
    PipelineStats stats;
    Status st = replayFeatures(
        *inputs, in_, "features",
        [&](const ScanResult& r) {
          toRecord(r, rec);
          for (int i = 0; i < r.features.size(); ++i) {
            const auto b = static_cast<size_t>(i);
            valid += r.features.valid[b];
            d_valid += r.features.d_valid[b];
            no_ground += r.features.reason[b] == FeatureReason::NoGround;
          }
          ++scans;
          return writer->append(rec);
        },
        stats);
    if (!st) return reportStatus(st);
    if (Status s = writer->close(); !s) return reportStatus(s);
    if (!csv_.empty()) {
      auto table = readBeamTable(out_);
      if (!table) return reportStatus(table.status());
      if (Status s = writeBeamTableCsv(csv_, *table); !s) return reportStatus(s);
    }
    if (json_) {
      JsonWriter j;
      j.beginObject()
          .field("scans", scans)
          .field("beams", sensor.beamCount())
          .field("valid", valid)
          .field("d_valid", d_valid)
          .field("no_ground", no_ground)
          .field("out", out_);
      writePipelineFaults(j, stats);
      j.endObject();
      std::cout << j.str() << "\n";
    } else {
      std::cout << "features: " << scans << " scans, " << valid << " beams with r, " << d_valid
                << " with d -> " << out_ << "\n";
      std::cout << pipelineFaultsText(stats);
    }
    return kExitOk;
  }

 private:
  int runFit() {
    const std::string out = fit_out_.empty() ? fin_.features_config : fit_out_;
    if (out.empty()) return reportStatus(Status::badInput("features fit-gp: give --out or --config"));
    // --config may be rewritten in place (the documented default of --out); every other input may not.
    PathCheck config_kind;
    config_kind.input("--config", fin_.features_config);
    if (Status s = config_kind.check(); !s) return reportStatus(s);
    PathCheck paths;
    fin_.addTo(paths, "");
    paths.output("--out", out);
    if (Status s = paths.check(); !s) return reportStatus(s);
    auto inputs = loadInputs(fin_, "features fit-gp", false);
    if (!inputs) return reportStatus(inputs.status());
    // The robot's files are inputs too: its features file is rewritten only when named with --config.
    if (Status s = checkRobotFiles(paths, fin_, *inputs); !s) return reportStatus(s);
    std::vector<GpTrainingSet> sets;
    int64_t k = 0;
    PipelineStats stats;
    // With gp.beam_noise the features add each beam's height noise to sn^2, so the fit does too: sn is then
    // learned as the rest (the surface's roughness), not as the beams' noise counted a second time.
    const bool beam_noise = inputs->config.features.gp.beam_noise;
    const double range_sigma = inputs->sensor.rangeNoiseSigma();
    Status st = replayFeatures(
        *inputs, fin_, "fit-gp",
        [&](const ScanResult& r) {
          // Every 10th scan, up to max_scans: consecutive scans of a slow robot repeat each other.
          if (k++ % 10 != 0 || static_cast<int>(sets.size()) >= max_scans_) return Status::ok();
          const BeamFeatures& f = r.features;
          GpTrainingSet set;
          const int stride = std::max(1, f.ground_count / std::max(max_points_, 1));
          int g = 0;
          for (int i = 0; i < f.size(); ++i) {
            if (!f.ground[static_cast<size_t>(i)] || (g++ % stride) != 0) continue;
            set.xy.emplace_back(f.point[static_cast<size_t>(i)].x(), f.point[static_cast<size_t>(i)].y());
            set.z.push_back(f.point[static_cast<size_t>(i)].z());
            if (beam_noise)
              set.extra_variance.push_back(
                  beamHeightVariance(range_sigma, r.vertical_component[static_cast<size_t>(i)]));
          }
          if (set.xy.size() >= 10) sets.push_back(std::move(set));
          return Status::ok();
        },
        stats);
    if (!st) return reportStatus(st);
    if (sets.empty())
      return reportStatus(Status::badInput(
          fin_.bag + ": no scan with 10 ground points to fit the GP on" +
          (max_points_ < 10
               ? " (--max-points " + std::to_string(max_points_) + " keeps fewer per scan)"
               : std::string(" (is the mount right? a scan line that meets no floor has none)"))));
    const FeatureConfig& start = inputs->config.features;
    const GpFitResult res = GpHyperparameterFit::fit(sets, start.gp.hyper);
    // The data decide whether the likelihood has an optimum: a failure is the input's (too few or degenerate
    // ground points, a mount that puts them all on one line), not the program's.
    if (!res.converged) {
      size_t points = 0;
      for (const GpTrainingSet& set : sets) points += set.xy.size();
      return reportStatus(Status::badInput(
          fin_.bag + ": the GP hyperparameter fit found no optimum on the ground points of " +
          std::to_string(sets.size()) + " scans (" + std::to_string(points) +
          " points): check the sensor's mount, or give a drive with more floor in view"));
    }
    // Written back as the file said it: `step.radius: wheel_radius` stays the word, not this robot's number.
    FeatureConfig cfg = inputs->features_as_written;
    cfg.gp.hyper = res.hyper;
    if (Status s = saveFeatureConfig(out, cfg); !s) return reportStatus(s);
    if (json_) {
      JsonWriter j;
      j.beginObject()
          .field("signal_sigma", res.hyper.signal_sigma)
          .field("length_scale", res.hyper.length_scale)
          .field("noise_sigma", res.hyper.noise_sigma)
          .field("log_likelihood", res.log_likelihood)
          .field("scans", sets.size())
          .field("out", out);
      writePipelineFaults(j, stats);
      j.endObject();
      std::cout << j.str() << "\n";
    } else {
      std::cout << "fit-gp: sf " << res.hyper.signal_sigma << " m, l " << res.hyper.length_scale << " m, sn "
                << res.hyper.noise_sigma << " m from " << sets.size() << " scans -> " << out << "\n";
      std::cout << pipelineFaultsText(stats);
    }
    return kExitOk;
  }

  PipelineInputs in_, fin_;
  std::string out_, csv_, fit_out_;
  bool exact_ = false, json_ = false;
  int max_scans_ = 20, max_points_ = 300;
  CLI::App* fit_ = nullptr;
};

const bool features_registered = registerCommand([] { return std::make_unique<FeaturesCommand>(); });

}  // namespace
}  // namespace tread::app
