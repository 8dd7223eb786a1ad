// tread classify: per-beam traversable / obstacle predictions from a bag or a labelled dataset
// (doc/runtime.md; doc/eval.md for the predictions file). Methods: svdd (the stored boundaries) and baseline
// (the conventional cascade). Bags run through the runtime's Classifier (pipeline, levels, drops, obstacle
// grid); dataset folders through the ScanPipeline ring by ring (no odometry, so no grid).
#include <chrono>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>

#include "Command.hpp"
#include "PipelineInputs.hpp"
#include "Progress.hpp"
#include "tread/baseline/CascadeConfigFile.hpp"
#include "tread/core/JoinedText.hpp"
#include "tread/core/NumberText.hpp"
#include "tread/core/Utf8.hpp"
#include "tread/features/FeatureConfigFile.hpp"
#include "tread/io/Bag.hpp"
#include "tread/io/CalibrationFile.hpp"
#include "tread/io/JsonWriter.hpp"
#include "tread/io/Nav2MapFile.hpp"
#include "tread/io/PredictionsFile.hpp"
#include "tread/io/StagedFolder.hpp"
#include "tread/runtime/BagReplay.hpp"
#include "tread/runtime/BaselineBeamClassifier.hpp"
#include "tread/runtime/ClassifiedBagWriter.hpp"
#include "tread/runtime/Classifier.hpp"
#include "tread/runtime/ClassifierConfigFile.hpp"
#include "tread/runtime/ClassifierSession.hpp"
#include "tread/runtime/ClassifierSetup.hpp"
#include "tread/runtime/DatasetReplay.hpp"
#include "tread/runtime/FootprintHealth.hpp"
#include "tread/runtime/MapOverviewPlot.hpp"
#include "tread/runtime/MaterialMap.hpp"
#include "tread/runtime/RunBoundaries.hpp"
#include "tread/runtime/SvddBeamClassifier.hpp"
#include "tread/svdd/BoundaryStore.hpp"

namespace tread::app {
namespace {

/// The predictions file of a run, written scan by scan (a long bag holds no scan in memory), with the counts
/// the summary prints. Opened at the first scan, when the header's provenance is complete; nothing appears at
/// the path unless close() succeeds.
class PredictionsOutput {
 public:
  std::map<std::string, std::string> meta;  ///< the header's provenance, complete before the first scan
  int beam_count = 0;
  int64_t scans = 0, beams = 0, obstacles = 0, unknown = 0, risky = 0;

  explicit PredictionsOutput(std::string path) : path_(std::move(path)) {}

  /// Appends one scan's decisions (stamps are unique: the pipeline rejects repeats), with each beam's height
  /// noise sigma_h,i = noise_sigma |d_z,i| for `tread eval`'s sigma bins.
  Status add(const ScanResult& r, const BeamDecisions& d, double noise_sigma) {
    if (Status s = open(); !s) return s;
    scan_.stamp_ns = r.stamp_ns;
    scan_.label = d.label;
    scan_.score = d.score;
    scan_.level = d.level;
    scan_.sigma_h.assign(d.label.size(), std::numeric_limits<float>::quiet_NaN());
    for (size_t b = 0; b < scan_.sigma_h.size() && b < r.vertical_component.size(); ++b)
      scan_.sigma_h[b] = static_cast<float>(noise_sigma * r.vertical_component[b]);
    if (Status s = writer_->append(scan_); !s) return s;
    ++scans;
    for (size_t b = 0; b < d.label.size(); ++b) {
      ++beams;
      obstacles += d.label[b] == labelCode(PredictedLabel::Obstacle);
      unknown += d.label[b] == labelCode(PredictedLabel::Unknown);
      risky += b < d.level.size() && d.level[b] == labelCode(TraversabilityLevel::Risky);
    }
    return Status::ok();
  }
  /// Puts the file in place (an empty table when the run had no scan).
  Status close() {
    if (Status s = open(); !s) return s;
    return writer_->close();
  }

