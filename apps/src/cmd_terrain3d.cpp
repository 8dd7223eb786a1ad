// tread terrain3d train | classify | score: the terrain-class map, the terrain-adaptive 3D obstacle detection
// and the safe / risky / obstacle forest on SemanticKITTI folders (doc/terrain3d.md). `train` fits the
// terrain forest to the labelled cells of the labelled frames (and, with --levels-out, the level forest to
// their points' derived levels); `classify` runs registration, the terrain map (with --model), the obstacle
// detection and the level forest (with --levels) on every frame and writes per-point predictions that
// `tread eval` scores (obstacles) and `terrain3d score` scores (levels, the kerb band).
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>

#include "Command.hpp"
#include "tread/core/JoinedText.hpp"
#include "tread/core/Labels.hpp"
#include "tread/eval/DatasetScanLines.hpp"
#include "tread/eval/TruthLoader.hpp"
#include "tread/io/Bag.hpp"
#include "tread/io/BeamTableFile.hpp"
#include "tread/io/DescriptionYaml.hpp"
#include "tread/io/KittiOdometry.hpp"
#include "tread/io/OutputPath.hpp"
#include "tread/io/PointDatasets.hpp"
#include "tread/io/PredictionsFile.hpp"
#include "tread/runtime/BagTerrainFeatures.hpp"
#include "tread/runtime/ClassifierSetup.hpp"
#include "tread/runtime/MaterialMap.hpp"
#include "tread/terrain/AdaptiveObstacleDetector.hpp"
#include "tread/terrain/TerrainClassMap.hpp"
#include "tread/terrain/TerrainConfigFile.hpp"
#include "tread/terrain/TerrainForest.hpp"
#include "tread/terrain/TerrainLabelMap.hpp"
#include "tread/terrain/TerrainTraining.hpp"
#include "tread/terrain/TraversabilityTraining.hpp"

