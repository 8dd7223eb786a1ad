// TerrainClass: names and the Table I thresholds (the label mapping: TerrainLabelMapTest.cpp).
#include "tread/terrain/TerrainClass.hpp"

#include <fstream>

#include <gtest/gtest.h>

#include "TestData.hpp"
#include "tread/io/DescriptionYaml.hpp"

namespace tread {
namespace {

TEST(TerrainClass, NamesRoundTrip) {
  for (int c = 0; c < kTerrainClassCount; ++c) {
    const auto cls = static_cast<TerrainClass>(c);
    EXPECT_EQ(terrainClassFromName(terrainClassName(cls)), cls);
  }
  EXPECT_FALSE(terrainClassFromName("gravel"));
}

TEST(TerrainClass, TheDefaultThresholdsAreTableI) {
  const TerrainThresholds t;
  const double deg = std::numbers::pi / 180.0;
  EXPECT_EQ(t.of(TerrainClass::Street).max_step_height, 0.05);
  EXPECT_EQ(t.of(TerrainClass::Grass).max_step_height, 0.50);
  EXPECT_EQ(t.of(TerrainClass::Dirt).max_step_height, 0.25);
  EXPECT_EQ(t.of(TerrainClass::Other).max_step_height, 0.05);
  for (int c = 0; c < kTerrainClassCount; ++c)
    EXPECT_NEAR(t.of(static_cast<TerrainClass>(c)).max_incline, 20.5 * deg, 1e-15);
  EXPECT_EQ(t.of(std::nullopt).max_step_height, 0.05);
}

TEST(TerrainClass, ARobotKeepsItsThresholdsInItsYaml) {
  auto kitti = loadRobotDescription((test::sourceDir() / "data/robots/kitti_car.yaml").string());
  ASSERT_TRUE(kitti) << kitti.status().message();
  const TerrainThresholds t = terrainThresholdsOf(*kitti), table;
  for (int c = 0; c < kTerrainClassCount; ++c) {
    EXPECT_EQ(t.by_class[c].max_step_height, table.by_class[c].max_step_height) << c;
    EXPECT_EQ(t.by_class[c].max_incline, table.by_class[c].max_incline) << c;
  }
  // A robot without the section keeps Table I; one that lists a class replaces only that class.
  test::TempDir dir;
  const std::string path = (dir / "robot.yaml").string();
  const std::string base = "name: r\nfootprint: [[0, 0], [1, 0], [1, 1]]\n";
  std::ofstream(path) << base;
  auto plain = loadRobotDescription(path);
  ASSERT_TRUE(plain) << plain.status().message();
  EXPECT_TRUE(plain->terrain_thresholds.empty());
  std::ofstream(path, std::ios::trunc)
      << base << "terrain_thresholds:\n  grass: {max_step_height: 0.3, max_incline: 0.4}\n";
  auto grass = loadRobotDescription(path);
  ASSERT_TRUE(grass) << grass.status().message();
  const TerrainThresholds g = terrainThresholdsOf(*grass);
  EXPECT_EQ(g.of(TerrainClass::Grass).max_step_height, 0.3);
  EXPECT_EQ(g.of(TerrainClass::Grass).max_incline, 0.4);
  EXPECT_EQ(g.of(TerrainClass::Dirt).max_step_height, 0.25);
  for (const auto& [yaml, key] : std::vector<std::pair<std::string, std::string>>{
           {"terrain_thresholds:\n  gravel: {max_step_height: 0.3, max_incline: 0.4}\n", "gravel"},
           {"terrain_thresholds:\n  grass: {max_step_height: 0.3}\n", "max_incline"},
           {"terrain_thresholds:\n  grass: {max_step_height: -0.3, max_incline: 0.4}\n", "max_step_height"},
           {"terrain_thresholds:\n  grass: {max_step_height: 0.3, max_incline: 0.4, x: 1}\n", "x"},
           {"terrain_thresholds: 3\n", "terrain_thresholds"}}) {
    std::ofstream(path, std::ios::trunc) << base << yaml;
    auto r = loadRobotDescription(path);
    ASSERT_FALSE(r) << yaml;
    EXPECT_EQ(r.status().code(), StatusCode::BadInput);
    EXPECT_NE(r.status().message().find(path), std::string::npos) << r.status().message();
    EXPECT_NE(r.status().message().find(key), std::string::npos) << r.status().message();
  }
}

TEST(TerrainClass, ARobotNamesTheBoundaryOfEachClassInItsYaml) {
  test::TempDir dir;
  const std::string path = (dir / "robot.yaml").string();
  const std::string base = "name: r\nfootprint: [[0, 0], [1, 0], [1, 1]]\n";
  std::ofstream(path) << base;
  auto plain = loadRobotDescription(path);
  ASSERT_TRUE(plain) << plain.status().message();
  EXPECT_EQ(terrainMaterialNamesOf(*plain), (std::vector<std::string>{"street", "grass", "dirt", "other"}));
  std::ofstream(path, std::ios::trunc) << base << "terrain_materials: {street: asphalt, grass: lawn}\n";
  auto named = loadRobotDescription(path);
  ASSERT_TRUE(named) << named.status().message();
  EXPECT_EQ(terrainMaterialNamesOf(*named), (std::vector<std::string>{"asphalt", "lawn", "dirt", "other"}));
  for (const auto& [yaml, key] :
       std::vector<std::pair<std::string, std::string>>{{"terrain_materials: {gravel: dirt}\n", "gravel"},
                                                        {"terrain_materials: {grass: ''}\n", "grass"},
                                                        {"terrain_materials: {grass: [a, b]}\n", "grass"},
                                                        {"terrain_materials: 3\n", "terrain_materials"}}) {
    std::ofstream(path, std::ios::trunc) << base << yaml;
    auto r = loadRobotDescription(path);
    ASSERT_FALSE(r) << yaml;
    EXPECT_EQ(r.status().code(), StatusCode::BadInput);
    EXPECT_NE(r.status().message().find(path), std::string::npos) << r.status().message();
    EXPECT_NE(r.status().message().find(key), std::string::npos) << r.status().message();
  }
}

}  // namespace
}  // namespace tread