 private:
  Status open() {
    if (writer_) return Status::ok();
    auto w = PredictionsFileWriter::create(path_, beam_count, meta, true, true);
    if (!w) return w.status();
    writer_ = std::move(*w);
    return Status::ok();
  }

  std::string path_;
  std::optional<PredictionsFileWriter> writer_;
  PredictionScan scan_;  ///< reused: its buffers keep their size from scan to scan
};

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
    sub.add_option("--store", store_, "svdd: boundary store folder (required with --method svdd)");
    sub.add_option("--terrain", terrain_, "svdd: one terrain for the whole run");
    sub.add_option("--material-map", material_map_, "svdd: material polygons in the odometry frame");
    sub.add_option(
        "--terrain-forest", terrain_forest_,
        "svdd, bag input: the terrain forest of `tread terrain3d train`; the bag's 3D clouds build the "
        "terrain-class map, which picks each beam's boundary (the classes street, grass, dirt, other, "
        "named by the robot's terrain_materials)");
    sub.add_option(
        "--level-forest", level_forest_,
        "with --terrain-forest: the safe / risky / obstacle forest of `tread terrain3d train "
        "--levels-out` (no camera channel); the clouds' risky points enter the grid as risky looks");
    sub.add_option("--cloud-sensor", cloud_sensor_,
                   "bag input: the robot YAML's sensors entry (name) of the 3D lidar, whose mount places the "
                   "bag's clouds: the 3D obstacle detector's cells enter the grid (with --terrain-forest the "
                   "clouds build the terrain-class map too)");
    cloud_topic_option_ =
        sub.add_option("--cloud-topic", cloud_topic_, "with --cloud-sensor: the PointCloud2 topic")
            ->capture_default_str();
    sub.add_option("--terrain-config", terrain_config_,
                   "with --cloud-sensor: terrain.yaml, the 3D obstacle detector's and the class map's "
                   "parameters (default: built-in, rings from the clouds' ring field)");
    sub.add_option(
        "--model", model_,
        "svdd: which model decides: auto (moving where d is available, else single_scan), moving or "
        "single_scan (that model alone; beams it cannot decide are unknown)");
    sub.add_option(
        "--features-config", in_.features_config,
        "svdd: features.yaml the boundaries were trained with (default: the one the robot's sensor "
        "entry names, else the built-in values)");
    InputOptions which;
    which.features_config = false;
    which.robot_required = true;
    which.bag_alternatives = "--casia or --semantickitti";
    in_.addOptions(sub, which);
    sub.add_option("--casia", casia_, "Input CASIA frames folder (rings 0-6 as scan lines) instead of a bag");
    sub.add_option("--semantickitti", kitti_,
                   "Input SemanticKITTI folder (velodyne/, times.txt) instead of a bag");
    sub.add_option("--config", config_,
                   "Baseline parameters YAML (default: the built-in values of "
                   "baseline/config/baseline.yaml)");
    sub.add_option("--k", k_, "Override the noise multiplier k of the configuration (for tuning sweeps)");
    sub.add_option("--runtime-config", runtime_config_,
                   "Levels, obstacle grid and drops YAML (default: runtime/config/runtime.yaml's values)");
    sub.add_option("--map-out", map_out_,
                   "bag input: a new folder for the grid outputs: classified/ (a ROS 2 bag of the "
                   "OccupancyGrid and labelled PointCloud2), map.pgm + map.yaml (nav2), overview.png");
    grid_rate_option_ = sub.add_option("--grid-rate", grid_rate_,
                                       "OccupancyGrid messages per second of scan time (default 5)");
    sub.add_flag(
        "--grid-rate-only", grid_rate_only_,
        "Publish the grid at --grid-rate only, not also right after a scan that made a new obstacle cell");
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
    // The baseline has no boundaries and no materials: refused rather than ignored unseen.
    if (method_ == "baseline" && (!store_.empty() || !terrain_.empty() || !material_map_.empty()))
      return reportStatus(
          Status::badInput("--store, --terrain and --material-map apply to --method svdd only"));
    const int materials = !terrain_.empty() + !material_map_.empty() + !terrain_forest_.empty();
    // With none of them, the store's only boundary of the robot and sensor is the terrain (once loaded).
    if (method_ == "svdd" && (store_.empty() || materials > 1))
      return reportStatus(Status::badInput(
          "--method svdd needs --store and at most one of --terrain, --material-map or --terrain-forest"));
    if (Status s = checkTerrainOptions(); !s) return reportStatus(s);
    const int inputs = !in_.bag.empty() + !casia_.empty() + !kitti_.empty();
    if (inputs != 1)
      return reportStatus(Status::badInput("give exactly one input: --bag, --casia or --semantickitti"));
    if (!in_.calib.empty() && in_.bag.empty())
      return reportStatus(Status::badInput("--calib applies to --bag input only"));
    if (!map_out_.empty() && in_.bag.empty())
      return reportStatus(Status::badInput("--map-out needs --bag input (the grid needs odometry)"));
    // The grid's messages go to --map-out only: a rate given without it would be ignored unseen.
    if (map_out_.empty() && (grid_rate_option_->count() > 0 || grid_rate_only_))
      return reportStatus(Status::badInput("--grid-rate and --grid-rate-only apply to --map-out only"));
    // The terrain names a store folder: a key that cannot (a path, a typo of characters) is refused here as
    // train and boundaries refuse it, not looked up and replaced by the fallback boundary.
    if (!terrain_.empty())
      if (Status s = checkBoundaryKeyPart(terrain_, "--terrain: terrain"); !s) return reportStatus(s);
    // Every input and the output, before anything is opened or written (io/OutputPath.hpp).
    PathCheck paths;
    in_.addTo(paths, "--features-config");
    paths.input("--casia", casia_, InputKind::Folder)
        .input("--semantickitti", kitti_, InputKind::Folder)
        .input("--config", config_)
        .input("--store", store_, InputKind::Folder)
        .input("--material-map", material_map_)
        .input("--terrain-forest", terrain_forest_)
        .input("--level-forest", level_forest_)
        .input("--terrain-config", terrain_config_)
        .input("--runtime-config", runtime_config_)
        .output("--out", out_)
        .output("--map-out", map_out_, OutputKind::NewFolder);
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
    ClassifierParams runtime;
    if (!runtime_config_.empty()) {
      auto c = loadClassifierConfig(runtime_config_);
      if (!c) return reportStatus(c.status());
      runtime = *c;
    }
    auto loaded = loadInputs(in_, "classify", true);
    if (!loaded) return reportStatus(loaded.status());
    if (Status s = checkRobotFiles(paths, in_, *loaded); !s) return reportStatus(s);
    if (method_ == "svdd" && materials == 0)
      if (Status s = takeTheStoresOnlyTerrain(*loaded); !s) return reportStatus(s);
    setRobotStepLimits(runtime, *loaded->robot);
    if (Status s = makeCloudInput(*loaded); !s) return reportStatus(s);
    PredictionsOutput pred(out_);
    if (!cloud_sensor_.empty()) {
      pred.meta["cloud_sensor"] = cloud_sensor_;
      pred.meta["cloud_topic"] = cloud_topic_;
      if (!terrain_config_.empty()) pred.meta["terrain_config"] = terrain_config_;
    }
    std::unique_ptr<BeamClassifier> classifier;
    if (method_ == "svdd") {
      auto svdd = makeSvddClassifier(*loaded, *model, runtime.levels);
      if (!svdd) return reportStatus(svdd.status());
      classifier = std::move(*svdd);
      pred.meta["store"] = store_;
      pred.meta["model"] = model_;
      if (!terrain_.empty()) pred.meta["terrain"] = terrain_;
      if (!material_map_.empty()) pred.meta["material_map"] = material_map_;
      if (!terrain_forest_.empty()) pred.meta["terrain_forest"] = terrain_forest_;
      if (!level_forest_.empty()) pred.meta["level_forest"] = level_forest_;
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
    pred.meta["risky_band"] = messageText(runtime.levels.risky_band);
    if (!runtime_config_.empty()) pred.meta["runtime_config"] = runtime_config_;
    RunSummary sum;
    Status s = !in_.bag.empty() ? classifyBag(*loaded, std::move(classifier), runtime, pred, sum)
                                : classifyDataset(*loaded, *classifier, runtime.levels, pred, sum);
    if (!s.isOk()) return reportStatus(s);
    if (Status w = pred.close(); !w.isOk()) return reportStatus(w);
    if (sum.map) {
      if (Status c = sum.map->commit(); !c) return reportStatus(c);
    }
    printSummary(pred, sum, params.k);
    if (borrowed_beams_ > 0)
      std::cerr << "warning: " << borrowed_beams_ << " beams lay on terrain without its own boundary ("
                << borrowed_terrains_ << "): they were scored with the tightest stored boundary ('"
                << fallback_terrain_ << "') and labelled at least risky\n";
    return kExitOk;
  }

