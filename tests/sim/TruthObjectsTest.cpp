#include "tread/sim/TruthObjects.hpp"

#include <cmath>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "tread/core/Polygon.hpp"

namespace tread {
namespace {

SceneObstacle obstacle(const std::string& type, double x, double y, double height, double depth = 0.0) {
  SceneObstacle o;
  o.type = type;
  o.x = x;
  o.y = y;
  o.height = height;
  o.depth = depth;
  o.material = "floor";
  return o;
}

// A flat floor with a 1 cm and a 2 cm box, a drain, a pole and a rotated wall, for a robot with 1 cm steps.
Scene objectScene() {
  Scene s = flatFloorScene("urg04lx", 0.6, 1.2, 1.0, 1);
  s.robot.name = "step-1cm";
  s.robot.footprint = {{-0.25, -0.2}, {0.25, -0.2}, {0.25, 0.2}, {-0.25, 0.2}};
  s.robot.wheel_radius = 0.075;
  s.robot.max_step_up = s.robot.max_step_down = 0.01;
  s.obstacles = {obstacle("box", 1.0, 0.0, 0.01), obstacle("box", 2.0, 0.5, 0.02),
                 obstacle("drain", 3.0, 0.0, 0.0, 0.05), obstacle("pole", 4.0, 1.0, 1.0)};
  SceneObstacle wall = obstacle("wall", 5.0, -1.0, 2.0);
  wall.length = 2.0;
  wall.yaw = std::atan2(1.0, 1.0);
  s.obstacles.push_back(wall);
  return s;
}

TEST(TruthObjects, ObstacleFlagFollowsThePerBeamRuleForTheScenesRobot) {
  const Scene s = objectScene();
  ASSERT_TRUE(validateScene(s).isOk()) << validateScene(s).message();
  const SceneGeometry g(s);
  const auto objects = truthObjects(s, g);
  ASSERT_EQ(objects.size(), 5u);
  // 1 cm is within the robot's step limit (not more than 1 cm), 2 cm is not; a 5 cm drain, a pole, a wall
  // are.
  EXPECT_FALSE(objects[0].obstacle);
  EXPECT_TRUE(objects[1].obstacle);
  EXPECT_TRUE(objects[2].obstacle);
  EXPECT_TRUE(objects[3].obstacle);
  EXPECT_TRUE(objects[4].obstacle);
  EXPECT_DOUBLE_EQ(objects[0].height, 0.01);
  EXPECT_DOUBLE_EQ(objects[1].height, 0.02);
  EXPECT_DOUBLE_EQ(objects[2].height, -0.05);
  EXPECT_EQ(objects[2].type, "drain");
  // The same scene for a robot that climbs 3 cm: the 2 cm box is traversable.
  Scene tall = s;
  tall.robot.max_step_up = tall.robot.max_step_down = 0.03;
  const SceneGeometry g3(tall);
  EXPECT_FALSE(truthObjects(tall, g3)[1].obstacle);
  EXPECT_TRUE(truthObjects(tall, g3)[2].obstacle);  // 5 cm drain
}

TEST(TruthObjects, FootprintsAreTheWorldOutlines) {
  const Scene s = objectScene();
  const SceneGeometry g(s);
  const auto objects = truthObjects(s, g);
  // The 10 cm box at (2, 0.5): corners 5 cm around it.
  ASSERT_EQ(objects[1].footprint.size(), 4u);
  EXPECT_TRUE(objects[1].footprint[0].isApprox(Eigen::Vector2d(1.95, 0.45)));
  EXPECT_TRUE(objects[1].footprint[2].isApprox(Eigen::Vector2d(2.05, 0.55)));
  // The wall turned by 45 deg: its end 1 m along the diagonal from the centre lies within the outline.
  const Eigen::Vector2d end(5.0 + std::sqrt(0.5) * 0.99, -1.0 + std::sqrt(0.5) * 0.99);
  EXPECT_TRUE(polygonContains(objects[4].footprint, end));
  EXPECT_FALSE(polygonContains(objects[4].footprint, Eigen::Vector2d(5.99, -1.0)));
  // The pole's outline stays inside its disc.
  ASSERT_EQ(objects[3].footprint.size(), 16u);
  for (const auto& p : objects[3].footprint) EXPECT_LE((p - Eigen::Vector2d(4.0, 1.0)).norm(), 0.05 + 1e-12);
}

TEST(TruthObjects, YamlListsTheRobotAndEveryObject) {
  Scene s = objectScene();
  s.robot.max_speed = 0.7;
  s.robot.max_decel = 0.9;
  s.robot.reaction_time = 0.2;
  const SceneGeometry g(s);
  const YAML::Node y = YAML::Load(truthObjectsYaml(s, truthObjects(s, g)));
  EXPECT_EQ(y["frame"].as<std::string>(), "world");
  EXPECT_EQ(y["robot"]["name"].as<std::string>(), "step-1cm");
  EXPECT_DOUBLE_EQ(y["robot"]["max_speed"].as<double>(), 0.7);
  EXPECT_DOUBLE_EQ(y["robot"]["max_decel"].as<double>(), 0.9);
  EXPECT_DOUBLE_EQ(y["robot"]["reaction_time"].as<double>(), 0.2);
  EXPECT_EQ(y["robot"]["footprint"].size(), 4u);
  ASSERT_EQ(y["objects"].size(), 5u);
  EXPECT_EQ(y["objects"][1]["id"].as<int>(), 1);
  EXPECT_EQ(y["objects"][1]["type"].as<std::string>(), "box");
  EXPECT_DOUBLE_EQ(y["objects"][1]["height"].as<double>(), 0.02);
  EXPECT_TRUE(y["objects"][1]["obstacle"].as<bool>());
  EXPECT_FALSE(y["objects"][0]["obstacle"].as<bool>());
  EXPECT_DOUBLE_EQ(y["objects"][1]["footprint"][0][0].as<double>(), 1.95);
}

}  // namespace
}  // namespace tread
