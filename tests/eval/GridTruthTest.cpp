#include "tread/eval/GridTruth.hpp"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "TestData.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

const char* kObjects =
    "frame: world\n"
    "robot: {name: r, footprint: [[-0.25, -0.2], [0.25, -0.2], [0.25, 0.2], [-0.25, 0.2]], wheel_radius: "
    "0.05,\n"
    "        max_speed: 0.6, max_decel: 1.2, reaction_time: 0.15}\n"
    "objects:\n"
    "  - {id: 4, type: box, height: 0.02, obstacle: true, footprint: [[1, 0], [1.1, 0], [1.1, 0.1], [1, "
    "0.1]]}\n";

// A truth folder: objects.yaml as given, poses at the given stamps, a one-beam labels table.
void writeTruth(const fs::path& dir, const std::string& objects, const std::vector<int64_t>& stamps) {
  fs::create_directories(dir / "truth");
  std::ofstream(dir / "truth/objects.yaml") << objects;
  BeamTable poses, labels;
  poses.header.kind = "poses";
  poses.header.beam_count = 1;
  for (const char* c : {"x", "y", "yaw", "odom_x", "odom_y", "odom_yaw"})
    poses.header.columns.push_back({c, BeamColumnType::F32});
  labels.header.kind = "truth";
  labels.header.beam_count = 1;
  labels.header.columns = {
      {"class", BeamColumnType::U8}, {"hit_x", BeamColumnType::F32}, {"hit_y", BeamColumnType::F32}};
  for (int64_t t : stamps) {
    const float x = 0.01f * static_cast<float>(poses.records.size());
    poses.records.push_back({t, {{x}, {0.0f}, {0.0f}, {x + 1.0f}, {0.0f}, {0.1f}}});
    labels.records.push_back({t, {{0.0f}, {x}, {0.0f}}});
  }
  ASSERT_TRUE(writeBeamTable((dir / "truth/poses.tbt").string(), poses).isOk());
  ASSERT_TRUE(writeBeamTable((dir / "truth/labels.tbt").string(), labels).isOk());
}

TEST(GridTruth, ReadsTheRobotObjectsAndPosesOfABagOrItsTruthFolder) {
  test::TempDir dir;
  writeTruth(dir.path(), kObjects, {10, 20, 30});
  for (const fs::path& where : {dir.path(), dir.path() / "truth"}) {
    auto t = loadGridTruth(where.string());
    ASSERT_TRUE(t) << t.status().message();
    EXPECT_EQ(t->robot.name, "r");
    EXPECT_DOUBLE_EQ(t->robot.max_speed, 0.6);
    EXPECT_DOUBLE_EQ(t->robot.max_decel, 1.2);
    EXPECT_DOUBLE_EQ(t->robot.reaction_time, 0.15);
    EXPECT_DOUBLE_EQ(t->robot.frontX(), 0.25);
    ASSERT_EQ(t->objects.size(), 1u);
    EXPECT_EQ(t->objects[0].id, 4);
    EXPECT_TRUE(t->objects[0].obstacle);
    EXPECT_DOUBLE_EQ(t->objects[0].height, 0.02);
    ASSERT_EQ(t->poses.size(), 3u);
    EXPECT_EQ(t->poses[1].stamp_ns, 20);
    EXPECT_NEAR(t->poses[1].odom.x(), 1.01, 1e-6);
    EXPECT_NEAR(t->poses[1].odom.z(), 0.1, 1e-6);
    EXPECT_EQ(t->labels.records.size(), 3u);
  }
}

TEST(GridTruth, BadObjectsOrPosesAreBadInputNamingTheFile) {
  test::TempDir dir;
  const std::string good = kObjects;
  const std::pair<std::string, std::string> cases[] = {
      {good + "colour: red\n", "'colour'"},
      {"robot: {name: r}\nobjects: []\n", "'robot.footprint'"},
      {std::string(kObjects).replace(std::string(kObjects).find("[[1, 0], [1.1, 0], [1.1, 0.1], [1, 0.1]]"),
                                     40, "[[0, 0], [1, 1], [1, 0], [0, 1]]"),
       "convex"},
      {std::string(kObjects).replace(std::string(kObjects).find("obstacle: true, "), 16, ""),
       "'objects[0].obstacle'"},
      {std::string(kObjects).replace(std::string(kObjects).find("max_decel: 1.2"), 14, "max_decel: 0"),
       "max_decel"},
  };
  for (const auto& [text, key] : cases) {
    fs::remove_all(dir / "truth");
    writeTruth(dir.path(), text, {10, 20});
    auto t = loadGridTruth(dir.path().string());
    ASSERT_FALSE(t) << text;
    EXPECT_EQ(t.status().code(), StatusCode::BadInput) << text;
    EXPECT_NE(t.status().message().find("objects.yaml"), std::string::npos) << t.status().message();
    EXPECT_NE(t.status().message().find(key), std::string::npos) << t.status().message();
  }
  // Poses out of stamp order.
  fs::remove_all(dir / "truth");
  writeTruth(dir.path(), good, {10, 30, 20});
  auto t = loadGridTruth(dir.path().string());
  ASSERT_FALSE(t);
  EXPECT_NE(t.status().message().find("poses.tbt"), std::string::npos) << t.status().message();
  // A truth folder from before objects.yaml existed.
  fs::remove(dir / "truth/objects.yaml");
  t = loadGridTruth(dir.path().string());
  ASSERT_FALSE(t);
  EXPECT_EQ(t.status().code(), StatusCode::NotFound);
  EXPECT_NE(t.status().message().find("objects.yaml"), std::string::npos) << t.status().message();
}

}  // namespace
}  // namespace tread
