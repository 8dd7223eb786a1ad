#include "tread/runtime/MaterialMap.hpp"

#include <fstream>

#include <gtest/gtest.h>

#include "../common/TestData.hpp"

namespace tread {
namespace {

Expected<MaterialMap> loadText(const test::TempDir& dir, const std::string& text) {
  std::ofstream(dir / "map.yaml") << text;
  return MaterialMap::load((dir / "map.yaml").string());
}

TEST(MaterialMap, LaterPolygonsWinAndTheDefaultFillsTheRest) {
  test::TempDir dir;
  auto m = loadText(dir,
                    "default: asphalt\n"
                    "materials:\n"
                    "  - {name: granite, frame: odom, polygon: [[0, 0], [10, 0], [10, 10], [0, 10]]}\n"
                    "  - {name: wood, polygon: [[2, 2], [4, 2], [4, 4], [2, 4]]}\n"
                    "  - {name: granite, polygon: [[3, 3], [5, 3], [5, 5]]}\n");
  ASSERT_TRUE(m) << m.status().message();
  EXPECT_EQ(m->names(), (std::vector<std::string>{"granite", "wood", "asphalt"}));
  EXPECT_EQ(m->materialAt(1, 1).material, 0);
  EXPECT_EQ(m->materialAt(2.5, 2.5).material, 1);
  EXPECT_EQ(m->materialAt(3.9, 3.5).material, 0) << "the later granite triangle wins over wood";
  EXPECT_EQ(m->materialAt(-1, 0).material, 2);
  EXPECT_EQ(m->materialAt(2.5, 3.0).probability, 1.0f);
}

TEST(MaterialMap, WithoutDefaultPointsOutsideHaveNone) {
  test::TempDir dir;
  auto m = loadText(dir, "materials:\n  - {name: pvc, polygon: [[0, 0], [1, 0], [0, 1]]}\n");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->materialAt(5, 5).material, -1);
  EXPECT_FALSE(m->defaultMaterial());
}

TEST(MaterialMap, BadFilesNameFileLineAndKey) {
  test::TempDir dir;
  const auto bad = [&](const std::string& text, const std::string& what) {
    auto m = loadText(dir, text);
    ASSERT_FALSE(m) << text;
    EXPECT_EQ(m.status().code(), StatusCode::BadInput) << m.status().message();
    EXPECT_NE(m.status().message().find("map.yaml"), std::string::npos) << m.status().message();
    EXPECT_NE(m.status().message().find(what), std::string::npos) << m.status().message();
  };
  bad("materials: []\n", "materials");
  bad("default: pvc\n", "materials");
  bad("materials:\n  - {name: pvc, frame: map, polygon: [[0, 0], [1, 0], [0, 1]]}\n", "frame");
  bad("materials:\n  - {name: pvc, polygon: [[0, 0], [1, 0]]}\n", "polygon");
  bad("materials:\n  - {name: pvc, polygon: [[0, 0], [1, 0], [0]]}\n", "polygon");
  bad("materials:\n  - {polygon: [[0, 0], [1, 0], [0, 1]]}\n", "name");
  bad("materials:\n  - {name: pvc, polygon: [[0, 0], [1, 0], [0, 1]], colour: red}\n", "colour");
  bad("materials:\n  - {name: pvc, polygon: [[0, 0], [1, 0], [0, 1]]}\nextra: 1\n", "extra");
  bad("materials:\n  - {name: pvc, polygon: [[0, 0], [1, 0], [0, 1]]}\n  - {name: x, polygon: 3}\n",
      "line 3");
  // A region must be a simple polygon (the even-odd test of a crossing one depends on the rule), and its
  // name a store key.
  bad("materials:\n  - {name: pvc, polygon: [[0, 0], [10, 10], [10, 0], [0, 10]]}\n", "crosses itself");
  bad("materials:\n  - {name: pvc, polygon: [[0, 0], [1, 0], [2, 0]]}\n", "folds back on itself");
  bad("materials:\n  - {name: pvc, polygon: [[0, 0], [0, 0], [1, 1]]}\n", "repeats point 0");
  bad("materials:\n  - {name: ../x, polygon: [[0, 0], [1, 0], [0, 1]]}\n", "material key '../x'");
}

TEST(MaterialMap, MissingFileIsNotFound) {
  EXPECT_EQ(MaterialMap::load("/no/such/map.yaml").status().code(), StatusCode::NotFound);
}

}  // namespace
}  // namespace tread
