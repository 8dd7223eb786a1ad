// tread simulate: a scene YAML into a ROS 2 bag with per-beam ground truth (doc/simulator.md).
#include <iostream>

#include "Command.hpp"
#include "OptionChecks.hpp"
#include "tread/io/JsonWriter.hpp"
#include "tread/io/OutputPath.hpp"
#include "tread/sim/Scene.hpp"
#include "tread/sim/Simulator.hpp"

namespace {

class SimulateCommand : public tread::app::Command {
 public:
  std::string name() const override { return "simulate"; }
  std::string description() const override {
    return "Simulate a tilted 2D lidar on a moving robot: SCENE.yaml -> ROS 2 bag (/scan, /odom, /imu, /tf) "
           "plus BAG/truth/";
  }
  void setup(CLI::App& sub) override {
    sub.add_option("--scene", scene_, "scene YAML (doc/simulator.md)")->required();
    sub.add_option("--out", out_, "bag folder to create (must not exist)")->required();
    sub.add_option("--path", path_,
                   "drive file: replaces the scene's path (its `path:` block: yaw_rate, waypoints), e.g. a "
                   "training drive of data/drives/");
    sub.add_option("--seed", seed_, "noise seed; same scene and seed give a byte-identical bag")
        ->check(tread::app::unsigned64())
        ->capture_default_str();
    sub.add_option("--storage", storage_, "bag storage: db3 or mcap")
        ->check(CLI::IsMember({"db3", "mcap"}))
        ->capture_default_str();
    sub.add_flag("--json", json_, "print a JSON summary on stdout");
  }
  int run(CLI::App&) override {
    // The scene and the bag folder before anything is opened or written (io/OutputPath.hpp).
    tread::PathCheck paths;
    paths.input("--scene", scene_).input("--path", path_).output("--out", out_, tread::OutputKind::NewFolder);
    if (tread::Status s = paths.check(); !s) return tread::app::reportStatus(s);
    auto scene = tread::loadScene(scene_);
    if (!scene) return tread::app::reportStatus(scene.status());
    if (!path_.empty())
      if (tread::Status s = tread::loadScenePath(path_, *scene); !s.isOk())
        return tread::app::reportStatus(s);
    const tread::BagStorage storage =
        storage_ == "mcap" ? tread::BagStorage::Mcap : tread::BagStorage::Sqlite3;
    int64_t frames = 0, clouds = 0;
    int beams = 0;
    {
      tread::Simulator probe(*scene, seed_);
      frames = probe.frameCount();
      beams = probe.sensor().beamCount();
      clouds = probe.cloudCount();
    }
    if (tread::Status s = tread::writeSimulation(*scene, seed_, out_, storage); !s.isOk())
      return tread::app::reportStatus(s);
    if (json_) {
      tread::JsonWriter j;
      j.beginObject()
          .field("scene", scene->name)
          .field("bag", out_)
          .field("scans", static_cast<int64_t>(frames))
          .field("beams", beams)
          .field("clouds", clouds)
          .field("seed", static_cast<size_t>(seed_))
          .field("storage", storage_)
          .endObject();
      std::cout << j.str() << "\n";
    } else {
      std::cout << "simulated " << frames << " scans of " << beams << " beams";
      if (scene->lidar3d) std::cout << " and " << clouds << " 3D lidar turns on " << scene->lidar3d->topic;
      std::cout << " from " << scene_ << " into " << out_ << "\n";
    }
    return tread::app::kExitOk;
  }

 private:
  std::string path_;
  std::string scene_, out_, storage_ = "db3";
  uint64_t seed_ = 1;
  bool json_ = false;
};

const bool simulate_registered =
    tread::app::registerCommand([] { return std::make_unique<SimulateCommand>(); });

}  // namespace
