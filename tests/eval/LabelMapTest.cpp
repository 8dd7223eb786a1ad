#include "tread/eval/LabelMap.hpp"

#include <fstream>

#include <gtest/gtest.h>

#include "TestData.hpp"

namespace tread {
namespace {

std::string writeFile(const test::TempDir& tmp, const std::string& text) {
  const auto p = (tmp / "map.yaml").string();
  std::ofstream(p) << text;
  return p;
}

TEST(LabelMap, ShippedCasiaMap) {
  auto m = LabelMap::load((test::sourceDir() / "data/label_maps/casia.yaml").string());
  ASSERT_TRUE(m) << m.status().message();
  EXPECT_EQ(m->dataset(), "casia");
  EXPECT_EQ(m->classify(0), TruthLabel::Traversable);
  EXPECT_EQ(m->classify(1), TruthLabel::Obstacle);
  EXPECT_EQ(m->classify(-1), TruthLabel::Ignored);
  EXPECT_EQ(m->classify(2), TruthLabel::Ignored);
  EXPECT_FALSE(m->classify(7).has_value());
  EXPECT_EQ(m->name(1), "curb");
  EXPECT_EQ(m->obstacleType(1), 1);
  EXPECT_EQ(m->obstacleType(0), 0);
  EXPECT_EQ(m->obstacleTypeNames().at(1), "curb");
}

TEST(LabelMap, ShippedSemanticKittiMap) {
  auto m = LabelMap::load((test::sourceDir() / "data/label_maps/semantickitti.yaml").string());
  ASSERT_TRUE(m) << m.status().message();
  EXPECT_EQ(m->classify(40), TruthLabel::Traversable);
  EXPECT_EQ(m->classify(10), TruthLabel::Obstacle);
  EXPECT_EQ(m->classify(0), TruthLabel::Ignored);
}

TEST(LabelMap, UnknownKeyNamesFileAndLine) {
  test::TempDir tmp;
  auto m = LabelMap::load(writeFile(tmp, "dataset: casia\ntraversable: [0]\nobstacles: [1]\n"));
  ASSERT_FALSE(m);
  EXPECT_EQ(m.status().code(), StatusCode::BadInput);
  EXPECT_NE(m.status().message().find("map.yaml"), std::string::npos);
  EXPECT_NE(m.status().message().find("obstacles"), std::string::npos);
}

TEST(LabelMap, IdInTwoListsIsAnError) {
  test::TempDir tmp;
  auto m = LabelMap::load(writeFile(tmp, "dataset: casia\ntraversable: [0]\nobstacle: [1, 0]\n"));
  ASSERT_FALSE(m);
  EXPECT_NE(m.status().message().find("twice"), std::string::npos);
}

TEST(LabelMap, BadDatasetAndNonIntegerId) {
  test::TempDir tmp;
  EXPECT_FALSE(LabelMap::load(writeFile(tmp, "dataset: nuscenes\ntraversable: [0]\n")));
  EXPECT_FALSE(LabelMap::load(writeFile(tmp, "dataset: casia\ntraversable: [0.5]\n")));
  EXPECT_FALSE(LabelMap::load(writeFile(tmp, "dataset: casia\n")));
  EXPECT_EQ(LabelMap::load((tmp / "absent.yaml").string()).status().code(), StatusCode::NotFound);
}

}  // namespace
}  // namespace tread