namespace tread::app {
namespace {

namespace fs = std::filesystem;

/// One frame of a SemanticKITTI folder with its lidar pose in the lidar frame of frame 0.
struct KittiFrame {
  DatasetFrameFile file;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

/// The frames of a folder, in order, with their poses (poses.txt and calib.txt; required when `need_poses`,
/// else identity when absent).
Expected<std::vector<KittiFrame>> openSequence(const std::string& dir, bool need_poses) {
  auto ds = DatasetScanLines::open(dir, "semantickitti");
  if (!ds) return ds.status();
  // As classify --semantickitti says it: the frame stamps (and the terrain map's decay) come from there.
  if (ds->nominalTimes())
    std::cerr << "warning: " << dir << " has no times.txt: scans stamped at KITTI's nominal 10 Hz\n";
  const fs::path poses_path = fs::path(dir) / "poses.txt", calib_path = fs::path(dir) / "calib.txt";
  std::vector<Eigen::Isometry3d> poses;
  KittiCalibration calib;
  if (need_poses || fs::exists(poses_path)) {
    auto p = readKittiPoses(poses_path.string());
    if (!p) return p.status();
    auto c = readKittiCalibration(calib_path.string());
    if (!c) return c.status();
    poses = std::move(*p);
    calib = *c;
  }
  // An empty scan file is a faulty frame in good data (a driver that wrote nothing): counted and said once,
  // as classify --casia says its frames without points.
  std::vector<std::string> empty;
  for (const DatasetFrameFile& f : ds->frames())
    if (std::error_code ec; fs::file_size(f.bin, ec) == 0 && !ec)
      empty.push_back(fs::path(f.bin).filename().string());
  if (!empty.empty())
    std::cerr << "warning: " << dir << ": " << empty.size() << " of " << ds->frames().size()
              << " frames hold no point (first: " << empty.front()
              << "): they give no point to learn or classify\n";
  std::vector<KittiFrame> out;
  for (const DatasetFrameFile& f : ds->frames()) {
    KittiFrame k;
    k.file = f;
    if (!poses.empty()) {
      const size_t index = std::stoul(fs::path(f.bin).stem().string());  // checked by DatasetScanLines
      if (index >= poses.size())
        return Status::badInput(poses_path.string() + ": holds " + std::to_string(poses.size()) +
                                " poses, no pose for " + f.bin);
      k.pose = calib.lidarPose(poses[index]);
    }
    out.push_back(k);
  }
  return out;
}

Expected<TerrainParams> loadParams(const std::string& config) {
  if (config.empty()) return TerrainParams{};
  return loadTerrainConfig(config);
}

/// The levelled-to-grid pose of the obstacle grid: the lidar pose's yaw and translation.
Eigen::Isometry3f levelledToGrid(const Eigen::Isometry3d& pose) {
  const Eigen::Matrix3d r = pose.linear();
  Eigen::Isometry3f t = Eigen::Isometry3f::Identity();
  t.linear() = Eigen::AngleAxisf(static_cast<float>(std::atan2(r(1, 0), r(0, 0))), Eigen::Vector3f::UnitZ())
                   .toRotationMatrix();
  t.translation() = pose.translation().cast<float>();
  return t;
}

/// Reads a frame and, when it has a label file, its labels, every id checked to be a class of `map`: the
/// terrain classes and the derived levels would both misread an unknown one. @param classes when given,
/// receives the points' terrain classes (empty for an unlabelled frame).
Expected<DatasetFrame> readFrame(const DatasetFrameFile& f,
                                 const TerrainLabelMap& map = TerrainLabelMap::semanticKitti(),
                                 std::vector<std::optional<TerrainClass>>* classes = nullptr) {
  auto frame = readKittiScan(f.bin);
  if (!frame) return frame.status();
  if (classes) classes->clear();
  if (f.label.empty()) return frame;
  if (Status s = readSemanticKittiLabels(f.label, *frame); !s) return s;
  auto c = map.classesOf(frame->labels, f.label);
  if (!c) return c.status();
  if (classes) *classes = std::move(*c);
  return frame;
}

/// The camera channel of a frame: `semantic_dir`/<frame>.prob (readPointProbabilities), none when the folder
/// is "". @param classes the class count every frame must have (0: set by the first frame read).
Expected<PointProbabilities> readSemantic(const std::string& semantic_dir, const DatasetFrameFile& f,
                                          size_t points, int& classes) {
  if (semantic_dir.empty()) return PointProbabilities{};
  const std::string path = (fs::path(semantic_dir) / (fs::path(f.bin).stem().string() + ".prob")).string();
  auto p = readPointProbabilities(path, points);
  if (!p) return p.status();
  if (classes != 0 && p->classes != classes)
    return Status::badInput(path + ": " + std::to_string(p->classes) +
                            " semantic classes per point, expected " + std::to_string(classes));
  classes = p->classes;
  return p;
}

/// The level features' parameters: the defaults with terrain.yaml's ground planes (as the runtime takes
/// them).
TraversabilityParams levelFeatureParams(const TerrainParams& params) {
  TraversabilityParams p;
  p.ground = params.ground;
  return p;
}

/// Collects the level forest's training points: every frame of a sequence through the terrain map of
/// `forest` (as classify runs it), the labelled frames' points with their derived levels (subsampled per
/// frame to `max_samples`, so that memory stays bounded on long sequences) and, with `semantic_dir`, their
/// camera class probabilities.
Status collectLevelSamples(const std::vector<KittiFrame>& seq, const TerrainParams& params,
                           const TerrainLabelMap& label_map, const TerrainForest& forest, size_t max_samples,
                           const std::string& semantic_dir, int& semantic_classes,
                           TraversabilityTrainingSet& set,
                           std::array<int64_t, kTraversabilityLevelCount>& per_level) {
  TerrainMapper mapper(params.class_map, &forest);
  TraversabilityFeatureExtractor extractor(levelFeatureParams(params));
  TraversabilityFeatures features;
  for (size_t k = 0; k < seq.size(); ++k) {
    const KittiFrame& f = seq[k];
    auto frame = readFrame(f.file, label_map);
    if (!frame) return frame.status();
    mapper.addScan(frame->points, f.pose, static_cast<double>(f.file.stamp_ns) * 1e-9);
    if (f.file.label.empty()) continue;
    auto levels = deriveTraversabilityLabels(frame->points, f.pose, frame->labels, {}, f.file.label);
    if (!levels) return levels.status();
    auto semantic = readSemantic(semantic_dir, f.file, frame->points.size(), semantic_classes);
    if (!semantic) return semantic.status();
    if (Status s = extractor.compute(frame->points, f.pose, &mapper.map(), semantic->values,
                                     semantic->classes, features);
        !s)
      return s;
    TraversabilityTrainingSet one;
    appendTrainingPoints(features, levels->level, std::vector<uint8_t>(frame->points.size(), 1), one);
    subsampleTrainingSet(one, max_samples, k + 1);
    set.semantic_classes = one.semantic_classes;
    set.rows.insert(set.rows.end(), one.rows.begin(), one.rows.end());
    for (TraversabilityLevel l : one.labels) {
      set.labels.push_back(l);
      ++per_level[static_cast<size_t>(l)];
    }
  }
  return Status::ok();
}

/// Level and kerb-band scores of per-point predictions against the derived levels of the labelled frames.
struct LevelScore {
  LevelConfusion confusion;
  int64_t frames = 0, unknown_predictions = 0, kerb = 0, kerb_obstacle_label = 0;
  std::array<int64_t, kTraversabilityLevelCount + 1> kerb_level{};
};

class Terrain3dCommand : public Command {
 public:
  std::string name() const override { return "terrain3d"; }
  std::string description() const override {
    return "3D lidar terrain: train the terrain forest, classify SemanticKITTI scans point by point";
  }

