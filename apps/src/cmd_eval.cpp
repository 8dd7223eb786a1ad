// tread eval: scores predictions files against ground truth, side by side (doc/eval.md).
#include <filesystem>
#include <iostream>

#include "Command.hpp"
#include "tread/eval/EvalReport.hpp"
#include "tread/eval/Evaluator.hpp"
#include "tread/eval/GridEvaluator.hpp"
#include "tread/eval/GridTruth.hpp"
#include "tread/eval/LabelMap.hpp"
#include "tread/eval/TruthLoader.hpp"
#include "tread/io/AtomicFile.hpp"
#include "tread/io/Bag.hpp"
#include "tread/io/BeamTableFile.hpp"
#include "tread/io/DescriptionYaml.hpp"
#include "tread/io/OutputPath.hpp"
#include "tread/io/PredictionsFile.hpp"
#include "tread/io/StagedFolder.hpp"

namespace tread::app {
namespace {

/// The simulator's stamps start at the same epoch for every seed, so predictions or a grid of another drive
/// of the same scene line up with a truth by stamp: compare the bag they were classified from (`input`, when
/// it still exists) with the truth's bag. @param what "predictions" or "grid", for the message.
/// @param truth_dir the truth folder or its bag.
Status checkInputIsTruthBag(const std::string& input, const std::string& file, const std::string& what,
                            const std::string& truth_dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (input.empty() || !fs::exists(input, ec)) return Status::ok();
  const fs::path truth = withoutTrailingSeparator(fs::absolute(truth_dir, ec).lexically_normal());
  const fs::path bag =
      truth.filename() == "truth" || fs::exists(truth / "labels.tbt", ec) ? truth.parent_path() : truth;
  if (fs::equivalent(input, bag, ec) || fs::equivalent(input, truth, ec)) return Status::ok();
  // A copy of the drive (the bag or its truth folder moved or copied elsewhere) is the same drive: the
  // simulator's truth says which (scene, seed, sensor, robot) in its meta.
  const fs::path truth_labels =
      fs::exists(truth / "labels.tbt", ec) ? truth / "labels.tbt" : truth / "truth/labels.tbt";
  auto given = readBeamTableHeader(truth_labels.string());
  auto of_input = readBeamTableHeader((fs::path(input) / "truth/labels.tbt").string());
  if (given && of_input && !given->meta.empty() && given->meta == of_input->meta) return Status::ok();
  return Status::badInput(file + ": " + what + " of " + input + ", not of the truth's bag " + bag.string());
}

Status checkPredictionsOfTruthBag(const Predictions& pred, const std::string& pred_file,
                                  const std::string& truth_dir) {
  const auto input = pred.meta.find("input");
  return checkInputIsTruthBag(input == pred.meta.end() ? "" : input->second, pred_file, "predictions",
                              truth_dir);
}

/// A classified bag names the bag it was classified from in its metadata's custom_data (`tread.input`,
/// written by `tread classify --map-out`; absent in bags written before, which are not checked).
Status checkGridOfTruthBag(const BagReader& reader, const std::string& grid_bag,
                           const std::string& truth_dir) {
  const BagCustomData& custom = reader.customData();
  const auto input = custom.find("tread.input");
  return checkInputIsTruthBag(input == custom.end() ? "" : input->second, grid_bag, "grid", truth_dir);
}

class EvalCommand : public Command {
 public:
  std::string name() const override { return "eval"; }
  std::string description() const override {
    return "Precision, recall, specificity (traversable = positive), coverage, per obstacle type and height, "
           "ROC/AUC; with --grid, object detection before the stopping distance and false-occupied cells";
  }

