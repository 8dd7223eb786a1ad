// tread terrain3d train | classify: the terrain-class map and the terrain-adaptive 3D obstacle detection on
// SemanticKITTI folders (doc/terrain3d.md). `train` fits the terrain forest to the labelled cells of the
// labelled frames; `classify` runs registration, the terrain map (with --model) and the obstacle detection on
// every frame and writes per-point predictions that `tread eval` scores.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>

#include "Command.hpp"
#include "tread/core/Labels.hpp"
#include "tread/eval/DatasetScanLines.hpp"
#include "tread/eval/TruthLoader.hpp"
#include "tread/io/BeamTableFile.hpp"
#include "tread/io/DescriptionYaml.hpp"
#include "tread/io/KittiOdometry.hpp"
#include "tread/io/OutputPath.hpp"
#include "tread/io/PointDatasets.hpp"
#include "tread/terrain/AdaptiveObstacleDetector.hpp"
#include "tread/terrain/TerrainClassMap.hpp"
#include "tread/terrain/TerrainConfigFile.hpp"
#include "tread/terrain/TerrainForest.hpp"
#include "tread/terrain/TerrainTraining.hpp"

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

class Terrain3dCommand : public Command {
 public:
  std::string name() const override { return "terrain3d"; }
  std::string description() const override {
    return "3D lidar terrain: train the terrain forest, classify SemanticKITTI scans point by point";
  }

  void setup(CLI::App& sub) override {
    sub.require_subcommand(1);
    train_ = sub.add_subcommand("train",
                                "Train the terrain forest on the labelled cells of SemanticKITTI folders");
    train_->add_option("--semantickitti", train_dirs_, "SemanticKITTI folder (repeat for several)")
        ->required();
    train_->add_option("--config", config_,
                       "terrain.yaml (default: the built-in terrain/config/terrain.yaml)");
    train_->add_option("--out", out_, "forest model file to write")->required();
    classify_ = sub.add_subcommand("classify", "Per-point ground / obstacle and terrain class of every scan");
    classify_->add_option("--semantickitti", dir_, "SemanticKITTI folder")->required();
    classify_->add_option("--model", model_,
                          "forest model (terrain3d train): the terrain-adaptive detector; "
                          "without it the basic detector");
    classify_->add_option("--robot", robot_,
                          "robot YAML with terrain_thresholds (default: the paper's Table I)");
    classify_->add_option("--config", config_,
                          "terrain.yaml (default: the built-in terrain/config/terrain.yaml)");
    classify_->add_option("--out", out_, "per-point predictions file to write (doc/terrain3d.md)")
        ->required();
  }

  int run(CLI::App&) override { return train_->parsed() ? train() : classify(); }

 private:
  int train() {
    PathCheck paths;
    for (const auto& d : train_dirs_) paths.input("--semantickitti", d, InputKind::Folder);
    paths.input("--config", config_).output("--out", out_);
    if (Status s = paths.check(); !s) return reportStatus(s);
    auto params = loadParams(config_);
    if (!params) return reportStatus(params.status());
    std::vector<ForestSample> samples;
    std::array<size_t, kTerrainClassCount> per_class{};
    size_t frames = 0, cells = 0;
    for (const auto& dir : train_dirs_) {
      auto seq = openSequence(dir, true);
      if (!seq) return reportStatus(seq.status());
      // Every frame registered as classify registers it (points accumulate in thin cells over the updates);
      // the labelled frames' points label the cells (doc/terrain3d.md, "Training").
      TerrainMapper mapper(params->class_map, nullptr);
      std::vector<std::vector<CellFeature>> updates;
      const auto collect = [&] {
        cells += mapper.lastFeatures().size();
        updates.push_back(mapper.lastFeatures());
      };
      size_t labelled = 0;
      for (const KittiFrame& f : *seq) {
        auto frame = readKittiScan(f.file.bin);
        if (!frame) return reportStatus(frame.status());
        std::vector<std::optional<TerrainClass>> labels;
        if (!f.file.label.empty()) {
          if (Status s = readSemanticKittiLabels(f.file.label, *frame); !s) return reportStatus(s);
          auto l = semanticKittiTerrainClasses(frame->labels, f.file.label);
          if (!l) return reportStatus(l.status());
          labels = std::move(*l);
          ++labelled;
        }
        if (mapper.addScan(frame->points, f.pose, static_cast<double>(f.file.stamp_ns) * 1e-9, labels))
          collect();
        ++frames;
      }
      mapper.update(0.0);  // the cells still below min_points at the end stay unused; the rest count
      collect();
      if (labelled == 0) return reportStatus(Status::badInput(dir + ": no labelled frames"));
      // Area labels: a cell's labelled points label every feature of that cell.
      for (const LabelledCellFeature& f : labelCellFeatures(updates)) {
        samples.push_back({f.feature.f, f.label});
        ++per_class[static_cast<size_t>(f.label)];
      }
    }
    auto forest = TerrainForest::train(samples, params->forest);
    if (!forest) return reportStatus(forest.status());
    if (Status s = forest->save(out_); !s) return reportStatus(s);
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
                  << (c == static_cast<int>(TerrainClass::Dirt) ? " (KITTI sequence 00 holds no dirt)" : "")
                  << "\n";
    std::cout << "forest: " << forest->trees() << " trees, deepest " << forest->depth() << ", written to "
              << out_ << "\n";
    return kExitOk;
  }

