// `tread eval --grid` end to end: simulate a short drive toward a tall box, classify it into a grid bag,
// score the grid against truth/objects.yaml; and its refusals.
#include <algorithm>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "TestData.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

using test::q;

// The Tetra-DS with the hall's URG-04LX driving at 0.2 m/s straight at a 10 cm box whose face is at x = 2.0.
// The simulated robot drives on into the box (to x = 1.80, its front 5 cm inside), so that its front reaches
// it. s_stop at 0.2 m/s is 0.02 + 0.02 = 0.04 m; the tilted scan line lies about 0.16 m ahead of the front,
// so the box is in view 0.6 s before it is too late.
fs::path tallBoxScene(const fs::path& dir) {
  const fs::path p = dir / "box.yaml";
  std::ofstream(p) << "name: tall_box\n"
                   << "robot: " << (test::sourceDir() / "data/robots/tetra_ds.yaml").string() << "\n"
                   << "materials:\n"
                   << "  - {name: pvc, bias_offset: 0.004, intensity: 0.6, roughness: 0.0003}\n"
                   << "  - {name: cardboard, intensity: 0.5}\n"
                   << "floor: {material: pvc}\n"
                   << "obstacles:\n"
                   << "  - {type: box, x: 2.15, y: 0.0, length: 0.3, width: 0.3, height: 0.10, material: "
                      "cardboard}\n"
                   << "path:\n"
                   << "  waypoints:\n"
                   << "    - {x: 0.0, y: 0.0, wait: 1.0}\n"
                   << "    - {x: 1.80, y: 0.0, speed: 0.2}\n"
                   << "sensor:\n"
                   << "  preset: urg04lx\n"
                   << "  noise_sigma: 0.010\n"
                   << "  serial: 4101\n"
                   << "  mount: {x: 0.2, y: 0.0, z: 0.602, roll: 0.0052360, pitch: 1.2287118, yaw: 0.0}\n";
  return p;
}