 private:
  /// What a bag run produced beyond the predictions.
  struct RunSummary {
    std::unique_ptr<StagedFolder> map;  ///< --map-out, committed after the predictions are written
    int64_t rejected_scans = 0, drops = 0, grid_messages = 0;
    double run_seconds = 0.0;  ///< wall time of the replay: reading, classifying, the grid and its outputs
    std::vector<MaterialHealth> health;  ///< per material of the source (svdd bag runs)
    int64_t health_refused = 0;          ///< beams the health's full pending store refused
    PipelineStats pipeline;              ///< bag runs: the faults the pipeline counted
  };

  /// The run's summary: one line per fact, or --json.
  void printSummary(const PredictionsOutput& pred, const RunSummary& sum, double k) const {
    const int64_t obstacles = pred.obstacles, unknown = pred.unknown, beams = pred.beams, risky = pred.risky;
    if (json_) {
      JsonWriter j;
      j.beginObject()
          .field("out", out_)
          .field("method", method_)
          .field("k", k)
          .field("scans", pred.scans)
          .field("beams", beams)
          .field("obstacle", obstacles)
          .field("unknown", unknown)
          .field("risky", risky)
          .field("rejected_scans", sum.rejected_scans)
          .field("drops", sum.drops)
          .field("grid_messages", sum.grid_messages)
          .field("borrowed_boundary_beams", borrowed_beams_)
          .field("clouds_placed", terrain_input_ ? terrain_input_->stats().placed : 0)
          .field("clouds_queued", terrain_input_ ? terrain_input_->stats().submitted : 0)
          .field("clouds_without_pose", terrain_input_ ? terrain_input_->stats().no_pose : 0)
          .field("clouds_unreadable", terrain_input_ ? terrain_input_->stats().bad : 0)
          .field("cloud_obstacle_points", terrain_input_ ? terrain_input_->stats().obstacle_points : 0)
          .field("cloud_risky_points", terrain_input_ ? terrain_input_->stats().risky_points : 0)
          .field("map_out", map_out_)
          .field("time_per_scan_ms",
                 pred.scans == 0 ? 0.0 : 1e3 * sum.run_seconds / static_cast<double>(pred.scans));
      if (!in_.bag.empty()) writePipelineFaults(j, sum.pipeline);  // datasets have no pipeline stats
      if (dataset_faults_) writeDatasetFaults(j, *dataset_faults_);
      if (svdd_ && !in_.bag.empty()) j.field("health_refused_beams", sum.health_refused);
      j.key("health").beginArray();
      for (size_t m = 0; m < sum.health.size(); ++m)
        j.beginObject()
            .field("terrain", material_source_->names()[m])
            .field("footprint_beams", sum.health[m].footprint_beams)
            .field("false_alarms", sum.health[m].false_alarms)
            .field("rate", sum.health[m].rate())
            .endObject();
      j.endArray().endObject();
      std::cout << j.str() << "\n";
    } else {
      std::cout << "classify: " << pred.scans << " scans, " << beams << " beams: " << obstacles
                << " obstacle, " << unknown << " unknown, " << risky << " risky -> " << out_ << "\n";
      if (pred.scans > 0)
        std::cout
            << "  " << messageText(1e3 * sum.run_seconds / static_cast<double>(pred.scans))
            << " ms per scan (wall clock of the replay: reading, classifying, the grid and its outputs)\n";
      // A scan that fits no bin grid is in the pipeline's faults ("scans refused"), its beams unknown.
      if (!in_.bag.empty()) std::cout << pipelineFaultsText(sum.pipeline);
      if (terrain_input_) {
        const TerrainCloudStats& t = terrain_input_->stats();
        if (terrain_input_->mapper())
          std::cout << "  terrain: " << t.submitted << " clouds into the terrain-class map, ";
        else
          std::cout << "  3D: " << t.placed << " clouds through the obstacle detector (no terrain forest), ";
        std::cout << t.no_pose << " without odometry at their stamp, " << t.bad << " unreadable (dropped); "
                  << t.obstacle_points << " 3D obstacle points into the grid";
        if (terrain_input_->hasLevelForest()) std::cout << ", " << t.risky_points << " risky (level forest)";
        std::cout << "\n";
      }
      for (size_t m = 0; m < sum.health.size(); ++m)
        if (sum.health[m].footprint_beams > 0)
          std::cout << "  health '" << material_source_->names()[m] << "': " << sum.health[m].false_alarms
                    << " of " << sum.health[m].footprint_beams
                    << " footprint beams (driven over later) labelled obstacle ("
                    << messageText(100.0 * sum.health[m].rate()) << " %)\n";
      if (sum.health_refused > 0)
        std::cout
            << "  health: " << sum.health_refused
            << " beams not watched (the store of beams the robot may still drive over was full: it stood or "
               "crawled)\n";
      if (!map_out_.empty())
        std::cout << "  grid: " << sum.grid_messages << " OccupancyGrid messages, " << sum.drops
                  << " drop points -> " << map_out_ << "/{classified/, map.pgm, map.yaml, overview.png}\n";
    }
  }

