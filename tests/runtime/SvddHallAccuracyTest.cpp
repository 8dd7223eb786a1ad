// The SVDD issue's per-beam targets on the simulated indoor hall, asserted as scripts/eval-svdd measures them
// (doc/svdd.md, "Accuracy", seed 1): the URG-04LX calibrated on its flat floor
// (data/scenes/flat_urg04lx.yaml, seed 301), a training drive on its own path
// (data/drives/indoor_hall_train.yaml, seed 101) -> collect with the material map -> one boundary per
// material -> the scene's own path (seed 201) classified with the moving model alone -> tread eval per beam,
// no grid fusion.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "HallBoundaries.hpp"
#include "TestData.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;
using test::q;

/// The confusion of the obstacle beams at least `lo` sigma_h high (tread eval's by_sigma bins).
YAML::Node sigmaBin(const YAML::Node& prediction, double lo) {
  for (const auto& bin : prediction["by_sigma"])
    if (bin["lo"].as<double>() == lo) return bin["confusion"];
  return {};
}

TEST(SvddHallAccuracy, TheMovingModelMeetsThePerBeamTargets) {
  test::TempDir dir;
  const fs::path src = test::sourceDir();
  const std::string scene = q(src / "data/scenes/indoor_hall.yaml"),
                    robot = q(src / "data/robots/tetra_ds.yaml"),
                    map = q(src / "data/material_maps/indoor_hall.yaml");
  const auto run = test::runTreadOk;
  ASSERT_TRUE(test::trainHallBoundaries(dir.path(), 301));
  const std::string calib = " --calib " + q(dir / "calib.yaml");
  ASSERT_TRUE(run("simulate --scene " + scene + " --seed 201 --out " + q(dir / "test")));
  ASSERT_TRUE(run("classify --method svdd --model moving --bag " + q(dir / "test") + " --robot " + robot +
                  calib + " --store " + q(dir / "store") + " --material-map " + map + " --out " +
                  q(dir / "moving.tbt")));
  ASSERT_TRUE(run("eval --pred " + q(dir / "moving.tbt") + " --truth " + q(dir / "test") + " --json-out " +
                  q(dir / "eval.json")));
  const YAML::Node json = YAML::LoadFile((dir / "eval.json").string());  // JSON is YAML
  const YAML::Node moving = json["predictions"][0];
  const double recall = moving["pooled"]["recall"].as<double>();
  const YAML::Node high = sigmaBin(moving, 5.0);
  ASSERT_TRUE(high) << "no >= 5 sigma_h bin";
  const double specificity = high["specificity"].as<double>();
  const int64_t obstacles = high["tn"].as<int64_t>() + high["fp"].as<int64_t>();
  // 0.9988 and 0.9910 (20,833 obstacle beams) at 1d8a12c (doc/svdd.md, seed 1; 0.9977 and 0.9884 when this
  // test was written); the targets are 0.995 and 0.98. The traversable beams are ~139,000, so one
  // standard error of the recall is 0.00015.
  EXPECT_GE(recall, 0.995);
  EXPECT_GE(specificity, 0.98);
  EXPECT_GT(obstacles, 10000);
  // The moving model decides where d is available: most of the floor ahead, not the far stairs.
  EXPECT_GT(moving["pooled"]["coverage"].as<double>(), 0.6);
}

}  // namespace
}  // namespace tread
