// tread collect: self-supervised training samples of "traversable" (doc/collect.md). From a bag: the beams
// the robot's footprint later drives over (FootprintCollector); from a CASIA folder, whose car stands still:
// the beams inside a fixed corridor ahead of it (CorridorCollector). Features come from the shared
// ScanPipeline, the same path as `tread features` and the runtime.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <set>

#include "Command.hpp"
#include "PipelineInputs.hpp"
#include "Progress.hpp"
#include "tread/core/NumberText.hpp"
#include "tread/features/FeatureConfigFile.hpp"
#include "tread/io/CalibrationFile.hpp"
#include "tread/io/DescriptionYaml.hpp"
#include "tread/io/JsonWriter.hpp"
#include "tread/io/OutputPath.hpp"
#include "tread/io/SamplesFile.hpp"
#include "tread/runtime/BagReplay.hpp"
#include "tread/runtime/CorridorCollector.hpp"
#include "tread/runtime/DatasetReplay.hpp"
#include "tread/runtime/FootprintCollector.hpp"
#include "tread/runtime/MaterialMap.hpp"
#include "tread/svdd/BoundaryStore.hpp"

namespace tread::app {
namespace {

namespace fs = std::filesystem;

// A robot that moved less than this never drove over anything it saw: nothing to collect, exit 2.
constexpr double kMinDistance = 0.05;  // [m]
// Below these a drive is too short or too uniform to train a boundary from: a warning, not an error.
constexpr int64_t kWarnSamplesWithD = 1000;  // the SVDD needs some hundreds of support candidates with d
constexpr double kWarnDistance = 10.0;       // [m]: a few footprint lengths covers one patch of ground
constexpr int64_t kWarnScans = 50;           // distinct scans contributing: fewer is a handful of views
constexpr float kWarnSpread = 1e-6f;         // a feature whose samples all have the same value

/// What a collection gave, for the summary.
struct CollectSummary {
  int64_t scans = 0, beams_hit = 0, samples = 0, samples_with_d = 0, scans_contributing = 0;
  int64_t dropped_no_material = 0;
  double distance = 0.0;
  bool has_distance = true;  ///< false for a dataset (the vehicle stands still)
  PipelineStats pipeline;    ///< bag runs: the faults the pipeline counted
};

/// Distinct (source, stamp) pairs among the samples (they are sorted by source, then stamp).
int64_t distinctScans(const std::vector<Sample>& samples) {
  int64_t n = 0;
  for (size_t i = 0; i < samples.size(); ++i)
    n += i == 0 || samples[i].stamp_ns != samples[i - 1].stamp_ns ||
         samples[i].source != samples[i - 1].source;
  return n;
}

/// Names of the features whose samples all hold the same value (d over the samples with d only).
std::vector<std::string> flatFeatures(const std::vector<Sample>& samples) {
  std::vector<std::string> flat;
  for (size_t f = 0; f < kSampleFeatureNames.size(); ++f) {
    float lo = INFINITY, hi = -INFINITY;
    for (const Sample& s : samples) {
      if (f == 0 && !s.d_valid) continue;
      lo = std::min(lo, s.features[f]);
      hi = std::max(hi, s.features[f]);
    }
    if (lo <= hi && hi - lo < kWarnSpread) flat.emplace_back(kSampleFeatureNames[f]);
  }
  return flat;
}

/// The warnings of a drive too short or too uniform to train from (doc/collect.md, "Warnings").
void warnIfThin(const CollectSummary& s, const std::vector<Sample>& samples, const std::string& input) {
  if (s.has_distance && s.samples_with_d < kWarnSamplesWithD)
    std::cerr << "warning: " << input << ": only " << s.samples_with_d << " samples with d (fewer than "
              << kWarnSamplesWithD << "): too few to train from; drive longer\n";
  if (s.has_distance && s.distance < kWarnDistance)
    std::cerr << "warning: " << input << ": drove only " << s.distance << " m (less than " << kWarnDistance
              << " m): the samples cover little ground\n";
  if (s.scans_contributing < kWarnScans)
    std::cerr << "warning: " << input << ": only " << s.scans_contributing
              << " scans contribute samples (fewer than " << kWarnScans << "): too uniform to train from\n";
  for (const auto& f : flatFeatures(samples))
    std::cerr << "warning: " << input << ": feature " << f
              << " has zero spread over the samples: the boundary cannot learn its scale\n";
}

class CollectCommand : public Command {
 public:
  std::string name() const override { return "collect"; }
  std::string description() const override {
    return "Collect training samples of traversable terrain: the beams the robot's footprint later drives "
           "over (or, for a CASIA folder, the beams in a fixed corridor ahead)";
  }

