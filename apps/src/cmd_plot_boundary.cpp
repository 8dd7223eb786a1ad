// tread plot-boundary: the SVDD paper's Fig. 9, training samples and decision boundaries of one or more
// terrains in the feature plane (doc/svdd.md).
#include <iostream>
#include <set>

#include "BoundaryInputs.hpp"
#include "Command.hpp"
#include "tread/io/OutputPath.hpp"
#include "tread/io/SamplesFile.hpp"
#include "tread/svdd/BoundaryPlot.hpp"

namespace tread::app {
namespace {

class PlotBoundaryCommand : public Command {
 public:
  std::string name() const override { return "plot-boundary"; }
  std::string description() const override {
    return "Draw stored boundaries and their samples in the feature plane (PNG, like the SVDD paper's Fig. "
           "9)";
  }
  void setup(CLI::App& sub) override {
    sub.add_option("--store", store_, "boundary store folder")->required();
    rs_.addOptions(sub);
    sub.add_option("--terrain", terrains_, "terrains to overlay")->required()->expected(1, -1);
    sub.add_option("--out", out_, "PNG to write")->required();
    sub.add_option("--samples", samples_, "samples file to draw (default: none)");
    sub.add_option("--model", model_, "moving or single_scan")
        ->check(CLI::IsMember({"moving", "single_scan"}))
        ->capture_default_str();
  }
  int run(CLI::App&) override {
    // Every input and the output, before anything is opened or written (io/OutputPath.hpp).
    PathCheck paths;
    paths.input("--store", store_, InputKind::Folder)
        .input("--robot", rs_.robot)
        .input("--sensor", rs_.sensor)
        .input("--samples", samples_)
        .output("--out", out_)
        .extension("--out", out_, ".png", "a PNG image");
    if (Status s = paths.check(); !s) return reportStatus(s);
    // A terrain twice would draw one boundary twice, under two legend entries of the same name.
    for (std::set<std::string> seen; const std::string& t : terrains_)
      if (!seen.insert(t).second)
        return reportStatus(Status::badInput("--terrain: " + t + " is given twice"));
    auto rs = loadRobotSensorOptions(rs_);
    if (!rs) return reportStatus(rs.status());
    if (Status s = checkRobotNamedFiles(paths, rs_, *rs); !s) return reportStatus(s);
    auto store = BoundaryStore::open(store_, false);
    if (!store) return reportStatus(store.status());
    const BoundaryKind kind = model_ == "moving" ? BoundaryKind::Moving : BoundaryKind::SingleScan;
    std::vector<Boundary> boundaries;
    for (const std::string& t : terrains_) {
      auto key = boundaryKeyOf(*rs, t);
      if (!key) return reportStatus(key.status());
      auto dir = store->currentDir(*key);
      if (!dir) return reportStatus(dir.status());
      BoundaryExpectations expect;
      expect.beam_count = rs->sensor.beamCount();
      expect.angle_min = rs->sensor.angleMin();
      expect.angle_increment = rs->sensor.angleIncrement();
      auto b = Boundary::load(*dir, *key, expect);
      if (!b) return reportStatus(b.status());
      boundaries.push_back(std::move(*b));
    }
    std::vector<BoundaryPlotLayer> layers;
    for (size_t i = 0; i < boundaries.size(); ++i) layers.push_back({terrains_[i], &boundaries[i]});
    std::vector<BeamFeatureRow> rows;
    if (!samples_.empty()) {
      auto set = readSamplesFile(samples_);
      if (!set) return reportStatus(set.status());
      // Samples of another robot, sensor or feature configuration would be drawn in another feature space.
      auto key = boundaryKeyOf(*rs, terrains_.front());
      if (!key) return reportStatus(key.status());
      if (Status s = checkSamplesMatch(set->header, *key, rs->sensor, samples_); !s) return reportStatus(s);
      if (set->header.feature_config_hash != boundaries.front().manifest().feature_config_hash)
        return reportStatus(Status::badInput(samples_ + ": samples of feature configuration " +
                                             set->header.feature_config_hash + ", the boundary's is " +
                                             boundaries.front().manifest().feature_config_hash));
      for (const Sample& s : set->samples)
        if (kind == BoundaryKind::SingleScan || s.d_valid) rows.push_back(s.features);
    }
    if (Status s = plotBoundaries(out_, layers, kind, rows); !s) return reportStatus(s);
    std::cout << "wrote " << out_ << " (" << layers.size() << " boundar" << (layers.size() == 1 ? "y" : "ies")
              << ", " << rows.size() << " samples)\n";
    return kExitOk;
  }

 private:
  std::string store_, out_, samples_, model_ = "moving";
  RobotSensorOptions rs_;
  std::vector<std::string> terrains_;
};

const bool plot_boundary_registered = registerCommand([] { return std::make_unique<PlotBoundaryCommand>(); });

}  // namespace
}  // namespace tread::app
