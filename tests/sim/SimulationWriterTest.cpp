#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>

#include <gtest/gtest.h>

#include "TestData.hpp"
#include "tread/io/Bag.hpp"
#include "tread/io/BeamTableFile.hpp"
#include "tread/sim/Simulator.hpp"
#include "tread/yaml/YamlMapReader.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

Scene shortScene() {
  auto s = loadScene((test::sourceDir() / "data/scenes/tuning.yaml").string());
  if (!s) throw StatusError(s.status());
  s->duration = 1.0;
  return *s;
}

TEST(SimulationWriter, SameSceneAndSeedGiveByteIdenticalBags) {
  for (BagStorage storage : {BagStorage::Sqlite3, BagStorage::Mcap}) {
    test::TempDir a, b;
    const Scene s = shortScene();
    ASSERT_TRUE(writeSimulation(s, 3, (a / "bag").string(), storage).isOk());
    ASSERT_TRUE(writeSimulation(s, 3, (b / "bag").string(), storage).isOk());
    int files = 0;
    for (const auto& e : fs::recursive_directory_iterator(a / "bag")) {
      if (!e.is_regular_file()) continue;
      const fs::path rel = fs::relative(e.path(), a / "bag");
      ASSERT_TRUE(fs::exists(b / "bag" / rel)) << rel;
      EXPECT_EQ(slurp(e.path()), slurp(b / "bag" / rel)) << rel;
      ++files;
    }
    // storage file, metadata.yaml, truth/labels.tbt, sensor.yaml, classes.yaml, objects.yaml, poses.tbt
    EXPECT_GE(files, 7);
  }
}

TEST(SimulationWriter, WritesTopicsAndTruthKeyedByScanStamp) {
  test::TempDir dir;
  const Scene s = shortScene();
  const std::string bag = (dir / "bag").string();
  ASSERT_TRUE(writeSimulation(s, 1, bag, BagStorage::Sqlite3).isOk());
  auto reader = BagReader::open(bag);
  ASSERT_TRUE(reader) << reader.status().message();
  int64_t scans = 0;
  std::vector<std::string> names;
  for (const auto& t : (*reader)->topics()) {
    names.push_back(t.name);
    if (t.name == "/scan") scans = t.message_count;
  }
  for (const char* want : {"/scan", "/odom", "/imu", "/tf"})
    EXPECT_NE(std::find(names.begin(), names.end(), want), names.end()) << want;
  Simulator sim(s, 1);
  EXPECT_EQ(scans, sim.frameCount());
  auto table = readBeamTable(bag + "/truth/labels.tbt");
  ASSERT_TRUE(table) << table.status().message();
  EXPECT_EQ(table->header.kind, "truth");
  EXPECT_EQ(table->header.beam_count, sim.sensor().beamCount());
  ASSERT_EQ(static_cast<int64_t>(table->records.size()), sim.frameCount());
  for (const char* col : {"class", "obstacle_type", "material", "height", "hit_x", "hit_y", "hit_z"})
    EXPECT_GE(table->header.columnIndex(col), 0) << col;
  SimulatedFrame f;
  ASSERT_TRUE(sim.next(f));
  EXPECT_GE(table->find(f.scan.stamp_ns), 0);
  auto yaml = loadYamlFile(bag + "/truth/sensor.yaml");
  ASSERT_TRUE(yaml);
  EXPECT_EQ((*yaml)["range_bias"].size(), static_cast<size_t>(sim.sensor().beamCount()));
  EXPECT_NEAR((*yaml)["mount"]["pitch"].as<double>(), s.sensor.model.mount().pitch, 1e-9);
  EXPECT_NEAR((*yaml)["range_bias"][300].as<double>(), sim.trueRangeBias()[300], 1e-9);
  auto classes = loadYamlFile(bag + "/truth/classes.yaml");
  ASSERT_TRUE(classes);
  EXPECT_EQ((*classes)["materials"].size(), s.materials.size());
  // An existing output is refused, not overwritten.
  EXPECT_EQ(writeSimulation(s, 1, bag, BagStorage::Sqlite3).code(), StatusCode::BadInput);
}

TEST(SimulationWriter, WritesTheTruePoseOfEveryScanAndTheObjects) {
  test::TempDir dir;
  const Scene s = shortScene();
  const std::string bag = (dir / "bag").string();
  ASSERT_TRUE(writeSimulation(s, 2, bag, BagStorage::Mcap).isOk());
  auto poses = readBeamTable(bag + "/truth/poses.tbt");
  ASSERT_TRUE(poses) << poses.status().message();
  EXPECT_EQ(poses->header.kind, "poses");
  EXPECT_EQ(poses->header.beam_count, 1);
  Simulator sim(s, 2);
  ASSERT_EQ(static_cast<int64_t>(poses->records.size()), sim.frameCount());
  const int cx = poses->header.columnIndex("x"), cyaw = poses->header.columnIndex("yaw"),
            cox = poses->header.columnIndex("odom_x"), coyaw = poses->header.columnIndex("odom_yaw");
  ASSERT_GE(std::min({cx, cyaw, cox, coyaw}), 0);
  SimulatedFrame f;
  for (const BeamTableRecord& rec : poses->records) {
    ASSERT_TRUE(sim.next(f));
    EXPECT_EQ(rec.stamp_ns, f.scan.stamp_ns);
    EXPECT_NEAR(rec.columns[static_cast<size_t>(cx)][0], f.true_pose.x, 1e-5);
    EXPECT_NEAR(rec.columns[static_cast<size_t>(cyaw)][0], f.true_pose.yaw, 1e-5);
    EXPECT_NEAR(rec.columns[static_cast<size_t>(cox)][0], f.odom.position[0], 1e-5);
    const auto& q = f.odom.orientation;
    EXPECT_NEAR(std::remainder(rec.columns[static_cast<size_t>(coyaw)][0] - 2.0 * std::atan2(q[2], q[3]),
                               2.0 * std::numbers::pi),
                0.0, 1e-5);
  }
  auto objects = loadYamlFile(bag + "/truth/objects.yaml");
  ASSERT_TRUE(objects) << objects.status().message();
  ASSERT_EQ((*objects)["objects"].size(), s.obstacles.size());
  EXPECT_EQ((*objects)["robot"]["name"].as<std::string>(), s.robot.name);
  for (size_t k = 0; k < s.obstacles.size(); ++k)
    EXPECT_EQ((*objects)["objects"][k]["type"].as<std::string>(), s.obstacles[k].type) << k;
}

TEST(SimulationWriter, CommandLineSimulatesAScene) {
  test::TempDir dir;
  const auto scene = test::sourceDir() / "data/scenes/flat_xv11.yaml";
  const auto r = test::runTread("simulate --scene '" + scene.string() + "' --out '" + (dir / "bag").string() +
                                "' --seed 4 --storage mcap --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"scans\":150"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir / "bag" / "truth" / "labels.tbt"));
  EXPECT_TRUE(fs::exists(dir / "bag" / "metadata.yaml"));
}

}  // namespace
}  // namespace tread