  void setup(CLI::App& sub) override {
    InputOptions which;
    which.robot_required = true;
    which.bag_alternatives = "--casia";
    in_.addOptions(sub, which);
    sub.add_option("--casia", casia_, "CASIA frames folder (rings as scan lines) instead of a bag");
    sub.add_option("--corridor", corridor_,
                   "corridor YAML (data/casia/corridor.yaml; required with --casia)");
    sub.add_option(
        "--terrain", terrain_,
        "material name of every sample (one terrain per drive; this or --material-map is required)");
    sub.add_option("--material-map", material_map_,
                   "material polygons in the odometry frame (doc/collect.md), instead of --terrain");
    sub.add_option("--margin", margin_, "footprint shrink [m]")->capture_default_str();
    sub.add_option("--horizon", horizon_, "travel within which a beam must be driven over [m]")
        ->capture_default_str();
    sub.add_option("--out", out_, "samples file to write (doc/collect.md)")->required();
    sub.add_flag("--json", json_, "print a JSON summary on stdout");
  }

  int run(CLI::App&) override {
    if (Status s = checkOptions(); !s) return reportStatus(s);
    // Every input and the output, before anything is opened or written (io/OutputPath.hpp).
    PathCheck paths;
    in_.addTo(paths);
    paths.input("--material-map", material_map_)
        .input("--corridor", corridor_)
        .input("--casia", casia_, InputKind::Folder)
        .output("--out", out_);
    if (Status s = paths.check(); !s) return reportStatus(s);
    auto loaded = loadInputs(in_, "collect", true);
    if (!loaded) return reportStatus(loaded.status());
    if (Status s = checkRobotFiles(paths, in_, *loaded); !s) return reportStatus(s);
    // The samples train a boundary keyed by these names: said now, not after the drive is read.
    if (Status s = checkBoundaryKeyPart(loaded->robot->name, "robot"); !s)
      return reportStatus(s.withContext(in_.robot + ": name"));
    if (Status s = checkBoundaryKeyPart(loaded->sensor.id(), "sensor"); !s)
      return reportStatus(s.withContext(
          (in_.sensor.empty() ? robotSensorFile(in_.robot, *loaded->robot) : in_.sensor) + ": id"));
    SampleSet set;
    set.header = baseHeader(*loaded);
    CollectSummary sum;
    Status st = in_.bag.empty() ? collectDataset(*loaded, set, sum) : collectBag(*loaded, set, sum);
    if (!st) return reportStatus(st);
    const std::string input = in_.bag.empty() ? casia_ : in_.bag;
    warnIfThin(sum, set.samples, input);
    if (Status s = writeSamplesFile(out_, set); !s) return reportStatus(s);
    print(sum, set);
    return kExitOk;
  }

 private:
  Status checkOptions() const {
    if (in_.bag.empty() == casia_.empty())
      return Status::badInput("collect: give exactly one of --bag, --casia");
    if (terrain_.empty() == material_map_.empty())
      return Status::badInput("collect: give exactly one of --terrain NAME, --material-map MAP.yaml");
    if (!casia_.empty() && corridor_.empty())
      return Status::badInput("collect: --casia needs --corridor CORRIDOR.yaml (data/casia/corridor.yaml)");
    if (!casia_.empty() && !material_map_.empty())
      return Status::badInput("collect: --material-map needs odometry: use --terrain with --casia");
    if (!casia_.empty() && !in_.calib.empty())
      return Status::badInput("collect: --calib applies to --bag only");
    if (!corridor_.empty() && casia_.empty())
      return Status::badInput("collect: --corridor applies to --casia only");
    if (!(margin_ >= 0.0 && margin_ < 1.0)) return Status::badInput("--margin: must lie in [0, 1) m");
    if (!(horizon_ > 0.0 && horizon_ <= 1000.0))
      return Status::badInput("--horizon: must lie in (0, 1000] m");
    return Status::ok();
  }