  void setup(CLI::App& sub) override {
    sub.require_subcommand(1);
    train_ = sub.add_subcommand(
        "train", "Train the terrain forest on the labelled cells of SemanticKITTI folders or of bags");
    train_->add_option("--semantickitti", train_dirs_, "SemanticKITTI folder (repeat for several)");
    train_->add_option("--bag", bags_,
                       "instead: a mixed-sensor robot's bag (repeat for several), its clouds labelled by "
                       "--material-map");
    train_->add_option("--robot", robot_, "--bag: the robot YAML (the 3D lidar's mount, terrain_materials)");
    train_->add_option("--cloud-sensor", cloud_sensor_, "--bag: the robot's sensors entry of the 3D lidar");
    train_->add_option("--cloud-topic", cloud_topic_, "--bag: the PointCloud2 topic")->capture_default_str();
    train_->add_option(
        "--material-map", material_map_,
        "--bag: material polygons in the odometry frame (the format of collect --material-map); "
        "each material is the terrain class whose boundary name it is");
    train_->add_option("--config", config_,
                       "terrain.yaml (default: the built-in terrain/config/terrain.yaml)");
    train_->add_option(
        "--terrain-labels", terrain_labels_,
        "--semantickitti: the terrain-class label map (default: SemanticKITTI's, "
        "data/label_maps/semantickitti_terrain.yaml; another data set's ids or dirt need their own)");
    train_->add_option("--out", out_, "forest model file to write")->required();
    train_->add_option("--levels-out", levels_out_,
                       "also train the safe / risky / obstacle forest on the labelled frames' derived levels "
                       "and write it here");
    train_->add_option(
        "--semantic", semantic_,
        "with --levels-out: folder of per-frame camera class probabilities (<frame>.prob, float32, "
        "k per point; doc/terrain3d.md), the level forest's optional channel");
    train_
        ->add_option("--level-samples", level_samples_,
                     "training points of the level forest (uniform seeded subsample; default 40000)")
        ->check(CLI::Range(100, 100000000));
    classify_ = sub.add_subcommand("classify", "Per-point ground / obstacle and terrain class of every scan");
    classify_->add_option("--semantickitti", dir_, "SemanticKITTI folder")->required();
    classify_->add_option("--model", model_,
                          "forest model (terrain3d train): the terrain-adaptive detector; "
                          "without it the basic detector");
    classify_->add_option("--robot", robot_,
                          "robot YAML with terrain_thresholds (default: the paper's Table I)");
    classify_->add_option("--config", config_,
                          "terrain.yaml (default: the built-in terrain/config/terrain.yaml)");
    classify_->add_option("--levels", levels_,
                          "safe / risky / obstacle forest (terrain3d train --levels-out; needs --model): "
                          "adds the `level` column");
    classify_->add_option(
        "--semantic", semantic_,
        "with --levels, for a level forest trained with --semantic: the frames' .prob folder");
    classify_->add_option("--out", out_, "per-point predictions file to write (doc/terrain3d.md)")
        ->required();
    score_ = sub.add_subcommand(
        "score",
        "Score the `level` column against the derived safe / risky / obstacle labels, and the kerb band");
    score_->add_option("--pred", pred_, "per-point predictions (terrain3d classify)")->required();
    score_->add_option("--semantickitti", dir_, "the SemanticKITTI folder they were made from")->required();
  }

  int run(CLI::App&) override {
    if (train_->parsed()) return train();
    return classify_->parsed() ? classify() : score();
  }

