// The YAML readers of eval against mutated files (tests/common/YamlMutation.hpp): the shipped label maps
// (data/label_maps/) and a simulator truth folder's classes.yaml, each scalar replaced by a string, a list, a
// map, null, NaN, a negative and a huge number, each list or map by a scalar. Every mutation loads or is
// BadInput naming the file, the line and the key; none throws. TruthLoader reads no sensor.yaml.
#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "../common/TestData.hpp"
#include "../common/YamlMutation.hpp"
#include "tread/eval/LabelMap.hpp"
#include "tread/eval/TruthLoader.hpp"
#include "tread/io/BeamTableFile.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

std::string write(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::trunc) << text;
  return path.string();
}

// The shipped map, copied into a temp folder.
std::string shippedMap(const std::string& name) {
  return test::readBytes(test::sourceDir() / "data/label_maps" / name);
}

TEST(LabelMapMutation, ShippedCasiaMapLoadsOrNamesTheKey) {
  test::TempDir dir;
  EXPECT_GT(test::checkYamlMutations(shippedMap("casia.yaml"), dir.path(), "casia.yaml", LabelMap::load), 80);
}

TEST(LabelMapMutation, ShippedSemanticKittiMapLoadsOrNamesTheKey) {
  test::TempDir dir;
  EXPECT_GT(test::checkYamlMutations(shippedMap("semantickitti.yaml"), dir.path(), "semantickitti.yaml",
                                     LabelMap::load),
            700);
}

TEST(LabelMapMutation, CopiedShippedMapsLoadAsTheOriginals) {
  test::TempDir dir;
  for (const char* name : {"casia.yaml", "semantickitti.yaml"}) {
    auto copy = LabelMap::load(write(dir / name, shippedMap(name)));
    auto orig = LabelMap::load((test::sourceDir() / "data/label_maps" / name).string());
    ASSERT_TRUE(copy) << copy.status().message();
    ASSERT_TRUE(orig) << orig.status().message();
    EXPECT_EQ(copy->dataset(), orig->dataset());
    EXPECT_EQ(copy->obstacleTypeNames(), orig->obstacleTypeNames());
    for (int32_t id = -2; id < 300; ++id) {
      EXPECT_EQ(copy->classify(id), orig->classify(id)) << name << " class " << id;
      EXPECT_EQ(copy->name(id), orig->name(id)) << name << " class " << id;
    }
  }
  auto kitti = LabelMap::load(write(dir / "k.yaml", shippedMap("semantickitti.yaml")));
  ASSERT_TRUE(kitti);
  EXPECT_EQ(kitti->name(252), "moving-car");
  EXPECT_EQ(kitti->obstacleType(10), 1);
  EXPECT_EQ(kitti->obstacleTypeNames().size(), 26u);
}

TEST(LabelMapMutation, BadMapsNameFileLineAndKey) {
  test::TempDir dir;
  const std::pair<std::string, std::string> bad[] = {
      {"dataset: casia\ntraversable: [0]\nobstacle: [1, 0]\n", "'traversable'"},  // listed twice
      {"dataset: casia\ntraversable: [0]\nobstacle: [1, 0]\n", "'obstacle'"},
      {"dataset: casia\ntraversable: [0]\nnames: {abc: road}\n", "'names.abc'"},
      {"dataset: casia\ntraversable: [0]\nnames: {0: [a]}\n", "'names.0'"},
      {"dataset: casia\ntraversable: [0]\nnames: {[0]: road}\n", "'names'"},
      {"dataset: casia\ntraversable: [0]\nnames: [road]\n", "'names'"},
      {"dataset: casia\ntraversable: [4294967296]\n", "'traversable'"},
      {"dataset: casia\nobstacle: {a: 1}\n", "'obstacle'"},
      {"dataset: [casia]\ntraversable: [0]\n", "'dataset'"},
      {"traversable: [0]\n", "'dataset'"},
      {"dataset: casia\ntraversable: []\n", "no classes"},
  };
  for (const auto& [text, named] : bad) {
    const std::string path = write(dir / "map.yaml", text);
    auto m = LabelMap::load(path);
    ASSERT_FALSE(m) << text;
    EXPECT_EQ(m.status().code(), StatusCode::BadInput) << text;
    EXPECT_NE(m.status().message().find(path + ": line "), std::string::npos) << m.status().message();
    EXPECT_NE(m.status().message().find(named), std::string::npos) << m.status().message();
  }
}