  /// The options of the 3D path: --cloud-sensor (a bag's clouds) with its --cloud-topic and --terrain-config;
  /// --terrain-forest needs it and svdd.
  /// Without --terrain, --material-map or --terrain-forest: the store's one terrain of this robot and sensor
  /// decides every beam (said on stderr); none, or several to choose from, is BadInput naming them.
  Status takeTheStoresOnlyTerrain(const LoadedInputs& loaded) {
    auto store = BoundaryStore::open(store_, false);
    if (!store) return store.status();
    const std::string robot = loaded.robot->name, sensor = loaded.sensor.id();
    std::vector<std::string> terrains;
    for (const BoundaryKey& k : store->list())
      if (k.robot == robot && k.sensor == sensor) terrains.push_back(k.terrain);
    if (terrains.size() == 1) {
      terrain_ = terrains.front();
      std::cerr << "classify: no --terrain or --material-map: " << store_ << " holds one boundary of "
                << robot << "/" << sensor << ", '" << terrain_ << "', which decides every beam\n";
      return Status::ok();
    }
    if (terrains.empty())
      return Status::badInput(store_ + ": holds no boundary of robot '" + robot + "' and sensor '" + sensor +
                              "' (tread boundaries list shows what it holds)");
    return Status::badInput(store_ + ": holds " + std::to_string(terrains.size()) + " terrains of " + robot +
                            "/" + sensor + " (" + joinedText(terrains) +
                            "): say which with --terrain, or give --material-map (tread boundaries pick "
                            "reports which fits a drive)");
  }