  int classify() {
    PathCheck paths;
    paths.input("--semantickitti", dir_, InputKind::Folder)
        .input("--model", model_)
        .input("--robot", robot_)
        .input("--config", config_)
        .output("--out", out_);
    if (Status s = paths.check(); !s) return reportStatus(s);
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
    header.meta["method"] = forest ? "terrain3d-adaptive" : "terrain3d-basic";
    header.meta["layout"] = "points";
    header.meta["points_per_record"] = std::to_string(kPointsPerRecord);
    header.meta["input"] = dir_;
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
    size_t points = 0, obstacles = 0, unknown = 0, updates = 0;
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
      for (size_t r = 0; r * kPointsPerRecord < n; ++r) {
        BeamTableRecord rec;
        rec.stamp_ns = f.file.stamp_ns + static_cast<int64_t>(r);
        rec.columns.assign(3, std::vector<float>(kPointsPerRecord));
        for (size_t b = 0; b < kPointsPerRecord; ++b) {
          const size_t i = r * kPointsPerRecord + b;
          const bool have = i < n;
          const PointObstacle s = have ? state[i] : PointObstacle::Unknown;
          rec.columns[0][b] = static_cast<float>(s == PointObstacle::Obstacle ? PredictedLabel::Obstacle
                                                 : s == PointObstacle::Free   ? PredictedLabel::Traversable
                                                                              : PredictedLabel::Unknown);
          rec.columns[1][b] = have ? scores[i] : std::nanf("");
          rec.columns[2][b] = have ? classes[i] : kNoTerrainClass;
        }
        if (Status s = writer->append(rec); !s) return reportStatus(s);
      }
      points += n;
      for (size_t i = 0; i < n; ++i) {
        obstacles += state[i] == PointObstacle::Obstacle;
        unknown += state[i] == PointObstacle::Unknown;
        if (classes[i] != kNoTerrainClass) ++by_class[classes[i]];
      }
    }
    if (Status s = writer->close(); !s) return reportStatus(s);
    std::cout << "terrain3d classify (" << header.meta["method"] << "): " << seq->size() << " frames, "
              << points << " points: " << obstacles << " obstacle, " << points - obstacles - unknown
              << " ground, " << unknown << " unknown";
    if (mapper) {
      std::cout << "; " << updates << " terrain updates; points by terrain class:";
      for (int c = 0; c < kTerrainClassCount; ++c)
        std::cout << " " << terrainClassName(static_cast<TerrainClass>(c)) << " "
                  << by_class[static_cast<size_t>(c)];
    }
    std::cout << "\nwritten to " << out_ << "\n";
    return kExitOk;
  }

  CLI::App* train_ = nullptr;
  CLI::App* classify_ = nullptr;
  std::vector<std::string> train_dirs_;
  std::string dir_, model_, robot_, config_, out_;
};

const bool registered = registerCommand([] { return std::make_unique<Terrain3dCommand>(); });

}  // namespace
}  // namespace tread::app
