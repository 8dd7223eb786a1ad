// The runtime issue's grid target (0.9 of the 2 cm boxes detected in time at <= 1 % false-occupied cells) on
// the box field, as scripts/eval-grid measures it (doc/runtime.md, "Grid evaluation", "Many boxes"): the
// URG-04LX calibrated on its flat floor (seed 1), the PVC and granite boundaries trained on the hall's
// training drive (seed 101), then data/scenes/box_field.yaml at 0.2 m/s (data/drives/box_field_0.2.yaml, seed
// 201) classified with --map-out and scored with tread eval --grid.
#include <cstdio>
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

TEST(GridBoxField, AtAFifthOfAMetrePerSecondTheGridFindsThe2cmBoxesInTime) {
  test::TempDir dir;
  const fs::path src = test::sourceDir();
  const std::string robot = q(src / "data/robots/tetra_ds.yaml");
  const auto run = test::runTreadOk;
  ASSERT_TRUE(test::trainHallBoundaries(dir.path(), 1));
  const std::string calib = " --calib " + q(dir / "calib.yaml");
  ASSERT_TRUE(run("simulate --scene " + q(src / "data/scenes/box_field.yaml") + " --path " +
                  q(src / "data/drives/box_field_0.2.yaml") + " --seed 201 --out " + q(dir / "test")));
  ASSERT_TRUE(run("classify --method svdd --bag " + q(dir / "test") + " --robot " + robot + calib +
                  " --store " + q(dir / "store") + " --material-map " +
                  q(src / "data/material_maps/box_field.yaml") + " --out " + q(dir / "svdd.tbt") +
                  " --map-out " + q(dir / "map")));
  ASSERT_TRUE(run("eval --grid " + q(dir / "map/classified") + " --pred " + q(dir / "svdd.tbt") +
                  " --truth " + q(dir / "test") + " --json-out " + q(dir / "grid.json")));
  const YAML::Node grid = YAML::LoadFile((dir / "grid.json").string())["grids"][0];  // JSON is YAML
  int pvc = 0, granite = 0, reached = 0;
  for (const auto& object : grid["objects"]) {
    if (object["type"].as<std::string>() != "box" || !object["reach_s"]) continue;
    ++reached;
    // The scene's granite starts at x = 6.6: its boxes are reached from s = 6.9, the PVC ones by s = 5.7.
    const bool on_pvc = object["reach_s"].as<double>() < 6.2;
    if (object["grid_detected"].as<bool>()) ++(on_pvc ? pvc : granite);
  }
  // 12 boxes reached; at 0.2 m/s seeds 201-210 detect 60 of 60 on each floor (doc/runtime.md, "Many boxes",
  // which quotes this line's figures for seed 201), at most 0.27 % false-occupied cells.
  std::printf(
      "box field, seed 201, 0.2 m/s: %d boxes reached, %d of 6 on PVC and %d of 6 on granite detected in "
      "time, %.2f %% false-occupied corridor cells\n",
      reached, pvc, granite, 100.0 * grid["grid_false_occupied_fraction"].as<double>());
  EXPECT_EQ(reached, 12);
  EXPECT_EQ(pvc, 6);
  EXPECT_EQ(granite, 6);
  EXPECT_LE(grid["grid_false_occupied_fraction"].as<double>(), 0.01);
  EXPECT_GT(grid["corridor_cells"].as<int>(), 1000);

  // Without the floor offsets (doc/runtime.md, "Floor offsets") the granite's 5 mm of read offset stays in
  // the floor line, and a 2 cm box on it reads 15 mm above its floor: the same drive finds fewer granite
  // boxes.
  std::FILE* config = std::fopen((dir / "runtime.yaml").string().c_str(), "w");
  ASSERT_NE(config, nullptr);
  std::fputs("grid:\n  floor_offset_time_constant: 0\n", config);
  std::fclose(config);
  ASSERT_TRUE(run("classify --method svdd --bag " + q(dir / "test") + " --robot " + robot + calib +
                  " --store " + q(dir / "store") + " --material-map " +
                  q(src / "data/material_maps/box_field.yaml") + " --runtime-config " +
                  q(dir / "runtime.yaml") + " --out " + q(dir / "no-offsets.tbt") + " --map-out " +
                  q(dir / "no-offsets")));
  ASSERT_TRUE(run("eval --grid " + q(dir / "no-offsets/classified") + " --pred " + q(dir / "no-offsets.tbt") +
                  " --truth " + q(dir / "test") + " --json-out " + q(dir / "no-offsets.json")));
  const YAML::Node without = YAML::LoadFile((dir / "no-offsets.json").string())["grids"][0];
  int granite_without = 0;
  for (const auto& object : without["objects"])
    if (object["type"].as<std::string>() == "box" && object["reach_s"] &&
        object["reach_s"].as<double>() >= 6.2 && object["grid_detected"].as<bool>())
      ++granite_without;
  std::printf("without the floor offsets: %d of 6 on granite\n", granite_without);
  EXPECT_LT(granite_without, 6);
  EXPECT_LE(without["grid_false_occupied_fraction"].as<double>(), 0.01);
}

}  // namespace
}  // namespace tread