  SamplesHeader baseHeader(const LoadedInputs& loaded) const {
    SamplesHeader h;
    h.robot = loaded.robot->name;
    h.sensor_id = loaded.sensor.id();
    h.beam_count = loaded.sensor.beamCount();
    h.angle_min = loaded.sensor.angleMin();
    h.angle_increment = loaded.sensor.angleIncrement();
    h.feature_config_hash = featureConfigHash(loaded.config.features);
    h.calibration_hash = loaded.calibration ? calibrationHash(*loaded.calibration) : "";
    h.collection = in_.bag.empty() ? "corridor" : "footprint";
    h.sources = {in_.bag.empty() ? casia_ : in_.bag};
    h.meta["robot_file"] = in_.robot;
    if (!in_.calib.empty()) h.meta["calib"] = in_.calib;
    if (!loaded.features_file.empty()) h.meta["features_config"] = loaded.features_file;
    if (!in_.pipeline_config.empty()) h.meta["pipeline_config"] = in_.pipeline_config;
    if (!material_map_.empty()) h.meta["material_map"] = material_map_;
    return h;
  }

  /// Every material the samples are collected for must be able to key a boundary (tread train).
  Status checkMaterialKeys(const std::vector<std::string>& materials) const {
    for (const auto& m : materials)
      if (Status s = checkBoundaryKeyPart(m, "terrain"); !s)
        return s.withContext(terrain_.empty() ? material_map_ : "--terrain");
    return Status::ok();
  }

  Status collectBag(const LoadedInputs& loaded, SampleSet& set, CollectSummary& sum) {
    auto material = loadMaterialSource(terrain_, material_map_);
    if (!material) return material.status();
    set.header.materials = (*material)->names();
    if (Status s = checkMaterialKeys(set.header.materials); !s) return s;
    auto replay = openBagReplay(in_.bag, in_.topics());
    if (!replay) return replay.status();
    if ((*replay)->reader().odomTopic().empty())
      return Status::badInput(in_.bag + ": has no odometry topic (nav_msgs/Odometry): collect needs the " +
                              "robot's motion to know which beams it drove over");
    auto pipeline = makePipeline(loaded);
    FootprintCollectorConfig cfg;
    cfg.footprint = loaded.robot->footprint;
    cfg.margin = margin_;
    cfg.horizon = horizon_;
    set.header.margin = margin_;
    set.header.horizon = horizon_;
    FootprintCollector collector(cfg, *material);
    ScanPipeline& p = *pipeline;
    (*replay)->onOdometry([&](const OdometrySample& o) {
      collector.onPose(o.pose.stamp_ns, {o.pose.x, o.pose.y, o.pose.yaw},
                       p.odometry().distanceAt(o.pose.stamp_ns));
    });
    Progress progress("collect", (*replay)->scanCount());
    (*replay)->onProgress([&](int64_t done, int64_t) { progress.update(done); });
    Status s = (*replay)->run(p, [&](const ScanResult& r, const SensorLogEvent&) {
      collector.addScan(r, 0);
      return Status::ok();
    });
    progress.finish();
    sum.pipeline = p.stats();
    if (!s) return s;
    collector.finish();
    return finishBag(collector, (*replay)->odometryMessages(), set, sum);
  }

  Status finishBag(FootprintCollector& collector, int64_t odometry_messages, SampleSet& set,
                   CollectSummary& sum) const {
    const FootprintCollectorStats& st = collector.stats();
    if (odometry_messages == 0)
      return Status::badInput(in_.bag + ": has no odometry messages: collect needs the robot's motion");
    if (st.distance < kMinDistance)
      return Status::badInput(in_.bag + ": the robot never moves (drove " + std::to_string(st.distance) +
                              " m, less than " + messageText(kMinDistance) +
                              " m): it drove over nothing it saw");
    set.samples = collector.takeSamples();
    sum.scans = st.scans + st.scans_without_pose;
    sum.beams_hit = st.beams_hit;
    sum.samples = st.samples;
    sum.samples_with_d = st.samples_with_d;
    sum.dropped_no_material = st.dropped_no_material;
    sum.distance = st.distance;
    sum.scans_contributing = distinctScans(set.samples);
    if (st.dropped_no_material > 0)
      std::cerr << "warning: " << in_.bag << ": " << st.dropped_no_material
                << " covered beams lie outside every material polygon (no default): dropped\n";
    return Status::ok();
  }