  Status checkTerrainOptions() const {
    if (!level_forest_.empty() && terrain_forest_.empty())
      return Status::badInput(
          "--level-forest needs --terrain-forest (the level forest reads the terrain classes)");
    if (cloud_sensor_.empty()) {
      if (!terrain_forest_.empty())
        return Status::badInput("--terrain-forest needs --cloud-sensor, the 3D lidar's sensors entry");
      if (!terrain_config_.empty() || cloud_topic_option_->count() > 0)
        return Status::badInput("--terrain-config and --cloud-topic apply with --cloud-sensor only");
      return Status::ok();
    }
    if (!terrain_forest_.empty() && method_ != "svdd")
      return Status::badInput("--terrain-forest applies to --method svdd only (it picks the boundaries)");
    if (in_.bag.empty()) return Status::badInput("--cloud-sensor needs --bag input (its 3D clouds)");
    if (cloud_topic_.empty()) return Status::badInput("--cloud-topic must not be empty");
    return Status::ok();
  }

  /// With --cloud-sensor: the bag's 3D clouds into the obstacle detector and, with --terrain-forest, the
  /// terrain-class map.
  Status makeCloudInput(const LoadedInputs& inputs) {
    if (cloud_sensor_.empty()) return Status::ok();
    auto input = makeTerrainCloudInput(terrain_forest_, terrain_config_, in_.robot, *inputs.robot,
                                       cloud_sensor_, level_forest_);
    if (!input) return input.status();
    terrain_input_ = std::move(*input);
    // A replay runs faster than real time: it waits for each terrain update, so that its output does not
    // depend on the machine's speed (a robot's node never waits).
    terrain_input_->setSynchronous(true);
    return Status::ok();
  }

