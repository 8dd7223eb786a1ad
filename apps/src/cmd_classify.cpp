// tread classify: per-beam traversable / obstacle predictions from a bag or a labelled dataset
// (doc/baseline.md, doc/eval.md for the predictions file). Methods: baseline (the conventional cascade); svdd
// comes with the SVDD issue. Every scan goes through the shared ScanPipeline (doc/pipeline.md).
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>

#include "Command.hpp"
#include "PipelineInputs.hpp"
#include "Progress.hpp"
#include "tread/baseline/CascadeConfigFile.hpp"
#include "tread/core/NumberText.hpp"
#include "tread/features/FeatureConfigFile.hpp"
#include "tread/io/CalibrationFile.hpp"
#include "tread/io/JsonWriter.hpp"
#include "tread/io/PredictionsFile.hpp"
#include "tread/runtime/BagReplay.hpp"
#include "tread/runtime/BaselineBeamClassifier.hpp"
#include "tread/runtime/DatasetReplay.hpp"
#include "tread/runtime/MaterialMap.hpp"
#include "tread/runtime/SvddBeamClassifier.hpp"

namespace tread::app {
namespace {

/// Appends one scan's decisions to the predictions (stamps are unique: the pipeline rejects repeats), with
/// each beam's height noise sigma_h,i = noise_sigma |d_z,i| for `tread eval`'s sigma bins.
void addScan(Predictions& pred, const ScanResult& r, const BeamDecisions& d, double noise_sigma) {
  PredictionScan ps;
  ps.stamp_ns = r.stamp_ns;
  ps.label = d.label;
  ps.score = d.score;
  ps.sigma_h.resize(d.label.size(), std::numeric_limits<float>::quiet_NaN());
  for (size_t b = 0; b < ps.sigma_h.size() && b < r.vertical_component.size(); ++b)
    ps.sigma_h[b] = static_cast<float>(noise_sigma * r.vertical_component[b]);
  pred.by_stamp[r.stamp_ns] = static_cast<int>(pred.scans.size());
  pred.scans.push_back(std::move(ps));
}

/// The range noise behind sigma_h: the calibrated estimate when there is one, else the sensor's datasheet.
double heightNoiseRangeSigma(const LoadedInputs& inputs) {
  if (inputs.calibration && inputs.calibration->noise_sigma > 0.0) return inputs.calibration->noise_sigma;
  return inputs.sensor.rangeNoiseSigma();
}

class ClassifyCommand : public Command {
 public:
  std::string name() const override { return "classify"; }
  std::string description() const override {
    return "Classify every beam of a bag (or of a CASIA / SemanticKITTI folder) as traversable, obstacle or "
           "unknown";
  }

  void setup(CLI::App& sub) override {
    sub.add_option(
           "--method", method_,
           "Classifier: svdd (the stored boundaries, doc/svdd.md) or baseline (the conventional cascade "
           "of height filters)")
        ->required();
    sub.add_option("--store", store_, "svdd: boundary store folder");
    sub.add_option("--terrain", terrain_, "svdd: one terrain for the whole run");
    sub.add_option("--material-map", material_map_, "svdd: material polygons in the odometry frame");
    sub.add_option(
        "--model", model_,
        "svdd: which model decides: auto (moving where d is available, else single_scan), moving or "
        "single_scan (that model alone; beams it cannot decide are unknown)");
    sub.add_option("--features-config", in_.features_config,
                   "svdd: features.yaml the boundaries were trained with (default: the built-in values)");
    in_.addOptions(sub, InputOptions{true, false, true});
    sub.add_option("--casia", casia_, "Input CASIA frames folder (rings 0-6 as scan lines) instead of a bag");
    sub.add_option("--semantickitti", kitti_,
                   "Input SemanticKITTI folder (velodyne/, times.txt) instead of a bag");
    sub.add_option("--config", config_,
                   "Baseline parameters YAML (default: the built-in values of "
                   "baseline/config/baseline.yaml)");
    sub.add_option("--k", k_, "Override the noise multiplier k of the configuration (for tuning sweeps)");
    sub.add_option("--out", out_, "Output predictions file (doc/eval.md)")->required();
    sub.add_flag("--json", json_, "Print a JSON summary on stdout");
  }