 private:
  int train() {
    if (train_dirs_.empty() == bags_.empty())
      return reportStatus(Status::badInput("terrain3d train: give --semantickitti folders or --bag bags"));
    if (!bags_.empty() && (robot_.empty() || cloud_sensor_.empty() || material_map_.empty()))
      return reportStatus(
          Status::badInput("terrain3d train --bag needs --robot, --cloud-sensor and --material-map"));
    if (bags_.empty() && (!robot_.empty() || !cloud_sensor_.empty() || !material_map_.empty() ||
                          train_->count("--cloud-topic") > 0))
      return reportStatus(
          Status::badInput("terrain3d train: --robot, --cloud-sensor, --cloud-topic and --material-map apply "
                           "with --bag only"));
    if (!bags_.empty() && !levels_out_.empty())
      return reportStatus(
          Status::badInput("terrain3d train: --levels-out needs --semantickitti (the derived levels come "
                           "from semantic labels)"));
    PathCheck paths;
    for (const auto& d : train_dirs_) paths.input("--semantickitti", d, InputKind::Folder);
    for (const auto& b : bags_) paths.input("--bag", b, InputKind::FileOrBag);
    paths.input("--config", config_)
        .input("--terrain-labels", terrain_labels_)
        .input("--robot", robot_)
        .input("--material-map", material_map_)
        .input("--semantic", semantic_, InputKind::Folder)
        .output("--out", out_)
        .output("--levels-out", levels_out_);
    if (Status s = paths.check(); !s) return reportStatus(s);
    if (levels_out_.empty() && (train_->count("--level-samples") > 0 || !semantic_.empty()))
      return reportStatus(
          Status::badInput("terrain3d train: --level-samples and --semantic apply with --levels-out only"));
    if (!terrain_labels_.empty()) {
      if (!bags_.empty())
        return reportStatus(
            Status::badInput("terrain3d train: --terrain-labels applies with --semantickitti only"));
      auto map = TerrainLabelMap::load(terrain_labels_);
      if (!map) return reportStatus(map.status());
      // The derived levels read SemanticKITTI's own classes (road, sidewalk, the obstacle classes).
      if (!levels_out_.empty() && map->dataset() != "semantickitti")
        return reportStatus(
            Status::badInput(terrain_labels_ + ": dataset '" + map->dataset() +
                             "': --levels-out derives its levels from SemanticKITTI's classes"));
      loaded_labels_ = std::move(*map);
      label_map_ = &*loaded_labels_;
    }
    auto params = loadParams(config_);
    if (!params) return reportStatus(params.status());
    TrainingSamples ts;
    if (Status s = bags_.empty() ? collectKittiSamples(*params, ts) : collectBagSamples(*params, ts); !s)
      return reportStatus(s);
    std::vector<ForestSample>& samples = ts.samples;
    const auto& per_class = ts.per_class;
    const size_t frames = ts.frames, cells = ts.cells;
    auto forest = TerrainForest::train(samples, params->forest);
    if (!forest) {
      std::string inputs = joinedText(bags_.empty() ? train_dirs_ : bags_);
      if (!bags_.empty()) inputs += " (labelled by " + material_map_ + ")";
      return reportStatus(Status(forest.status().code(), inputs + ": " + forest.status().message()));
    }
    // Both forests are trained before either is written: a failure leaves no model behind.
    std::optional<TraversabilityForest> levels;
    std::string level_summary;
    if (!levels_out_.empty()) {
      auto l = trainLevels(*params, *forest, level_summary);
      if (!l) return reportStatus(l.status());
      levels = std::move(*l);
    }
    if (Status s = saveModels(*forest, levels ? &*levels : nullptr); !s) return reportStatus(s);
    std::cout << "terrain3d train: " << frames << " frames, " << cells << " cell features, " << samples.size()
              << " of them in labelled cells:";
    for (int c = 0; c < kTerrainClassCount; ++c)
      std::cout << " " << terrainClassName(static_cast<TerrainClass>(c)) << " "
                << per_class[static_cast<size_t>(c)];
    std::cout << "\n";
    for (int c = 0; c < kTerrainClassCount; ++c)
      if (per_class[static_cast<size_t>(c)] == 0)
        std::cout << "note: no " << terrainClassName(static_cast<TerrainClass>(c))
                  << " cells in the training data: the forest has no such class"
                  << whyNoCells(static_cast<TerrainClass>(c)) << "\n";
    std::cout << "forest: " << forest->trees() << " trees, deepest " << forest->depth() << ", written to "
              << out_ << "\n";
    if (levels)
      std::cout << level_summary << "level forest: " << levels->trees() << " trees, deepest "
                << levels->depth() << ", written to " << levels_out_ << "\n";
    return kExitOk;
  }

  /// The terrain forest's labelled cell features and what they came from.
  struct TrainingSamples {
    std::vector<ForestSample> samples;
    std::array<size_t, kTerrainClassCount> per_class{};
    size_t frames = 0, cells = 0;
  };