// A simulator truth folder: `tread simulate` on a one-second scene.
fs::path simulatedTruth(const test::TempDir& dir) {
  const fs::path scene = dir / "scene.yaml";
  write(scene, "name: short\nduration: 1\nrobot: " +
                   test::shellQuote(test::sourceDir() / "data/robots/tetra_ds.yaml") +
                   "\nmaterials:\n  - {name: pvc, bias_offset: 0.004}\n  - {name: grass, roughness: 0.01}\n"
                   "floor: {material: pvc}\npath:\n  waypoints:\n    - {x: 0, y: 0, wait: 1}\n"
                   "    - {x: 0, y: 0}\nsensor:\n  preset: xv11\n"
                   "  mount: {x: 0.2, y: 0.0, z: 0.3, roll: 0.0, pitch: 0.5, yaw: 0.0}\n");
  const auto r = test::runTread("simulate --scene " + test::shellQuote(scene) + " --seed 3 --out " +
                                test::shellQuote(dir / "bag"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return dir / "bag" / "truth";
}

TEST(LabelMapMutation, SimulatorClassesYamlLoadsOrNamesTheKey) {
  test::TempDir dir;
  const fs::path truth = simulatedTruth(dir);
  ASSERT_TRUE(fs::exists(truth / "classes.yaml"));
  const std::string valid = test::readBytes(truth / "classes.yaml");
  {
    auto t = loadSimTruth(truth.string());
    ASSERT_TRUE(t) << t.status().message();
    EXPECT_EQ(t->type_names.at(1), "box");
    EXPECT_EQ(t->material_names.at(1), "grass");
  }
  const auto load = [&](const std::string&) { return loadSimTruth(truth.string()); };
  EXPECT_GT(test::checkYamlMutations(valid, truth, "classes.yaml", load), 150);
}

// The other shapes of obstacle_types / materials: {id: name} and {name: id} maps, list entries {id, name}.
TEST(LabelMapMutation, HandWrittenClassesYamlShapes) {
  test::TempDir dir;
  const fs::path truth = dir / "truth";
  fs::create_directories(truth);
  BeamTable table;
  table.header.kind = "truth";
  table.header.beam_count = 2;
  table.header.columns = {{"class", BeamColumnType::U8}, {"obstacle_type", BeamColumnType::U8}};
  BeamTableRecord rec;
  rec.stamp_ns = 1000;
  rec.columns = {{0, 1}, {0, 7}};  // the second beam an obstacle of type 7, which classes.yaml names
  table.records.push_back(rec);
  ASSERT_TRUE(writeBeamTable((truth / "labels.tbt").string(), table).isOk());
  const auto load = [&](const std::string&) { return loadSimTruth(truth.string()); };

  const std::string maps =
      "classes: [traversable, obstacle, no_return]\n"
      "obstacle_types: {0: none, 1: box, 7: wall}\n"
      "materials: {pvc: 0, cardboard: 3}\n";
  write(truth / "classes.yaml", maps);
  auto t = loadSimTruth(truth.string());
  ASSERT_TRUE(t) << t.status().message();
  EXPECT_EQ(t->type_names, (std::map<int, std::string>{{0, "none"}, {1, "box"}, {7, "wall"}}));
  EXPECT_EQ(t->material_names, (std::map<int, std::string>{{0, "pvc"}, {3, "cardboard"}}));
  EXPECT_GT(test::checkYamlMutations(maps, truth, "classes.yaml", load), 60);

  // A list entry may be a name or a map {id, name}: a scalar in place of the map is a valid name, so this
  // shape is checked entry by entry rather than by the walker.
  write(truth / "classes.yaml", "obstacle_types: [none, {id: 1, name: box}, {id: 7, name: wall}]\n");
  t = loadSimTruth(truth.string());
  ASSERT_TRUE(t) << t.status().message();
  EXPECT_EQ(t->type_names, (std::map<int, std::string>{{0, "none"}, {1, "box"}, {7, "wall"}}));

  // Ids beyond the u8 columns, entries without a name, unknown keys: refused, naming the key.
  const std::pair<std::string, std::string> bad[] = {
      {"obstacle_types: {300: box}\n", "'obstacle_types.300'"},
      {"obstacle_types: {box: 256}\n", "'obstacle_types.box'"},
      {"obstacle_types: [none, {id: 1}]\n", "'obstacle_types[1].name'"},
      {"obstacle_types: [none, {name: box}]\n", "'obstacle_types[1].id'"},
      {"obstacle_types: [none, {id: abc, name: box}]\n", "'obstacle_types[1].id'"},
      {"obstacle_types: [none, {id: 1.5, name: box}]\n", "'obstacle_types[1].id'"},
      {"obstacle_types: [none, {id: 256, name: box}]\n", "'obstacle_types[1].id'"},
      {"obstacle_types: [none, {id: 1, name: [a]}]\n", "'obstacle_types[1].name'"},
      {"obstacle_types: [none, {id: 1, name: ~}]\n", "'obstacle_types[1].name'"},
      {"obstacle_types: [none, ~]\n", "'obstacle_types[1]'"},
      {"obstacle_types: [none, {id: 1, name: box, colour: red}]\n", "'obstacle_types[1].colour'"},
      {"obstacle_types: box\n", "'obstacle_types'"},
      {"materials: [pvc, [a]]\n", "'materials[1]'"},
      {"material: [pvc]\n", "'material'"},
  };
  for (const auto& [bad_text, named] : bad) {
    const std::string path = write(truth / "classes.yaml", bad_text);
    auto r = loadSimTruth(truth.string());
    ASSERT_FALSE(r) << bad_text;
    EXPECT_EQ(r.status().code(), StatusCode::BadInput) << bad_text;
    EXPECT_NE(r.status().message().find(path + ": line "), std::string::npos) << r.status().message();
    EXPECT_NE(r.status().message().find(named), std::string::npos) << r.status().message();
  }
  // The truth's obstacle type 7 must have a name, and a name belongs to one id.
  const std::pair<std::string, std::string> unnamed[] = {
      {"obstacle_types: [none, box]\n", "scan 0 beam 1: obstacle_type 7 has no name in"},
      {"obstacle_types: {0: none, 1: box, 7: box}\n", "the name 'box' is given to two ids"},
  };
  for (const auto& [text, why] : unnamed) {
    const std::string path = write(truth / "classes.yaml", text);
    auto r = loadSimTruth(truth.string());
    ASSERT_FALSE(r) << text;
    EXPECT_EQ(r.status().code(), StatusCode::BadInput);
    EXPECT_NE(r.status().message().find(why), std::string::npos) << r.status().message();
    EXPECT_NE(r.status().message().find(path), std::string::npos) << r.status().message();
  }
}

}  // namespace
}  // namespace tread
