#include "tread/io/DescriptionYaml.hpp"

#include <fstream>

#include <gtest/gtest.h>

#include "../common/TestData.hpp"

namespace tread {
namespace {

TEST(DescriptionYaml, TheShippedRobotsSensorLoadsAtTheRobotsMount) {
  const std::string path = (test::sourceDir() / "data/robots/tetra_ds.yaml").string();
  auto robot = loadRobotDescription(path);
  ASSERT_TRUE(robot) << robot.status().message();
  ASSERT_EQ(robot->sensors.size(), 1u);
  EXPECT_TRUE(robot->sensors[0].has_pose);
  auto sensor = loadRobotSensor(path, *robot);  // ../sensors/urg04lx.yaml, relative to the robot file
  ASSERT_TRUE(sensor) << sensor.status().message();
  EXPECT_EQ(sensor->id(), "urg04lx");
  EXPECT_DOUBLE_EQ(sensor->mount().pitch, robot->sensors[0].pose.pitch);
}

TEST(DescriptionYaml, RobotMountReplacesTheSensorFilesOnlyWhenGiven) {
  test::TempDir dir;
  std::ofstream(dir / "s.yaml")
      << "preset: urg04lx\nid: s\nmount: {x: 0.1, y: 0, z: 0.5, roll: 0, pitch: 1.0, yaw: 0}\n";
  const std::string fp = "footprint: [[-0.2, -0.2], [0.2, -0.2], [0.2, 0.2], [-0.2, 0.2]]\n";
  std::ofstream(dir / "with.yaml")
      << "name: a\n"
      << fp << "sensors:\n  - {name: f, sensor: s.yaml, mount: {z: 0.7, pitch: 1.2}}\n";
  std::ofstream(dir / "without.yaml") << "name: b\n" << fp << "sensors:\n  - {name: f, sensor: s.yaml}\n";
  for (const char* name : {"with.yaml", "without.yaml"}) {
    const std::string path = (dir / name).string();
    auto robot = loadRobotDescription(path);
    ASSERT_TRUE(robot) << robot.status().message();
    auto sensor = loadRobotSensor(path, *robot);
    ASSERT_TRUE(sensor) << sensor.status().message();
    const bool with = std::string(name) == "with.yaml";
    EXPECT_DOUBLE_EQ(sensor->mount().z, with ? 0.7 : 0.5) << name;
    EXPECT_DOUBLE_EQ(sensor->mount().pitch, with ? 1.2 : 1.0) << name;
  }
}

TEST(DescriptionYaml, RobotWithoutExactlyOneSensorFileIsBadInputNamingIt) {
  test::TempDir dir;
  const std::string fp = "footprint: [[-0.2, -0.2], [0.2, -0.2], [0.2, 0.2], [-0.2, 0.2]]\n";
  const std::pair<const char*, std::string> cases[] = {
      {"none.yaml", "name: n\n" + fp},
      {"two.yaml",
       "name: t\n" + fp + "sensors:\n  - {name: a, sensor: a.yaml}\n  - {name: b, sensor: b.yaml}\n"},
      {"nofile.yaml", "name: f\n" + fp + "sensors:\n  - {name: a}\n"}};
  for (const auto& [name, text] : cases) {
    const std::string path = (dir / name).string();
    std::ofstream(path) << text;
    auto robot = loadRobotDescription(path);
    ASSERT_TRUE(robot) << robot.status().message();
    auto sensor = loadRobotSensor(path, *robot);
    ASSERT_FALSE(sensor) << name;
    EXPECT_EQ(sensor.status().code(), StatusCode::BadInput) << name;
    EXPECT_NE(sensor.status().message().find(path), std::string::npos) << sensor.status().message();
  }
}

}  // namespace
}  // namespace tread