  /// SemanticKITTI folders: every frame registered by its pose, the labelled frames' points label the cells.
  Status collectKittiSamples(const TerrainParams& params, TrainingSamples& ts) const {
    for (const auto& dir : train_dirs_) {
      auto seq = openSequence(dir, true);
      if (!seq) return seq.status();
      // Every frame registered as classify registers it (points accumulate in thin cells over the updates);
      // the labelled frames' points label the cells (doc/terrain3d.md, "Training").
      TerrainMapper mapper(params.class_map, nullptr);
      std::vector<std::vector<CellFeature>> updates;
      const auto collect = [&] {
        ts.cells += mapper.lastFeatures().size();
        updates.push_back(mapper.lastFeatures());
      };
      size_t labelled = 0;
      for (const KittiFrame& f : *seq) {
        std::vector<std::optional<TerrainClass>> labels;
        auto frame = readFrame(f.file, *label_map_, &labels);
        if (!frame) return frame.status();
        labelled += !f.file.label.empty();
        if (mapper.addScan(frame->points, f.pose, static_cast<double>(f.file.stamp_ns) * 1e-9, labels))
          collect();
        ++ts.frames;
      }
      mapper.update(0.0);  // the cells still below min_points at the end stay unused; the rest count
      collect();
      if (labelled == 0) return Status::badInput(dir + ": no labelled frames");
      // Area labels: a cell's labelled points label every feature of that cell.
      for (const LabelledCellFeature& f : labelCellFeatures(updates)) {
        ts.samples.push_back({f.feature.f, f.label});
        ++ts.per_class[static_cast<size_t>(f.label)];
      }
    }
    return Status::ok();
  }

  /// Bags of a mixed-sensor robot: the clouds placed by odometry and the 3D lidar's mount, the points
  /// labelled by the material map (doc/terrain3d.md, "Training from a bag").
  Status collectBagSamples(const TerrainParams& params, TrainingSamples& ts) const {
    auto robot = loadRobotDescription(robot_);
    if (!robot) return robot.status();
    auto mount = cloudSensorMount(robot_, *robot, cloud_sensor_);
    if (!mount) return mount.status();
    auto map = MaterialMap::load(material_map_);
    if (!map) return map.status();
    auto classes = terrainClassesOfMaterials(map->names(), *robot, robot_);
    if (!classes) return classes.status();
    for (size_t m = 0; m < classes->size(); ++m)
      if (!(*classes)[m])
        std::cout << "note: material '" << map->names()[m] << "' of " << material_map_
                  << " names no terrain class (the robot's terrain_materials): its points are not labelled\n";
    SensorLogTopics topics;
    topics.cloud = cloud_topic_;
    for (const std::string& bag : bags_) {
      auto got = collectBagTerrainFeatures(bag, topics, *mount, params.class_map, *map, *classes);
      if (!got) return got.status();
      if (got->labelled_points == 0)
        return Status::badInput(material_map_ + ": labels none of the " + std::to_string(got->placed) +
                                " placed clouds' points of " + bag + " (another frame or another place?)");
      ts.frames += static_cast<size_t>(got->placed);
      for (const auto& u : got->updates) ts.cells += u.size();
      for (const LabelledCellFeature& f : labelCellFeatures(got->updates)) {
        ts.samples.push_back({f.feature.f, f.label});
        ++ts.per_class[static_cast<size_t>(f.label)];
      }
    }
    return Status::ok();
  }

  /// Writes the terrain forest and, when given, the level forest: each first beside its target, then both
  /// renamed into place, so that a failed write replaces neither file. (Only a failed second rename, after
  /// the first succeeded, leaves the new terrain forest beside the old level forest; it is reported.)
  Status saveModels(const TerrainForest& forest, const TraversabilityForest* levels) const {
    const std::string suffix = ".tread-partial-" + std::to_string(::getpid());
    const std::string forest_tmp = out_ + suffix, levels_tmp = levels_out_ + suffix;
    const auto discard = [&] {
      std::error_code ec;
      fs::remove(forest_tmp, ec);
      fs::remove(levels_tmp, ec);
    };
    Status s = forest.save(forest_tmp);
    if (s && levels) s = levels->save(levels_tmp);
    std::error_code ec;
    if (s) fs::rename(forest_tmp, out_, ec);
    if (s && ec) s = Status::ioError(out_ + ": cannot rename the written model into place: " + ec.message());
    if (s && levels) fs::rename(levels_tmp, levels_out_, ec);
    if (s && ec)
      s = Status::ioError(levels_out_ + ": cannot rename the written model into place: " + ec.message());
    if (!s) discard();
    return s;
  }

  /// The level forest on the derived levels of the labelled frames, their terrain classes from `forest`.
  /// @param summary receives the line to print.
  Expected<TraversabilityForest> trainLevels(const TerrainParams& params, const TerrainForest& forest,
                                             std::string& summary) {
    TraversabilityTrainingSet set;
    std::array<int64_t, kTraversabilityLevelCount> per_level{};
    int semantic_classes = 0;
    for (const auto& dir : train_dirs_) {
      auto seq = openSequence(dir, true);
      if (!seq) return seq.status();
      if (Status s = collectLevelSamples(*seq, params, *label_map_, forest, level_samples_, semantic_,
                                         semantic_classes, set, per_level);
          !s)
        return s;
    }
    const size_t collected = set.size();
    subsampleTrainingSet(set, level_samples_, 0);
    auto levels = TraversabilityForest::train(set.rows, set.semantic_classes, set.labels, params.forest);
    if (!levels) {
      return Status(levels.status().code(), joinedText(train_dirs_) + ": " + levels.status().message());
    }
    summary = "level forest: " + std::to_string(collected) + " labelled points (derived levels: safe " +
              std::to_string(per_level[0]) + ", risky " + std::to_string(per_level[1]) + ", obstacle " +
              std::to_string(per_level[2]) + "), trained on " + std::to_string(set.size()) + "\n";
    return levels;
  }