  Status collectDataset(const LoadedInputs& loaded, SampleSet& set, CollectSummary& sum) {
    auto corridor = loadCorridorConfig(corridor_);
    if (!corridor) return corridor.status();
    // Dataset points are in the sensor frame; the robot's mount puts them on the road (as classify --casia).
    auto replay = DatasetReplay::open(casia_, "casia", loaded.sensor, loaded.config);
    if (!replay) return replay.status();
    const SensorModel& grid = (*replay)->sensor();
    // A ring past the folder's scan lines is never read: the corridor would promise rings it cannot give.
    if (const int rings = (*replay)->dataset().ringCount(); corridor->max_ring >= rings)
      return Status::badInput(corridor_ + ": max_ring " + std::to_string(corridor->max_ring) +
                              " lies beyond the folder's scan lines (rings 0-" + std::to_string(rings - 1) +
                              ")");
    // The store key is the description's id; the bin table is the dataset grid the rings are binned on.
    set.header.sensor_id = loaded.sensor.id();
    set.header.beam_count = grid.beamCount();
    set.header.angle_min = grid.angleMin();
    set.header.angle_increment = grid.angleIncrement();
    set.header.materials = {terrain_};
    if (Status s = checkMaterialKeys(set.header.materials); !s) return s;
    set.header.meta["corridor"] = corridor_;
    std::set<int64_t> labelled;
    for (const auto& f : (*replay)->dataset().frames())
      if (!f.label.empty()) labelled.insert(f.stamp_ns);
    if (corridor->skip_labelled_frames && labelled.size() == (*replay)->dataset().frames().size())
      return Status::badInput(
          casia_ + ": all " + std::to_string(labelled.size()) +
          " frames are labelled, and collect takes its samples from the unlabelled frames "
          "only (labelled frames are for scoring): nothing to collect");
    CorridorCollector collector(*corridor, 0, labelled);
    Progress progress("collect", static_cast<int64_t>((*replay)->dataset().frames().size()));
    (*replay)->onProgress([&](int64_t done, int64_t) { progress.update(done); });
    Status s = (*replay)->run(
        [&](const ScanResult& r, const DatasetScanLine& line) {
          collector.addLine(r, line, 0);
          return Status::ok();
        },
        false);
    progress.finish();
    if (!s) return s;
    warnDatasetFaults(**replay);
    dataset_faults_ = datasetFaultCounts(**replay);
    const CorridorCollectorStats& st = collector.stats();
    set.samples = collector.takeSamples();
    sum = {.scans = st.lines,
           .beams_hit = st.beams_hit,
           .samples = st.samples,
           .samples_with_d = st.samples_with_d,
           .scans_contributing = distinctScans(set.samples),
           .has_distance = false,
           .pipeline = {}};
    skipped_labelled_ = st.lines_skipped_labelled;
    return Status::ok();
  }

  void print(const CollectSummary& s, const SampleSet& set) const {
    if (json_) {
      JsonWriter j;
      j.beginObject()
          .field("out", out_)
          .field("collection", set.header.collection)
          .field("scans", s.scans)
          .field("beams_hit", s.beams_hit)
          .field("samples", s.samples)
          .field("samples_with_d", s.samples_with_d)
          .field("samples_without_d", s.samples - s.samples_with_d)
          .field("scans_contributing", s.scans_contributing)
          .field("distance", s.distance)
          .field("dropped_no_material", s.dropped_no_material)
          .field("lines_skipped_labelled", skipped_labelled_);
      if (s.has_distance) writePipelineFaults(j, s.pipeline);
      if (dataset_faults_) writeDatasetFaults(j, *dataset_faults_);
      j.endObject();
      std::cout << j.str() << "\n";
      return;
    }
    std::cout << "collect: " << s.scans << " scans read, " << s.beams_hit << " beams hit, " << s.samples
              << " samples (" << s.samples_with_d << " with d, " << s.samples - s.samples_with_d
              << " without) from " << s.scans_contributing << " scans";
    if (s.has_distance) std::cout << ", " << s.distance << " m driven";
    if (!s.has_distance) std::cout << ", " << skipped_labelled_ << " labelled scan lines left out";
    std::cout << " -> " << out_ << "\n";
    if (s.has_distance) std::cout << pipelineFaultsText(s.pipeline);
  }

  PipelineInputs in_;
  std::optional<DatasetFaultCounts> dataset_faults_;  ///< --casia runs
  std::string casia_, corridor_, terrain_, material_map_, out_;
  double margin_ = 0.02, horizon_ = 3.0;
  bool json_ = false;
  int64_t skipped_labelled_ = 0;
};

const bool collect_registered = registerCommand([] { return std::make_unique<CollectCommand>(); });

}  // namespace
}  // namespace tread::app
