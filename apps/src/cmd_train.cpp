// tread train: footprint samples -> a robot / sensor / terrain boundary (two libsvm models) in the boundary
// store (doc/svdd.md).
#include <filesystem>
#include <iostream>

#include "BoundaryInputs.hpp"
#include "Command.hpp"
#include "HeldStderr.hpp"
#include "OptionChecks.hpp"
#include "tread/core/JoinedText.hpp"
#include "tread/io/JsonWriter.hpp"
#include "tread/io/OutputPath.hpp"
#include "tread/io/SamplesFile.hpp"
#include "tread/svdd/BoundaryTrainer.hpp"

namespace tread::app {
namespace {

Expected<SampleSet> readAllSamples(const std::vector<std::string>& files) {
  std::vector<SampleSet> sets;
  for (const std::string& f : files) {
    auto s = readSamplesFile(f);
    if (!s) return s.status();
    sets.push_back(std::move(*s));
  }
  return mergeSampleSets(std::move(sets), files);
}

/// The samples must come from this robot and this sensor's beam table.
void printSummary(const TrainedBoundary& t, const std::string& dir) {
  const BoundaryManifest& m = t.manifest;
  std::cout << t.cv_report;
  for (BoundaryKind kind : kBoundaryKinds) {
    const BoundaryModelEntry& e = m.entry(kind);
    std::cout << boundaryKindName(kind) << ": ";
    if (!e.present) {
      std::cout << "not trained (" << e.absent_reason << ")\n";
      continue;
    }
    std::cout << "gamma " << e.gamma << ", nu " << e.nu << ", R^2 " << e.radius_squared << ", "
              << e.support_vectors << " support vectors, " << e.samples_used << " of " << e.samples_available
              << " samples" << (e.criterion_met ? "" : " (acceptance criterion NOT met)") << "\n";
    for (const std::string& w : e.warnings)
      std::cerr << "warning: " << boundaryKindName(kind) << ": " << w << "\n";
  }
  std::cout << "boundary " << m.key.str() << " written to " << dir << "\n";
}

std::string summaryJson(const TrainedBoundary& t, const std::string& dir) {
  const BoundaryManifest& m = t.manifest;
  JsonWriter j;
  j.beginObject().field("robot", m.key.robot).field("sensor", m.key.sensor).field("terrain", m.key.terrain);
  j.field("version_dir", dir).field("samples", m.samples_total).field("samples_with_d", m.samples_with_d);
  for (BoundaryKind kind : kBoundaryKinds) {
    j.key(boundaryKindName(kind));
    boundaryModelJson(j, m.entry(kind), true);  // the CV table as printed on stdout
  }
  j.endObject();
  return j.str();
}

class TrainCommand : public Command {
 public:
  std::string name() const override { return "train"; }
  std::string description() const override {
    return "Train the SVDD boundary of a robot, sensor and terrain from footprint samples into a boundary "
           "store";
  }
  void setup(CLI::App& sub) override {
    sub.add_option("--samples", samples_, "samples files of `tread collect` (several drives merge)")
        ->required()
        ->expected(1, -1);
    rs_.addOptions(sub);
    sub.add_option("--terrain", terrain_, "terrain material to train (the samples' material name)")
        ->required();
    sub.add_option("--store", store_, "boundary store folder (created if absent)")->required();
    sub.add_option("--features", moving_,
                   "moving model's features, comma separated (default: training config)")
        ->delimiter(',');
    sub.add_option("--single-scan-features", single_, "single_scan model's features (no d), comma separated")
        ->delimiter(',');
    sub.add_option("--config", config_,
                   "training parameters YAML (default: the one the robot names for its sensor, else "
                   "svdd/config/training.yaml values)");
    sub.add_option("--subsample", subsample_, "samples per model after seeded subsampling");
    sub.add_option("--seed", seed_, "seed of the subsampling, the folds' volume points")->check(unsigned64());
    sub.add_flag("--json", json_, "print a JSON summary on stdout");
  }
  int run(CLI::App&) override {
    // The inputs before anything is opened; the store is checked by BoundaryStore::open (io/OutputPath.hpp).
    PathCheck paths;
    for (const std::string& f : samples_) paths.input("--samples", f);
    paths.input("--robot", rs_.robot).input("--sensor", rs_.sensor).input("--config", config_);
    if (Status s = paths.check(); !s) return reportStatus(s);
    // One file given twice would weigh its drive twice in the subsample.
    for (size_t i = 0; i < samples_.size(); ++i)
      for (size_t k = 0; k < i; ++k)
        if (std::error_code ec; std::filesystem::equivalent(samples_[i], samples_[k], ec))
          return reportStatus(
              Status::badInput(samples_[i] + ": given twice to --samples (as " + samples_[k] + ")"));
    auto rs = loadRobotSensorOptions(rs_);
    if (!rs) return reportStatus(rs.status());
    auto key = boundaryKeyOf(*rs, terrain_);
    if (!key) return reportStatus(key.status());
    // The robot's training file for its sensor is the default (doc/descriptions.md), as its features file
    // is for the pipeline; with --sensor the sensor is another one, whose training the robot does not name.
    const std::string config_file = !config_.empty() ? config_
                                    : rs_.sensor.empty()
                                        ? std::filesystem::path(rs->training_file).lexically_normal().string()
                                        : std::string();
    const bool robots_file = config_.empty() && !config_file.empty();
    auto cfg = config_file.empty() ? Expected<BoundaryTrainingConfig>(BoundaryTrainingConfig{})
                                   : loadBoundaryTrainingConfig(config_file);
    if (!cfg && robots_file)
      return reportStatus(cfg.status().withContext("training file named by --robot " + rs_.robot));
    if (!cfg) return reportStatus(cfg.status());
    if (robots_file)
      std::cerr << "train: training parameters from " << config_file << " (the robot's for sensor '"
                << rs->sensor.id() << "')\n";
    if (!moving_.empty()) cfg->moving_features = moving_;
    if (!single_.empty()) cfg->single_scan_features = single_;
    // A config file's list was checked as it loaded; the flag's is checked here, before any sample is read.
    if (!single_.empty())
      if (Status s = checkSingleScanFeatures(*cfg); !s)
        return reportStatus(Status::badInput("--single-scan-features: " + s.message()));
    if (subsample_) cfg->subsample = *subsample_;
    // Checked before the samples are read, once the subsample (--subsample or the config) and the config's
    // min_samples are both known; the message says where the subsample came from.
    if (Status s = checkSubsampleReachesMinimum(*cfg); !s) {
      const std::string source = subsample_            ? "--"
                                 : config_file.empty() ? "the training defaults: "
                                                       : config_file + ": ";
      return reportStatus(Status(s.code(), source + s.message()));
    }
    if (seed_) cfg->selection.seed = *seed_;
    // A store path that is a file is refused now; the store itself is created only when there is a boundary
    // to publish, so a failed run leaves no empty store behind.
    if (auto existing = BoundaryStore::open(store_, false);
        !existing && existing.status().code() != StatusCode::NotFound)
      return reportStatus(existing.status());
    auto samples = readAllSamples(samples_);
    if (!samples) return reportStatus(samples.status());
    if (Status s = checkSamplesMatch(samples->header, *key, rs->sensor, samples_.front()); !s)
      return reportStatus(s);
    // The inputs are read and agree: the training is the work, and what was said so far is shown now.
    releaseHeldStderr();
    auto trained = trainBoundary(*samples, samples_, *key, *cfg);
    // The trainer speaks of samples and terrains: say which files they came from.
    if (!trained)
      return reportStatus(Status(trained.status().code(), samplesName() + ": " + trained.status().message()));
    auto store = BoundaryStore::open(store_, true);
    if (!store) return reportStatus(store.status());
    auto dir = store->publish(
        *key, [&](const std::string& staging) { return writeTrainedBoundary(*trained, staging); });
    if (!dir) return reportStatus(dir.status());
    if (json_) {
      std::cout << summaryJson(*trained, *dir) << "\n";
      for (BoundaryKind kind : kBoundaryKinds)
        for (const std::string& w : trained->manifest.entry(kind).warnings)
          std::cerr << "warning: " << boundaryKindName(kind) << ": " << w << "\n";
    } else {
      printSummary(*trained, *dir);
    }
    return kExitOk;
  }

 private:
  /// The samples file, or the list of them, for messages.
  std::string samplesName() const { return joinedText(samples_); }

  std::vector<std::string> samples_;
  RobotSensorOptions rs_;
  std::string terrain_, store_, config_;
  std::vector<std::string> moving_, single_;
  std::optional<int64_t> subsample_;
  std::optional<uint64_t> seed_;
  bool json_ = false;
};

const bool train_registered = registerCommand([] { return std::make_unique<TrainCommand>(); });

}  // namespace
}  // namespace tread::app