  int run(CLI::App&) override {
    if (method_ != "baseline" && method_ != "svdd")
      return reportStatus(
          Status::badInput("--method: unknown method '" + method_ + "' (known: svdd, baseline)"));
    auto model = parseSvddModelChoice(model_);
    if (!model) return reportStatus(model.status());
    if (method_ != "svdd" && model_ != "auto")
      return reportStatus(Status::badInput("--model applies to --method svdd only"));
    if (method_ == "svdd" && (store_.empty() || terrain_.empty() == material_map_.empty()))
      return reportStatus(
          Status::badInput("--method svdd needs --store and one of --terrain or --material-map"));
    const int inputs = !in_.bag.empty() + !casia_.empty() + !kitti_.empty();
    if (inputs != 1)
      return reportStatus(Status::badInput("give exactly one input: --bag, --casia or --semantickitti"));
    if (!in_.calib.empty() && in_.bag.empty())
      return reportStatus(Status::badInput("--calib applies to --bag input only"));
    // Every input and the output, before anything is opened or written (io/OutputPath.hpp).
    PathCheck paths;
    in_.addTo(paths, "--features-config");
    paths.input("--casia", casia_, InputKind::Folder)
        .input("--semantickitti", kitti_, InputKind::Folder)
        .input("--config", config_)
        .input("--store", store_, InputKind::Folder)
        .input("--material-map", material_map_)
        .output("--out", out_);
    if (Status s = paths.check(); !s) return reportStatus(s);
    CascadeParams params;
    if (!config_.empty()) {
      auto c = loadCascadeConfig(config_);
      if (!c) return reportStatus(c.status());
      params = *c;
    }
    if (k_) {
      if (!(*k_ >= 0.0)) return reportStatus(Status::badInput("--k: must be >= 0"));
      params.k = *k_;
    }
    auto loaded = loadInputs(in_, "classify", true);
    if (!loaded) return reportStatus(loaded.status());
    if (in_.sensor.empty()) {
      // The sensor file the robot names is an input too.
      paths.impliedInput("sensor file of --robot", robotSensorFile(in_.robot, *loaded->robot));
      if (Status s = paths.check(); !s) return reportStatus(s);
    }
    std::unique_ptr<BeamClassifier> classifier;
    Predictions pred;
    if (method_ == "svdd") {
      auto svdd = makeSvddClassifier(*loaded, *model);
      if (!svdd) return reportStatus(svdd.status());
      classifier = std::move(*svdd);
      pred.meta["store"] = store_;
      pred.meta["model"] = model_;
      pred.meta[terrain_.empty() ? "material_map" : "terrain"] = terrain_.empty() ? material_map_ : terrain_;
    } else {
      loaded->config.compute_features = false;  // the baseline reads heights only
      classifier =
          std::make_unique<BaselineBeamClassifier>(*loaded->robot, params, loaded->sensor.rangeNoiseSigma());
    }
    pred.meta["method"] = method_;
    pred.meta["robot"] = in_.robot;
    pred.meta["k"] = messageText(params.k);
    if (!config_.empty()) pred.meta["config"] = config_;
    if (!in_.sensor.empty()) pred.meta["sensor"] = in_.sensor;
    Status s = !in_.bag.empty() ? classifyBag(*loaded, *classifier, pred)
                                : classifyDataset(*loaded, *classifier, pred);
    if (!s.isOk()) return reportStatus(s);
    if (Status w = writePredictions(out_, pred); !w.isOk()) return reportStatus(w);
    int64_t obstacles = 0, unknown = 0, beams = 0;
    for (const auto& sc : pred.scans)
      for (uint8_t l : sc.label) {
        ++beams;
        obstacles += l == labelCode(PredictedLabel::Obstacle);
        unknown += l == labelCode(PredictedLabel::Unknown);
      }
    if (json_) {
      JsonWriter j;
      j.beginObject()
          .field("out", out_)
          .field("method", method_)
          .field("k", params.k)
          .field("scans", pred.scans.size())
          .field("beams", beams)
          .field("obstacle", obstacles)
          .field("unknown", unknown)
          .endObject();
      std::cout << j.str() << "\n";
    } else {
      std::cout << "classify: " << pred.scans.size() << " scans, " << beams << " beams: " << obstacles
                << " obstacle, " << unknown << " unknown -> " << out_ << "\n";
    }
    return kExitOk;
  }