  int classify() {
    PathCheck paths;
    paths.input("--semantickitti", dir_, InputKind::Folder)
        .input("--model", model_)
        .input("--robot", robot_)
        .input("--config", config_)
        .input("--levels", levels_)
        .input("--semantic", semantic_, InputKind::Folder)
        .output("--out", out_);
    if (Status s = paths.check(); !s) return reportStatus(s);
    if (!semantic_.empty() && levels_.empty())
      return reportStatus(Status::badInput("terrain3d classify: --semantic applies with --levels only"));
    if (!levels_.empty() && model_.empty())
      return reportStatus(
          Status::badInput("terrain3d classify: --levels needs --model (the level forest's inputs include "
                           "the terrain classes)"));
    auto params = loadParams(config_);
    if (!params) return reportStatus(params.status());
    TerrainThresholds thresholds;
    if (!robot_.empty()) {
      auto robot = loadRobotDescription(robot_);
      if (!robot) return reportStatus(robot.status());
      thresholds = terrainThresholdsOf(*robot);
    }
    std::optional<TerrainForest> forest;
    if (!model_.empty()) {
      auto f = TerrainForest::load(model_);
      if (!f) return reportStatus(f.status());
      forest = std::move(*f);
    }
    std::optional<TraversabilityForest> level_forest;
    if (!levels_.empty()) {
      auto f = TraversabilityForest::load(levels_);
      if (!f) return reportStatus(f.status());
      if (f->semanticClasses() != 0 && semantic_.empty())
        return reportStatus(Status::badInput(levels_ + ": the level forest takes " +
                                             std::to_string(f->semanticClasses()) +
                                             " semantic probabilities per point: give them with --semantic"));
      if (f->semanticClasses() == 0 && !semantic_.empty())
        return reportStatus(Status::badInput(levels_ + ": the level forest takes no semantic probabilities, "
                                                       "but --semantic was given"));
      level_forest = std::move(*f);
    }
    auto seq = openSequence(dir_, forest.has_value());
    if (!seq) return reportStatus(seq.status());
    AdaptiveObstacleDetector detector(*params, thresholds);
    std::optional<TerrainMapper> mapper;
    if (forest) mapper.emplace(params->class_map, &*forest);
    const TerrainClassMap empty_map(params->class_map);

    BeamTableHeader header;
    header.kind = "predictions";
    header.beam_count = kPointsPerRecord;
    header.columns = {
        {"label", BeamColumnType::U8}, {"score", BeamColumnType::F32}, {"terrain", BeamColumnType::U8}};
    if (level_forest) header.columns.push_back({"level", BeamColumnType::U8});
    header.meta["levels"] = levels_;
    header.meta["method"] = forest ? "terrain3d-adaptive" : "terrain3d-basic";
    header.meta["layout"] = "points";
    header.meta["points_per_record"] = std::to_string(kPointsPerRecord);
    header.meta["input"] = bagPathOf(dir_).string();  // absolute, as classify writes it
    header.meta["model"] = model_;
    header.meta["robot"] = robot_;
    header.meta["config"] = config_;
    // The point count of every frame, so that eval can tell a mismatched folder.
    std::vector<DatasetFrame> frames;
    std::string frame_list;
    for (const KittiFrame& f : *seq) {
      auto frame = readKittiScan(f.file.bin);
      if (!frame) return reportStatus(frame.status());
      frame_list += (frame_list.empty() ? "" : ",") + std::to_string(f.file.stamp_ns) + ":" +
                    std::to_string(frame->points.size());
      frames.push_back(std::move(*frame));
    }
    header.meta["frames"] = frame_list;
    auto writer = BeamTableWriter::create(out_, header);
    if (!writer) return reportStatus(writer.status());
    std::vector<PointObstacle> state;
    std::vector<uint8_t> classes;
    std::vector<float> scores;
    TraversabilityFeatureExtractor extractor(levelFeatureParams(*params));
    TraversabilityFeatures features;
    std::vector<TraversabilityLevel> levels;
    std::array<size_t, kTraversabilityLevelCount + 1> by_level{};
    size_t points = 0, obstacles = 0, unknown = 0, not_finite = 0, updates = 0;
    std::array<size_t, kTerrainClassCount> by_class{};
    for (size_t k = 0; k < seq->size(); ++k) {
      const KittiFrame& f = (*seq)[k];
      const DatasetFrame& frame = frames[k];
      // Offline, the terrain update of a scan comes before its detection (the threads part would let it lag).
      if (mapper)
        updates += mapper->addScan(frame.points, f.pose, static_cast<double>(f.file.stamp_ns) * 1e-9);
      const Eigen::Isometry3f to_grid = levelledToGrid(f.pose);
      detector.process(frame.points, std::nullopt, to_grid);
      detector.pointObstacles(to_grid, mapper ? mapper->map() : empty_map, state, &classes, &scores);
      const size_t n = frame.points.size();
      if (level_forest) {
        int semantic_classes = level_forest->semanticClasses();
        auto semantic = readSemantic(semantic_, f.file, n, semantic_classes);
        if (!semantic) return reportStatus(semantic.status());
        if (Status s = extractor.compute(frame.points, f.pose, &mapper->map(), semantic->values,
                                         semantic->classes, features);
            !s)
          return reportStatus(s);
        if (Status s = level_forest->predict(features, levels); !s) return reportStatus(s);
        for (TraversabilityLevel l : levels) ++by_level[static_cast<size_t>(l)];
      }
      for (size_t r = 0; r * kPointsPerRecord < n; ++r) {
        BeamTableRecord rec;
        rec.stamp_ns = f.file.stamp_ns + static_cast<int64_t>(r);
        rec.columns.assign(header.columns.size(), std::vector<float>(kPointsPerRecord));
        for (size_t b = 0; b < kPointsPerRecord; ++b) {
          const size_t i = r * kPointsPerRecord + b;
          const bool have = i < n;
          const PointObstacle s = have ? state[i] : PointObstacle::Unknown;
          rec.columns[0][b] = static_cast<float>(s == PointObstacle::Obstacle ? PredictedLabel::Obstacle
                                                 : s == PointObstacle::Free   ? PredictedLabel::Traversable
                                                                              : PredictedLabel::Unknown);
          rec.columns[1][b] = have ? scores[i] : std::nanf("");
          rec.columns[2][b] = have ? classes[i] : kNoTerrainClass;
          if (level_forest) rec.columns[3][b] = labelCode(have ? levels[i] : TraversabilityLevel::Unknown);
        }
        if (Status s = writer->append(rec); !s) return reportStatus(s);
      }
      points += n;
      for (size_t i = 0; i < n; ++i) {
        obstacles += state[i] == PointObstacle::Obstacle;
        unknown += state[i] == PointObstacle::Unknown;
        not_finite += !frame.points[i].xyz.allFinite();  // a faulty point: unknown, counted here
        if (classes[i] != kNoTerrainClass) ++by_class[classes[i]];
      }
    }
    if (Status s = writer->close(); !s) return reportStatus(s);
    std::cout << "terrain3d classify (" << header.meta["method"] << "): " << seq->size() << " frames, "
              << points << " points: " << obstacles << " obstacle, " << points - obstacles - unknown
              << " ground, " << unknown << " unknown (" << not_finite << " of them not a finite point)";
    if (mapper) {
      std::cout << "; " << updates << " terrain updates; points by terrain class:";
      for (int c = 0; c < kTerrainClassCount; ++c)
        std::cout << " " << terrainClassName(static_cast<TerrainClass>(c)) << " "
                  << by_class[static_cast<size_t>(c)];
    }
    if (level_forest)
      std::cout << "; levels: safe " << by_level[0] << ", risky " << by_level[1] << ", obstacle "
                << by_level[2] << ", unknown " << by_level[3];
    std::cout << "\nwritten to " << out_ << "\n";
    return kExitOk;
  }