TEST(GridEvalCli, TheClassifiedGridDetectsATallBoxBeforeTheStoppingDistance) {
  test::TempDir dir;
  const std::string robot = q(test::sourceDir() / "data/robots/tetra_ds.yaml");
  auto sim =
      test::runTread("simulate --scene " + q(tallBoxScene(dir.path())) + " --seed 7 --out " + q(dir / "bag"));
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  auto classify = test::runTread("classify --method baseline --bag " + q(dir / "bag") + " --robot " + robot +
                                 " --out " + q(dir / "p.tbt") + " --map-out " + q(dir / "map"));
  ASSERT_EQ(classify.exit_code, 0) << classify.err;
  auto eval = test::runTread("eval --grid " + q(dir / "map/classified") + " --pred " + q(dir / "p.tbt") +
                             " --truth " + q(dir / "bag") + " --json");
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  auto json = YAML::Load(eval.out);  // JSON is YAML
  const YAML::Node grid = json["grids"][0];
  EXPECT_EQ(grid["name"].as<std::string>(), "baseline");
  ASSERT_EQ(grid["objects"].size(), 1u);
  const YAML::Node box = grid["objects"][0];
  EXPECT_TRUE(box["obstacle"].as<bool>());
  EXPECT_FALSE(box["not_scored"]) << eval.out;
  // Reached where the front (0.25) meets the face at 2.0: s = 1.75 along the path.
  EXPECT_NEAR(box["reach_s"].as<double>(), 1.75, 0.03);
  EXPECT_TRUE(box["grid_detected"].as<bool>()) << eval.out;
  EXPECT_GE(box["grid_spare"].as<double>(), 0.0);
  EXPECT_TRUE(box["scan_detected"].as<bool>()) << eval.out;
  EXPECT_GT(grid["corridor_cells"].as<int>(), 300);
  // Where the grid was wrong: one world centre per false-occupied cell.
  ASSERT_TRUE(grid["grid_false_cells"].IsSequence());
  EXPECT_EQ(grid["grid_false_cells"].size(), grid["grid_false_occupied"].as<size_t>());
  EXPECT_EQ(grid["by_height"][0]["grid_detected"].as<int>(), 1);
  // The text table names the box's row.
  auto text = test::runTread("eval --grid " + q(dir / "map/classified") + " --truth " + q(dir / "bag"));
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("detected, grid: box 10 cm"), std::string::npos) << text.out;
  // At max_speed (0.5 m/s: s_stop 0.175 m instead of 0.04 m at 0.2 m/s) the same first detection has
  // 0.135 m less to spare, or is late.
  auto at_max = test::runTread("eval --grid " + q(dir / "map/classified") + " --truth " + q(dir / "bag") +
                               " --at-max-speed --json");
  ASSERT_EQ(at_max.exit_code, 0) << at_max.err;
  const YAML::Node box_max = YAML::Load(at_max.out)["grids"][0]["objects"][0];
  if (box_max["grid_detected"].as<bool>())
    EXPECT_NEAR(box["grid_spare"].as<double>() - box_max["grid_spare"].as<double>(), 0.135, 0.002)
        << at_max.out;
  else
    EXPECT_LT(box["grid_spare"].as<double>(), 0.135 + 0.002) << at_max.out;

  // Refusals: one line, exit 2, nothing written.
  const auto refused = [&](const std::string& args, const std::string& names) {
    auto r = test::runTread("eval " + args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(names), std::string::npos) << r.err;
  };
  // A bag without grids (the simulated bag itself).
  refused("--grid " + q(dir / "bag") + " --truth " + q(dir / "bag"), "/tread/grid");
  // Two grids, one predictions file.
  refused("--grid " + q(dir / "map/classified") + " --grid " + q(dir / "map/classified") + " --pred " +
              q(dir / "p.tbt") + " --truth " + q(dir / "bag"),
          "--pred");
  // Predictions of another drive (its stamps line up: every simulation starts at the same epoch).
  ASSERT_EQ(test::runTread("simulate --scene " + q(dir / "box.yaml") + " --seed 8 --out " + q(dir / "bag8"))
                .exit_code,
            0);
  // The grid of another drive, alone: the classified bag names the bag it was classified from.
  refused("--grid " + q(dir / "map/classified") + " --truth " + q(dir / "bag8"), "map/classified: grid of");
  // A copy of the drive's truth elsewhere is the same drive (the truth's meta names scene and seed).
  fs::create_directories(dir / "copy");
  fs::copy(dir / "bag/truth", dir / "copy/truth", fs::copy_options::recursive);
  auto copied = test::runTread("eval --grid " + q(dir / "map/classified") + " --pred " + q(dir / "p.tbt") +
                               " --truth " + q(dir / "copy/truth"));
  EXPECT_EQ(copied.exit_code, 0) << copied.err;
  // The grid of the truth's drive with the predictions of another.
  ASSERT_EQ(test::runTread("classify --method baseline --bag " + q(dir / "bag8") + " --robot " + robot +
                           " --out " + q(dir / "p8.tbt") + " --map-out " + q(dir / "map8"))
                .exit_code,
            0);
  refused(
      "--grid " + q(dir / "map8/classified") + " --pred " + q(dir / "p.tbt") + " --truth " + q(dir / "bag8"),
      "p.tbt: predictions of");
  // The classified bag says what it was classified from, as rosbag2 custom_data.
  auto info = test::runTread("bag info " + q(dir / "map8/classified") + " --json");
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const YAML::Node custom = YAML::Load(info.out)["custom_data"];
  EXPECT_EQ(fs::path(custom["tread.input"].as<std::string>()), fs::weakly_canonical(dir / "bag8"));
  EXPECT_EQ(custom["tread.method"].as<std::string>(), "baseline");
  // A truth folder without objects.yaml.
  fs::create_directories(dir / "old/truth");
  fs::copy_file(dir / "bag/truth/labels.tbt", dir / "old/truth/labels.tbt");
  refused("--grid " + q(dir / "map/classified") + " --truth " + q(dir / "old"), "objects.yaml");
  // A bad objects.yaml names the file and key.
  fs::create_directories(dir / "bad");
  fs::copy(dir / "bag/truth", dir / "bad/truth", fs::copy_options::recursive);
  std::ofstream(dir / "bad/truth/objects.yaml", std::ios::app) << "extra: 1\n";
  refused("--grid " + q(dir / "map/classified") + " --truth " + q(dir / "bad"), "'extra'");
  EXPECT_FALSE(fs::exists(dir / "out.json"));
}

}  // namespace
}  // namespace tread
