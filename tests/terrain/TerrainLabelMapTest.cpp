// TerrainLabelMap: SemanticKITTI's built-in mapping, the shipped file equal to it, and bad files.
#include "tread/terrain/TerrainLabelMap.hpp"

#include <fstream>

#include <gtest/gtest.h>

#include "../common/YamlMutation.hpp"
#include "TestData.hpp"

namespace tread {
namespace {

TEST(TerrainLabelMap, MapsSemanticKittiLabelsAndRefusesUnknownIds) {
  const TerrainLabelMap& map = TerrainLabelMap::semanticKitti();
  const auto cls = [&](uint32_t id) {
    auto c = map.classOf(id);
    EXPECT_TRUE(c) << id;
    return c ? *c : std::optional<TerrainClass>{};
  };
  for (uint32_t id : {40u, 44u, 48u, 60u}) EXPECT_EQ(cls(id), TerrainClass::Street) << id;
  EXPECT_EQ(cls(72), TerrainClass::Grass);
  for (uint32_t id : {10u, 49u, 50u, 70u, 71u, 80u, 252u, 259u})
    EXPECT_EQ(cls(id), TerrainClass::Other) << id;
  EXPECT_EQ(cls(0), std::nullopt);
  EXPECT_EQ(cls(1), std::nullopt);
  EXPECT_TRUE(map.idsOf(TerrainClass::Dirt).empty());
  // The upper 16 bits are the instance.
  EXPECT_EQ(cls((7u << 16) | 72u), TerrainClass::Grass);
  for (uint32_t id : {2u, 41u, 73u, 260u, 65535u}) {
    auto c = map.classOf(id);
    ASSERT_FALSE(c) << id;
    EXPECT_EQ(c.status().code(), StatusCode::BadInput);
    EXPECT_NE(c.status().message().find(std::to_string(id)), std::string::npos);
  }
  const std::vector<int32_t> labels{40, 72, 2};
  auto frame = map.classesOf(labels, "000000.label");
  ASSERT_FALSE(frame);
  EXPECT_NE(frame.status().message().find("000000.label: point 2"), std::string::npos)
      << frame.status().message();
}

TEST(TerrainLabelMap, TheShippedFileIsTheBuiltInMap) {
  auto shipped =
      TerrainLabelMap::load((test::sourceDir() / "data/label_maps/semantickitti_terrain.yaml").string());
  ASSERT_TRUE(shipped) << shipped.status().message();
  EXPECT_EQ(shipped->dataset(), "semantickitti");
  const TerrainLabelMap& built_in = TerrainLabelMap::semanticKitti();
  for (int c = 0; c <= kTerrainClassCount; ++c) {
    const auto cls =
        c < kTerrainClassCount ? std::optional<TerrainClass>(static_cast<TerrainClass>(c)) : std::nullopt;
    EXPECT_EQ(shipped->idsOf(cls), built_in.idsOf(cls)) << c;
  }
  // The 34 SemanticKITTI classes, every one with its class or none.
  size_t ids = 0;
  for (int c = 0; c <= kTerrainClassCount; ++c)
    ids += built_in
               .idsOf(c < kTerrainClassCount ? std::optional<TerrainClass>(static_cast<TerrainClass>(c))
                                             : std::nullopt)
               .size();
  EXPECT_EQ(ids, 34u);
}

TEST(TerrainLabelMap, AnotherDataSetsFileMapsItsOwnIds) {
  test::TempDir dir;
  const std::string path = (dir / "rellis.yaml").string();
  std::ofstream(path) << "dataset: rellis\nstreet: [3]\ngrass: [1, 2]\ndirt: [4]\nother: [5, 6]\nnone: [0]\n";
  auto m = TerrainLabelMap::load(path);
  ASSERT_TRUE(m) << m.status().message();
  EXPECT_EQ(*m->classOf(4), TerrainClass::Dirt);
  EXPECT_EQ(*m->classOf(2), TerrainClass::Grass);
  EXPECT_EQ(*m->classOf(0), std::nullopt);
  auto unknown = m->classOf(40);
  ASSERT_FALSE(unknown);
  EXPECT_NE(unknown.status().message().find(path), std::string::npos) << unknown.status().message();
}

TEST(TerrainLabelMap, BadFilesAreRefusedNamingFileAndKey) {
  test::TempDir dir;
  const std::string path = (dir / "bad.yaml").string();
  const std::pair<std::string, std::string> cases[] = {
      {"street: [40, 40]\n", "listed twice"},
      {"street: [40]\ngrass: [40]\n", "listed twice"},
      {"street: [4.5]\n", "must be an integer"},
      {"street: [70000]\n", "street"},
      {"street: [-1]\n", "street"},
      {"streets: [40]\n", "streets"},
      {"none: [0, 1]\n", "no label id has a terrain class"},
      {"street: 40\n", "street"},
  };
  for (const auto& [text, fragment] : cases) {
    std::ofstream(path, std::ios::trunc) << text;
    auto m = TerrainLabelMap::load(path);
    ASSERT_FALSE(m) << text;
    EXPECT_EQ(m.status().code(), StatusCode::BadInput) << text;
    EXPECT_NE(m.status().message().find(path), std::string::npos) << m.status().message();
    EXPECT_NE(m.status().message().find(fragment), std::string::npos) << text << ": " << m.status().message();
  }
  auto absent = TerrainLabelMap::load((dir / "absent.yaml").string());
  ASSERT_FALSE(absent);
  EXPECT_EQ(absent.status().code(), StatusCode::NotFound);
}

TEST(TerrainLabelMap, MutatedFilesLoadOrNameTheKey) {
  test::TempDir dir;
  const std::string valid =
      "dataset: rellis\nstreet: [3]\ngrass: [1, 2]\ndirt: [4]\nother: [5, 6]\nnone: [0]\n";
  EXPECT_GT(test::checkYamlMutations(valid, dir.path(), "labels.yaml",
                                     [](const std::string& p) { return TerrainLabelMap::load(p); }),
            20);
}

}  // namespace
}  // namespace tread