  void setup(CLI::App& sub) override {
    sub.add_option(
        "--pred", preds_,
        "Predictions file (repeat for side-by-side columns); with --grid, the single-scan labels of "
        "each grid, in the same order");
    sub.add_option(
        "--grid", grids_,
        "Classified bag (`classify --map-out DIR`: DIR/classified) to score against the simulator's "
        "objects (repeat for side-by-side columns; doc/eval.md, \"Grid evaluation\")");
    sub.add_option("--robot", robot_,
                   "--grid: robot YAML whose footprint and stopping figures to use (default: the truth's "
                   "objects.yaml robot)");
    sub.add_flag("--at-max-speed", at_max_speed_,
                 "--grid: stopping distance at the robot's max_speed instead of its true speed");
    sub.add_option(
           "--truth", truth_,
           "Simulator truth folder (BAG/truth or BAG) or a labelled dataset folder (with --label-map)")
        ->required();
    sub.add_option("--label-map", label_map_, "Label-map YAML for a real dataset (data/label_maps/)");
    sub.add_flag("--json", json_stdout_, "Print the figures as JSON on stdout instead of the text tables");
    sub.add_option("--json-out", json_, "Also write the figures as JSON to this file");
    sub.add_option("--roc", roc_, "Write the ROC curves of the scored predictions as a PNG");
  }

  int run(CLI::App&) override {
    if (!grids_.empty()) return runGrid();
    if (preds_.empty()) return reportStatus(Status::badInput("eval: give --pred PRED (or --grid BAG)"));
    if (!robot_.empty() || at_max_speed_)
      return reportStatus(Status::badInput("eval: --robot and --at-max-speed apply to --grid only"));
    // Every input and both outputs, before anything is opened or written (io/OutputPath.hpp).
    PathCheck paths;
    for (const auto& p : preds_) paths.input("--pred", p);
    paths.input("--truth", truth_, InputKind::Folder)
        .input("--label-map", label_map_)
        .output("--json-out", json_)
        .output("--roc", roc_)
        .extension("--roc", roc_, ".png", "a PNG image");
    if (Status s = paths.check(); !s) return reportStatus(s);
    // Per-point predictions of a 3D dataset (`layout: points`, doc/terrain3d.md) are scored point by point.
    std::vector<Predictions> preds;
    for (const auto& p : preds_) {
      auto pred = readPredictions(p);
      if (!pred) return reportStatus(pred.status());
      preds.push_back(std::move(*pred));
    }
    const bool points = isPointLayout(preds.front().meta);
    for (size_t k = 1; k < preds.size(); ++k)
      if (isPointLayout(preds[k].meta) != points)
        return reportStatus(Status::badInput(preds_[k] + ": per-point and per-beam predictions (" +
                                             preds_[0] + ") cannot be scored together"));
    Expected<TruthSet> truth = Status::internal("no truth");
    if (!label_map_.empty()) {
      auto map = LabelMap::load(label_map_);
      if (!map) return reportStatus(map.status());
      truth = points ? loadDatasetPointTruth(truth_, *map, preds.front().meta["frames"])
                     : loadDatasetTruth(truth_, *map);
    } else if (points) {
      return reportStatus(Status::badInput(preds_[0] + ": per-point predictions need --label-map"));
    } else if (isSimTruthFolder(truth_)) {
      for (size_t k = 0; k < preds.size(); ++k)
        if (Status s = checkPredictionsOfTruthBag(preds[k], preds_[k], truth_); !s) return reportStatus(s);
      truth = loadSimTruth(truth_);
    } else {
      return reportStatus(
          Status::badInput(truth_ + ": not a simulator truth folder (no labels.tbt or truth/labels.tbt); a "
                                    "labelled dataset needs --label-map"));
    }
    if (!truth) return reportStatus(truth.status());
    std::vector<EvalResult> results;
    for (size_t k = 0; k < preds.size(); ++k) {
      const std::string& p = preds_[k];
      if (points && preds[k].meta["frames"] != preds.front().meta["frames"])
        return reportStatus(Status::badInput(p + ": holds other frames than " + preds_[0]));
      auto r = Evaluator::evaluate(preds[k], p, *truth);
      if (!r) return reportStatus(r.status());
      results.push_back(std::move(*r));
    }
    // Same method twice (baseline at two k, say): tell the columns apart by file.
    for (size_t a = 0; a < results.size(); ++a)
      for (size_t b = 0; b < results.size(); ++b)
        if (a != b && results[a].name == results[b].name) {
          for (auto& r : results) r.name = std::filesystem::path(r.pred_file).filename().string();
          a = results.size();
          break;
        }
    const EvalReport report(*truth, results);
    if (!roc_.empty()) {
      std::vector<RocCurve> curves;
      std::vector<std::string> names;
      for (const auto& r : report.results())
        if (r.roc && r.roc->points().size() > 1) {
          curves.push_back(*r.roc);
          names.push_back(r.name);
        }
      if (curves.empty())
        return reportStatus(
            Status::badInput(roc_ + ": no predictions carry scores on both classes, no ROC to draw"));
      if (Status s = writeRocPng(roc_, curves, names); !s.isOk()) return reportStatus(s);
    }
    if (!json_.empty())
      if (Status s = writeFileAtomic(json_, report.json()); !s.isOk()) return reportStatus(s);
    if (json_stdout_)
      std::cout << report.json() << "\n";
    else
      std::cout << report.text();
    return kExitOk;
  }