  /// The run's material source: the terrain-class map of the bag's clouds, one terrain or a material map.
  Expected<std::shared_ptr<const MaterialSource>> makeMaterialSource(const LoadedInputs& inputs) {
    return runMaterialSource(terrain_, material_map_, terrain_input_, *inputs.robot, in_.robot);
  }

  /// The boundaries of the run's terrain(s), validated against this run's sensor, features and calibration;
  /// a terrain without a boundary of its own gets the tightest stored one and its beams are at least risky.
  Expected<std::unique_ptr<BeamClassifier>> makeSvddClassifier(const LoadedInputs& inputs,
                                                               SvddModelChoice model,
                                                               const LevelParams& levels) {
    auto source = makeMaterialSource(inputs);
    if (!source) return source.status();
    auto run = makeSvddRunClassifier(store_, *source, model, inputs.robot->name, inputs.sensor,
                                     inputs.config.features, inputs.calibration, levels,
                                     [](const std::string& w) { std::cerr << "warning: " << w << "\n"; });
    if (!run) return run.status();
    fallback_terrain_ = run->fallback_terrain;
    material_source_ = run->source;
    std::unique_ptr<SvddBeamClassifier> svdd = std::move(run->classifier);
    const std::vector<std::string> names = material_source_->names();
    svdd->setNoticeCallback([this, names](int material) {
      const std::string what =
          material < 0 ? "points outside every material region" : names[static_cast<size_t>(material)];
      borrowed_terrains_ += (borrowed_terrains_.empty() ? "" : ", ") + what;
    });
    svdd_ = svdd.get();
    return std::unique_ptr<BeamClassifier>(std::move(svdd));
  }

  /// The grid outputs of --map-out, written into the staged folder (committed by the caller).
  Status writeMapOutputs(const Classifier& c, const std::vector<Eigen::Vector2d>& path, RunSummary& sum) {
    if (Status s = writeGridMapFiles(c, path, sum.map->dir()); !s)
      return Status(s.code(), in_.bag + ": --map-out: " + s.message());
    return Status::ok();
  }