  int score() {
    PathCheck paths;
    paths.input("--pred", pred_).input("--semantickitti", dir_, InputKind::Folder);
    if (Status s = paths.check(); !s) return reportStatus(s);
    auto pred = readPredictions(pred_);
    if (!pred) return reportStatus(pred.status());
    if (!pred->has_level || pred->beam_count != kPointsPerRecord)
      return reportStatus(Status::badInput(
          pred_ + ": not per-point predictions with a `level` column (terrain3d classify --levels)"));
    // The folder classified, when it still exists, must be this one: a copy with the same point counts but
    // other points (a damaged or edited copy) would otherwise be scored against the original's predictions.
    if (const auto input = pred->meta.find("input"); input != pred->meta.end()) {
      std::error_code ec;
      if (fs::exists(input->second, ec) && !fs::equivalent(input->second, dir_, ec))
        return reportStatus(Status::badInput(pred_ + ": predictions of " + input->second + ", not of " +
                                             dir_ + " (made from another folder)"));
    }
    auto seq = openSequence(dir_, false);
    if (!seq) return reportStatus(seq.status());
    LevelScore score;
    for (const KittiFrame& f : *seq) {
      if (f.file.label.empty()) continue;
      auto frame = readFrame(f.file);
      if (!frame) return reportStatus(frame.status());
      if (Status s = scoreFrame(*pred, f, *frame, score); !s) return reportStatus(s);
    }
    if (score.frames == 0) return reportStatus(Status::badInput(dir_ + ": no labelled frames"));
    std::cout << "terrain3d score: " << score.frames << " labelled frames, derived levels (doc/terrain3d.md, "
              << "\"Derived labels\") against " << pred_ << "; " << score.unknown_predictions
              << " labelled points without a predicted level\n"
              << score.confusion.text() << "kerb band: " << score.kerb << " points; label obstacle "
              << score.kerb_obstacle_label << "; level safe " << score.kerb_level[0] << ", risky "
              << score.kerb_level[1] << ", obstacle " << score.kerb_level[2] << ", unknown "
              << score.kerb_level[3] << "\n";
    return kExitOk;
  }