 private:
  /// The boundaries of the run's terrain(s), validated against this run's sensor, features and calibration.
  Expected<std::unique_ptr<BeamClassifier>> makeSvddClassifier(const LoadedInputs& inputs,
                                                               SvddModelChoice model) {
    auto store = BoundaryStore::open(store_, false);
    if (!store) return store.status();
    std::vector<std::string> materials{terrain_};
    MaterialSource lookup;
    if (!material_map_.empty()) {
      auto map = MaterialMap::load(material_map_);
      if (!map) return map.status();
      materials = map->names();
      lookup = map->source();
    }
    BoundaryExpectations expect;
    expect.beam_count = inputs.sensor.beamCount();
    expect.angle_min = inputs.sensor.angleMin();
    expect.angle_increment = inputs.sensor.angleIncrement();
    expect.feature_config_hash = featureConfigHash(inputs.config.features);
    expect.calibration_hash = inputs.calibration ? calibrationHash(*inputs.calibration) : "";
    expect.warn = [](const std::string& w) { std::cerr << "warning: " << w << "\n"; };
    std::vector<Boundary> boundaries;
    for (const std::string& material : materials) {
      const BoundaryKey key{inputs.robot->name, inputs.sensor.id(), material};
      auto dir = store->currentDir(key);
      // Never borrow another material's boundary silently (the SVDD paper's Fig. 11 failure).
      if (!dir) return Status::badInput(dir.status().message() + " (needed for terrain '" + material + "')");
      auto b = Boundary::load(*dir, key, expect);
      if (!b) return b.status();
      boundaries.push_back(std::move(*b));
    }
    return std::unique_ptr<BeamClassifier>(
        std::make_unique<SvddBeamClassifier>(std::move(boundaries), lookup, model));
  }

  Status classifyBag(const LoadedInputs& inputs, BeamClassifier& classifier, Predictions& pred) {
    auto replay = BagReplay::open(in_.bag, in_.topics());
    if (!replay) return replay.status();
    auto pipeline = makePipeline(inputs);
    if (!in_.calib.empty()) pred.meta["calib"] = in_.calib;
    pred.beam_count = inputs.sensor.beamCount();
    pred.has_sigma_h = true;
    pred.meta["input"] = in_.bag;
    Progress progress("classify", (*replay)->scanCount());
    (*replay)->onProgress([&](int64_t done, int64_t) { progress.update(done); });
    BeamDecisions d;
    Status s = (*replay)->run(*pipeline, [&](const ScanResult& r, const SensorLogEvent&) {
      classifier.classify(r, d);
      addScan(pred, r, d, heightNoiseRangeSigma(inputs));
      return Status::ok();
    });
    progress.finish();
    return s;
  }

  Status classifyDataset(const LoadedInputs& inputs, BeamClassifier& classifier, Predictions& pred) {
    const bool casia = !casia_.empty();
    const std::string dir = casia ? casia_ : kitti_;
    // Dataset points are in the sensor frame; the sensor description's mount puts them on the road.
    auto replay =
        DatasetReplay::open(dir, casia ? "casia" : "semantickitti", inputs.sensor.mount(), inputs.config);
    if (!replay) return replay.status();
    pred.beam_count = (*replay)->sensor().beamCount();
    pred.has_sigma_h = true;
    pred.meta["input"] = dir;
    Progress progress("classify", static_cast<int64_t>((*replay)->dataset().frames().size()));
    (*replay)->onProgress([&](int64_t done, int64_t) { progress.update(done); });
    BeamDecisions d;
    Status s = (*replay)->run(
        [&](const ScanResult& r, const DatasetScanLine&) {
          classifier.classify(r, d);
          addScan(pred, r, d, heightNoiseRangeSigma(inputs));
          return Status::ok();
        },
        false);
    progress.finish();
    return s;
  }

  PipelineInputs in_;
  std::string model_ = "auto";
  std::string method_, casia_, kitti_, config_, out_, store_, terrain_, material_map_;
  std::optional<double> k_;
  bool json_ = false;
};

const bool registered = registerCommand([] { return std::make_unique<ClassifyCommand>(); });

}  // namespace
}  // namespace tread::app