  Status classifyBag(const LoadedInputs& inputs, std::unique_ptr<BeamClassifier> beams,
                     const ClassifierParams& params, PredictionsOutput& pred, RunSummary& sum) {
    SensorLogTopics topics = in_.topics();
    if (terrain_input_) topics.cloud = cloud_topic_;
    auto replay = openBagReplay(in_.bag, topics);
    if (!replay) return replay.status();
    // Said before the replay, not after it: the map places every beam by the robot's pose.
    if (!map_out_.empty() && (*replay)->reader().odomTopic().empty())
      return Status::badInput(in_.bag +
                              ": has no odometry topic (nav_msgs/Odometry), and --map-out needs the " +
                              "robot's poses to place the beams in a map (classify without --map-out works)");
    Classifier classifier(inputs.sensor, inputs.config, std::move(beams), params);
    if (inputs.calibration) {
      // The sizes were checked against the sensor when the calibration was loaded.
      if (Status s = classifier.setCalibration(inputs.calibration->mount, inputs.calibration->range_bias); !s)
        return s;
      pred.meta["calib"] = in_.calib;
    }
    classifier.setProblemCallback(printProblem);
    // The output bag holds what a ClassifierSession emits: the ROS 2 node publishes the same messages.
    std::unique_ptr<ClassifierSession> session;
    std::unique_ptr<ClassifiedBagWriter> bag;
    if (!map_out_.empty()) {
      ClassifierSessionOptions options;
      options.grid_rate_hz = grid_rate_;
      options.grid_on_new_obstacle = !grid_rate_only_;
      auto made = ClassifierSession::create(classifier, options);
      // The session checks its options; the grid rate is the one this command takes from the user.
      if (!made) return made.status().withContext("--grid-rate " + messageText(grid_rate_));
      session = std::move(*made);
      auto folder = StagedFolder::create(map_out_);
      if (!folder) return folder.status();
      sum.map = std::move(*folder);
      ClassifiedBagOptions bag_options;
      bag_options.custom_data = {{"tread.method", method_}};
      // metadata.yaml is UTF-8 text: a path that is not has no place there (eval --grid then cannot check).
      if (const std::string input = bagPathOf(in_.bag).string(); isValidUtf8(input))
        bag_options.custom_data["tread.input"] = input;
      auto w = ClassifiedBagWriter::create(sum.map->dir() + "/classified", bag_options);
      if (!w) return w.status();
      bag = std::move(*w);
      session->setCloudCallback([&bag](const PointCloud2Message& m) { return bag->writeCloud(m); });
      session->setGridCallback([&bag](const OccupancyGridMessage& m) { return bag->writeGrid(m); });
      session->setTerrainInput(terrain_input_);
    }
    // The 3D clouds go where the node sends them: through the session, else straight to the terrain input.
    if (terrain_input_)
      (*replay)->onCloud([&](const PointCloud2Message& cloud, int64_t log_time_ns) {
        if (session)
          session->onPointCloud(cloud, log_time_ns);
        else
          terrain_input_->onCloud(cloud, log_time_ns, classifier);
      });
    pred.beam_count = inputs.sensor.beamCount();
    pred.meta["input"] = bagPathOf(in_.bag).string();  // absolute: eval may run from another folder
    // Health while driving: footprint beams labelled obstacle (svdd: the collector needs the features).
    std::optional<FootprintHealth> health;
    if (svdd_) {
      FootprintHealthParams hp;
      hp.footprint.footprint = inputs.robot->footprint;
      health.emplace(hp, material_source_);
      (*replay)->onOdometry([&, alarm_rate = hp.alarm_rate](const OdometrySample& o) {
        health->onPose(o.pose.stamp_ns, {o.pose.x, o.pose.y, o.pose.yaw},
                       classifier.pipeline().odometry().distanceAt(o.pose.stamp_ns));
        for (const HealthAlarm& a : health->takeAlarms())
          std::cerr << "warning: " << in_.bag << " at " << messageText(1e-9 * static_cast<double>(a.stamp_ns))
                    << " s: " << messageText(100.0 * a.recent_rate) << " % of the recent footprint beams on '"
                    << material_source_->names()[static_cast<size_t>(a.material)]
                    << "' were labelled obstacle (alarm above " << messageText(100.0 * alarm_rate)
                    << " %): the terrain no longer matches its "
                    << "boundary; collect and retrain it\n";
      });
    }
    Progress progress("classify", (*replay)->scanCount());
    (*replay)->onProgress([&](int64_t done, int64_t) { progress.update(done); });
    const auto start = std::chrono::steady_clock::now();
    Status s =
        (*replay)->run(classifier, [&](const ScanResult& r, const BeamDecisions& d, const SensorLogEvent&) {
          if (Status a = pred.add(r, d, heightNoiseRangeSigma(inputs)); !a) return a;
          if (health) health->addScan(r, d);
          return session ? session->emitScan(r, d) : Status::ok();
        });
    sum.run_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    progress.finish();
    if (!s) return s;
    sum.rejected_scans = classifier.stats().rejected_scans;
    sum.pipeline = classifier.pipeline().stats();
    if (health) {
      sum.health = health->byMaterial();
      sum.health_refused = health->refusedAtCapacity();
    }
    sum.drops = classifier.stats().drops;
    if (svdd_) {
      for (int64_t n : svdd_->borrowedBeams()) borrowed_beams_ += n;
      borrowed_beams_ += svdd_->noMaterialBeams();
    }
    if (!bag) return Status::ok();
    if (Status f = session->finish(); !f) return f;
    if (Status c = bag->close(); !c) return c;
    sum.grid_messages = bag->gridMessages();
    return writeMapOutputs(classifier, session->trajectory(), sum);
  }