 private:
  // tread eval --grid: the published grids (and single-scan labels) against truth/objects.yaml.
  int runGrid() {
    PathCheck paths;
    for (const auto& g : grids_) paths.input("--grid", g, InputKind::Folder);
    for (const auto& p : preds_) paths.input("--pred", p);
    paths.input("--truth", truth_, InputKind::Folder).input("--robot", robot_).output("--json-out", json_);
    if (Status s = paths.check(); !s) return reportStatus(s);
    if (!label_map_.empty() || !roc_.empty())
      return reportStatus(Status::badInput("eval: --label-map and --roc do not apply to --grid"));
    if (!preds_.empty() && preds_.size() != grids_.size())
      return reportStatus(Status::badInput("eval: " + std::to_string(preds_.size()) + " --pred for " +
                                           std::to_string(grids_.size()) +
                                           " --grid; give one predictions file per grid, or none"));
    auto truth = loadGridTruth(truth_);
    if (!truth) return reportStatus(truth.status());
    if (!robot_.empty()) {
      auto robot = loadRobotDescription(robot_);
      if (!robot) return reportStatus(robot.status());
      truth->robot = *robot;
    }
    GridEvaluatorParams params;
    params.stop_at_max_speed = at_max_speed_;
    std::vector<GridEvaluation> results;
    for (size_t k = 0; k < grids_.size(); ++k) {
      GridEvaluator evaluator(*truth, params);
      // Opened once: its metadata says which drive it is, checked before its grids are read.
      auto reader = BagReader::open(grids_[k]);
      if (!reader) return reportStatus(reader.status());
      if (Status s = checkGridOfTruthBag(**reader, grids_[k], truth->dir); !s) return reportStatus(s);
      if (Status s = evaluator.addBag(**reader, grids_[k]); !s.isOk()) return reportStatus(s);
      std::string name = std::filesystem::path(grids_[k]).lexically_normal().string();
      if (!preds_.empty()) {
        auto pred = readPredictions(preds_[k]);
        if (!pred) return reportStatus(pred.status());
        if (Status s = checkPredictionsOfTruthBag(*pred, preds_[k], truth->dir); !s) return reportStatus(s);
        if (Status s = evaluator.addPredictions(*pred, preds_[k]); !s.isOk()) return reportStatus(s);
        if (auto m = pred->meta.find("method"); m != pred->meta.end()) name = m->second;
      }
      results.push_back(evaluator.result(name));
    }
    for (size_t a = 0; a < results.size(); ++a)
      for (size_t b = a + 1; b < results.size(); ++b)
        if (results[a].name == results[b].name)
          for (size_t k = 0; k < results.size(); ++k) results[k].name = grids_[k];
    const std::string json = gridEvaluationJson(results, *truth, params);
    if (!json_.empty())
      if (Status s = writeFileAtomic(json_, json + "\n"); !s.isOk()) return reportStatus(s);
    if (json_stdout_)
      std::cout << json << "\n";
    else
      std::cout << gridEvaluationText(results, *truth, params);
    return kExitOk;
  }

  std::vector<std::string> grids_;
  std::string robot_;
  bool at_max_speed_ = false;
  std::vector<std::string> preds_;
  std::string truth_, label_map_, json_, roc_;
  bool json_stdout_ = false;
};

const bool eval_registered = registerCommand([] { return std::make_unique<EvalCommand>(); });

}  // namespace
}  // namespace tread::app
