#include "tread/io/DescriptionYaml.hpp"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "../common/TestData.hpp"
#include "tread/core/Limits.hpp"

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

TEST(DescriptionYaml, AMixedSensorRobotsScanSensorIsItsOneEntryWithAFileAndNamesItsFeaturesAndTraining) {
  test::TempDir dir;
  std::ofstream(dir / "s.yaml") << "preset: urg04lx\nid: s\n";
  const std::string fp = "footprint: [[-0.2, -0.2], [0.2, -0.2], [0.2, 0.2], [-0.2, 0.2]]\n";
  const std::string path = (dir / "mixed.yaml").string();
  std::ofstream(path)
      << "name: m\n"
      << fp
      << "sensors:\n  - {name: velodyne, mount: {z: 1.1}}\n"
         "  - {name: front, sensor: s.yaml, features: f/features.yaml, training: t/training.yaml,\n"
         "     mount: {z: 0.3}}\n";
  auto robot = loadRobotDescription(path);
  ASSERT_TRUE(robot) << robot.status().message();
  auto sensor = loadRobotSensor(path, *robot);
  ASSERT_TRUE(sensor) << sensor.status().message();
  EXPECT_EQ(sensor->id(), "s");
  EXPECT_DOUBLE_EQ(sensor->mount().z, 0.3);
  EXPECT_EQ(robotFeaturesFile(path, *robot), (dir / "f/features.yaml").string());
  EXPECT_EQ(robotTrainingFile(path, *robot), (dir / "t/training.yaml").string());
  robot->sensors[1].features.clear();
  EXPECT_EQ(robotFeaturesFile(path, *robot), "");
  robot->sensors[1].training.clear();
  EXPECT_EQ(robotTrainingFile(path, *robot), "");
}

TEST(DescriptionYaml, EveryShippedDescriptionLoads) {
  for (const char* dir : {"data/sensors", "data/robots"})
    for (const auto& e : std::filesystem::directory_iterator(test::sourceDir() / dir)) {
      const std::string path = e.path().string();
      if (std::string(dir) == "data/sensors") {
        auto s = loadSensorDescription(path);
        EXPECT_TRUE(s) << s.status().message();
      } else {
        auto r = loadRobotDescription(path);
        EXPECT_TRUE(r) << r.status().message();
      }
    }
  auto casia = loadSensorDescription((test::sourceDir() / "baseline/config/casia-vlp16.yaml").string());
  EXPECT_TRUE(casia) << casia.status().message();
}

TEST(DescriptionYaml, SelfMaskAnglesAndBoxReachTheSensorModel) {
  test::TempDir dir;
  const std::string path = (dir / "s.yaml").string();
  std::ofstream(path) << "preset: urg04lx\n"
                      << "self_mask:\n"
                      << "  angles: [[-2.09, -1.9], [1.9, 2.09]]\n"
                      << "  box: {min: [-0.2, -0.3, -0.1], max: [0.4, 0.3, 0.5]}\n";
  auto s = loadSensorDescription(path);
  ASSERT_TRUE(s) << s.status().message();
  const SelfBodyMask& m = s->selfMask();
  ASSERT_EQ(m.angle_ranges.size(), 2u);
  EXPECT_DOUBLE_EQ(m.angle_ranges[0].first, -2.09);
  EXPECT_DOUBLE_EQ(m.angle_ranges[0].second, -1.9);
  EXPECT_DOUBLE_EQ(m.angle_ranges[1].first, 1.9);
  EXPECT_TRUE(m.masksAngle(2.0));
  EXPECT_FALSE(m.masksAngle(0.0));
  ASSERT_TRUE(m.base_box.has_value());
  EXPECT_TRUE(m.base_box->min().isApprox(Eigen::Vector3d(-0.2, -0.3, -0.1)));
  EXPECT_TRUE(m.base_box->max().isApprox(Eigen::Vector3d(0.4, 0.3, 0.5)));

  // Either part alone; none at all is an empty mask.
  std::ofstream(path, std::ios::trunc)
      << "preset: urg04lx\nself_mask: {box: {min: [0, 0, 0], max: [1, 1, 1]}}\n";
  s = loadSensorDescription(path);
  ASSERT_TRUE(s) << s.status().message();
  EXPECT_TRUE(s->selfMask().angle_ranges.empty());
  EXPECT_TRUE(s->selfMask().base_box.has_value());
  std::ofstream(path, std::ios::trunc) << "preset: urg04lx\n";
  s = loadSensorDescription(path);
  ASSERT_TRUE(s) << s.status().message();
  EXPECT_TRUE(s->selfMask().empty());
}