  /// Adds one labelled frame: its points' records (stamp + r for r = 0, 1, ...) against its derived levels.
  Status scoreFrame(const Predictions& pred, const KittiFrame& f, const DatasetFrame& frame,
                    LevelScore& score) {
    auto truth = deriveTraversabilityLabels(frame.points, f.pose, frame.labels, {}, f.file.label);
    if (!truth) return truth.status();
    const size_t n = frame.points.size();
    // The frames entry (stamp:points, comma-separated) tells a folder whose scans differ.
    const auto frames = pred.meta.find("frames");
    const std::string entry = std::to_string(f.file.stamp_ns) + ":" + std::to_string(n);
    if (frames == pred.meta.end() ||
        ("," + frames->second + ",").find("," + entry + ",") == std::string::npos)
      return Status::badInput(pred_ + ": its frames do not list " + f.file.bin + " with " +
                              std::to_string(n) + " points: made from another folder?");
    for (size_t r = 0; r * kPointsPerRecord < n; ++r) {
      const int k = pred.find(f.file.stamp_ns + static_cast<int64_t>(r));
      if (k < 0)
        return Status::badInput(pred_ + ": no predictions for " + f.file.bin + " (record " +
                                std::to_string(r) + "): made from another folder?");
      const PredictionScan& scan = pred.scans[static_cast<size_t>(k)];
      for (size_t b = 0; b < kPointsPerRecord && r * kPointsPerRecord + b < n; ++b) {
        const size_t i = r * kPointsPerRecord + b;
        const uint8_t p = std::min<uint8_t>(scan.level[b], labelCode(TraversabilityLevel::Unknown));
        if (truth->kerb_band[i]) {
          ++score.kerb;
          score.kerb_obstacle_label += scan.label[b] == labelCode(PredictedLabel::Obstacle);
          ++score.kerb_level[p];
        }
        const TraversabilityLevel t = truth->level[i];
        if (t == TraversabilityLevel::Unknown) continue;
        if (p == labelCode(TraversabilityLevel::Unknown)) {
          ++score.unknown_predictions;
          continue;
        }
        ++score.confusion.counts[static_cast<size_t>(t)][p];
      }
    }
    ++score.frames;
    return Status::ok();
  }

  CLI::App* train_ = nullptr;
  CLI::App* classify_ = nullptr;
  CLI::App* score_ = nullptr;
  std::vector<std::string> train_dirs_;
  std::string dir_, model_, robot_, config_, out_, levels_out_, levels_, pred_, cloud_sensor_, material_map_;
  std::string cloud_topic_ = "/points";
  std::string semantic_;  ///< --semantic: the camera channel's folder of .prob files
  /// Why a class has no training cells, when the label map is the reason ("" otherwise).
  std::string whyNoCells(TerrainClass c) const {
    if (!bags_.empty() || !label_map_->idsOf(c).empty()) return "";
    const bool built_in = label_map_ == &TerrainLabelMap::semanticKitti();
    return " (" + label_map_->source() + " gives no label id for that class" +
           (built_in ? ": KITTI sequence 00 holds no dirt)" : ")");
  }

  std::string terrain_labels_;  ///< --terrain-labels: the terrain-class label map ("": SemanticKITTI's)
  std::optional<TerrainLabelMap> loaded_labels_;
  const TerrainLabelMap* label_map_ = &TerrainLabelMap::semanticKitti();
  std::vector<std::string> bags_;
  size_t level_samples_ = 40000;
};

const bool terrain3d_registered = registerCommand([] { return std::make_unique<Terrain3dCommand>(); });

}  // namespace
}  // namespace tread::app