  std::optional<DatasetFaultCounts> dataset_faults_;  ///< --casia / --semantickitti runs

  Status classifyDataset(const LoadedInputs& inputs, BeamClassifier& classifier, const LevelParams& levels,
                         PredictionsOutput& pred, RunSummary& sum) {
    const bool casia = !casia_.empty();
    const std::string dir = casia ? casia_ : kitti_;
    // Dataset points are in the sensor frame; the sensor description's mount puts them on the road.
    auto replay = DatasetReplay::open(dir, casia ? "casia" : "semantickitti", inputs.sensor, inputs.config);
    if (!replay) return replay.status();
    if ((*replay)->dataset().nominalTimes())
      std::cerr << "warning: " << dir << " has no times.txt: scans stamped at KITTI's nominal 10 Hz\n";
    pred.beam_count = (*replay)->sensor().beamCount();
    pred.meta["input"] = bagPathOf(dir).string();
    Progress progress("classify", static_cast<int64_t>((*replay)->dataset().frames().size()));
    (*replay)->onProgress([&](int64_t done, int64_t) { progress.update(done); });
    BeamDecisions d;
    const auto start = std::chrono::steady_clock::now();
    Status s = (*replay)->run(
        [&](const ScanResult& r, const DatasetScanLine&) {
          classifier.classify(r, d);
          assignLevels(d, levels);
          return pred.add(r, d, heightNoiseRangeSigma(inputs));
        },
        false);
    sum.run_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    progress.finish();
    if (s) warnDatasetFaults(**replay);
    dataset_faults_ = datasetFaultCounts(**replay);
    if (svdd_) {
      for (int64_t n : svdd_->borrowedBeams()) borrowed_beams_ += n;
      borrowed_beams_ += svdd_->noMaterialBeams();
    }
    return s;
  }

  PipelineInputs in_;
  std::string model_ = "auto";
  std::string method_, casia_, kitti_, config_, out_, store_, terrain_, material_map_, runtime_config_,
      map_out_, terrain_forest_, level_forest_, cloud_sensor_, terrain_config_;
  std::string cloud_topic_ = "/points";
  CLI::Option* cloud_topic_option_ = nullptr;
  std::shared_ptr<TerrainCloudInput> terrain_input_;  ///< --terrain-forest: the clouds' way into the map
  double grid_rate_ = 5.0;
  CLI::Option* grid_rate_option_ = nullptr;
  bool grid_rate_only_ = false;
  SvddBeamClassifier* svdd_ = nullptr;  ///< the svdd classifier while it runs (for its counts)
  std::shared_ptr<const MaterialSource> material_source_;
  int64_t borrowed_beams_ = 0;
  std::string borrowed_terrains_, fallback_terrain_;
  std::optional<double> k_;
  bool json_ = false;
};

const bool classify_registered = registerCommand([] { return std::make_unique<ClassifyCommand>(); });

}  // namespace
}  // namespace tread::app