TEST(DescriptionYaml, BadSelfMaskIsBadInputNamingTheKeyAndLine) {
  test::TempDir dir;
  const std::string path = (dir / "s.yaml").string();
  const std::pair<const char*, const char*> cases[] = {
      {"self_mask:\n  angles: [[1.9, -1.9]]\n", "'self_mask.angles'"},
      {"self_mask:\n  angles: [[0, .nan]]\n", "'self_mask.angles'"},
      {"self_mask:\n  angles: [0.1, 0.2]\n", "'self_mask.angles'"},
      {"self_mask:\n  box: {min: [0, 0, 0]}\n", "'self_mask.box.max'"},
      {"self_mask:\n  box: {min: [0, 0, 1], max: [1, 1, 0]}\n", "'self_mask.box.max'"},
      {"self_mask:\n  box: {min: [0, 0, 0], max: [1, 1, 1], mid: [0, 0, 0]}\n", "'self_mask.box.mid'"},
      {"self_mask:\n  angle: [[0, 1]]\n", "'self_mask.angle'"},
      {"self_mask: [0, 1]\n", "'self_mask'"},
  };
  for (const auto& [text, key] : cases) {
    std::ofstream(path, std::ios::trunc) << "preset: urg04lx\n" << text;
    auto s = loadSensorDescription(path);
    ASSERT_FALSE(s) << text;
    EXPECT_EQ(s.status().code(), StatusCode::BadInput) << text;
    EXPECT_NE(s.status().message().find(key), std::string::npos) << s.status().message();
    EXPECT_NE(s.status().message().find(path + ": line "), std::string::npos) << s.status().message();
  }
}

TEST(DescriptionYaml, RobotStoppingFiguresLoadWithDefaultsAndRanges) {
  test::TempDir dir;
  const std::string path = (dir / "r.yaml").string();
  const std::string base = "name: r\nfootprint: [[0, 0], [1, 0], [1, 1]]\n";
  std::ofstream(path) << base << "max_speed: 1.5\nmax_decel: 0.75\nreaction_time: 0.25\n";
  auto r = loadRobotDescription(path);
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_DOUBLE_EQ(r->max_speed, 1.5);
  EXPECT_DOUBLE_EQ(r->max_decel, 0.75);
  EXPECT_DOUBLE_EQ(r->reaction_time, 0.25);
  EXPECT_DOUBLE_EQ(r->stoppingDistanceAt(r->max_speed), 1.5 * 1.5 / 1.5 + 1.5 * 0.25);
  std::ofstream(path, std::ios::trunc) << base;
  r = loadRobotDescription(path);
  ASSERT_TRUE(r) << r.status().message();
  const RobotModel defaults;
  EXPECT_EQ(r->max_speed, defaults.max_speed);
  EXPECT_EQ(r->max_decel, defaults.max_decel);
  EXPECT_EQ(r->reaction_time, defaults.reaction_time);
  const std::pair<const char*, const char*> bad[] = {
      {"max_speed: 0", "'max_speed'"},
      {"max_speed: 51", "'max_speed'"},
      {"max_decel: -1", "'max_decel'"},
      {"max_decel: 0", "'max_decel'"},
      {"reaction_time: -0.1", "'reaction_time'"},
      {"reaction_time: fast", "'reaction_time'"},
  };
  for (const auto& [line, key] : bad) {
    std::ofstream(path, std::ios::trunc) << base << line << "\n";
    auto b = loadRobotDescription(path);
    ASSERT_FALSE(b) << line;
    EXPECT_EQ(b.status().code(), StatusCode::BadInput) << line;
    EXPECT_NE(b.status().message().find(key), std::string::npos) << b.status().message();
    EXPECT_NE(b.status().message().find(path + ": line 3"), std::string::npos) << b.status().message();
  }
  // Every shipped robot states its own figures (not the defaults by omission).
  for (const auto& e : std::filesystem::directory_iterator(test::sourceDir() / "data/robots")) {
    std::ifstream in(e.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (const char* key : {"\nmax_speed:", "\nmax_decel:", "\nreaction_time:"})
      EXPECT_NE(text.find(key), std::string::npos) << e.path() << " lacks " << key;
  }
}

TEST(DescriptionYaml, FootprintMustBeASimplePolygon) {
  test::TempDir dir;
  const std::string path = (dir / "r.yaml").string();
  const std::pair<const char*, const char*> cases[] = {
      {"[[0, 0], [1, 1], [1, 0], [0, 1]]", "crosses itself"},
      {"[[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]]", "repeats point"},
      {"[[0, 0], [1, 0], [2, 0]]", "folds back"},
      {"[[0, 0], [1, 0]]", "at least three"},
      {"[[0, 0], [1, 0], [1, 1], [0.5, -1], [0, 1]]", "crosses itself"},
  };
  for (const auto& [fp, why] : cases) {
    std::ofstream(path, std::ios::trunc) << "name: r\nfootprint: " << fp << "\n";
    auto r = loadRobotDescription(path);
    ASSERT_FALSE(r) << fp;
    EXPECT_NE(r.status().message().find("'footprint'"), std::string::npos) << r.status().message();
    EXPECT_NE(r.status().message().find(why), std::string::npos) << r.status().message();
  }
}

// A description above the YAML size bound (doc/formats.md, "Bounds") is refused on its size, before the
// parser sees a byte: a sparse file holds the claim without using the disk.
TEST(DescriptionYaml, AFileAboveTheYamlBoundIsRefusedBeforeParsing) {
  test::TempDir tmp;
  const auto path = tmp / "huge.yaml";
  test::writeBytes(path, "preset: urg04lx\n");
  std::filesystem::resize_file(path, kMaxYamlBytes + 1);
  auto s = loadSensorDescription(path.string());
  ASSERT_FALSE(s);
  EXPECT_EQ(s.status().code(), StatusCode::BadInput);
  EXPECT_NE(s.status().message().find(path.string()), std::string::npos) << s.status().message();
  EXPECT_NE(s.status().message().find(std::to_string(kMaxYamlBytes)), std::string::npos)
      << s.status().message();
}

}  // namespace
}  // namespace tread
