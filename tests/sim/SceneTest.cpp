#include "tread/sim/Scene.hpp"

#include <filesystem>
#include <fstream>
#include <numbers>

#include <gtest/gtest.h>

#include "TestData.hpp"

namespace tread {
namespace {

const char* kGood = R"(name: t
robot: ROBOT
materials:
  - {name: pvc}
  - {name: grass, vegetation_height: 0.05}
floor:
  material: pvc
  regions:
    - {material: grass, x_min: 1, x_max: 2, y_min: -1, y_max: 1}
obstacles:
  - {type: box, x: 1, y: 0, length: 0.1, width: 0.1, height: 0.01, material: pvc}
path:
  waypoints:
    - {x: 0, y: 0}
    - {x: 1, y: 0, speed: 0.5}
sensor:
  preset: urg04lx
  mount: {x: 0.2, z: 0.6, pitch: 1.2}
)";

std::string writeScene(const test::TempDir& dir, std::string text) {
  const std::string robot = (test::sourceDir() / "data/robots/tetra_ds.yaml").string();
  text.replace(text.find("ROBOT"), 5, robot);
  const std::string path = (dir / "scene.yaml").string();
  std::ofstream(path) << text;
  return path;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(Scene, LoadsAGoodScene) {
  test::TempDir dir;
  auto s = loadScene(writeScene(dir, kGood));
  ASSERT_TRUE(s) << s.status().message();
  EXPECT_EQ(s->materials.size(), 2u);
  EXPECT_EQ(s->obstacles.size(), 1u);
  EXPECT_EQ(s->path.size(), 2u);
  EXPECT_EQ(s->sensor.model.beamCount(), 682);
  EXPECT_DOUBLE_EQ(s->sensor.noise_sigma, 0.010);  // the preset's datasheet figure
  EXPECT_EQ(s->sensor.no_return, "below_min");
  EXPECT_EQ(s->robot.name, "tetra-ds");
  EXPECT_NEAR(s->sensor.model.mount().pitch, 1.2, 1e-12);
}

void expectBad(const std::string& text, const std::string& key, int line) {
  test::TempDir dir;
  auto s = loadScene(writeScene(dir, text));
  ASSERT_FALSE(s);
  EXPECT_EQ(s.status().code(), StatusCode::BadInput);
  const std::string m = s.status().message();
  EXPECT_NE(m.find("scene.yaml"), std::string::npos) << m;
  EXPECT_NE(m.find(key), std::string::npos) << m;
  EXPECT_NE(m.find("line " + std::to_string(line)), std::string::npos) << m;
}

TEST(Scene, UnknownKeyNamesKeyAndLine) {
  expectBad(replaced(kGood, "height: 0.01,", "height: 0.01, colour: red,"), "obstacles[0].colour", 11);
}

TEST(Scene, NegativeSizeNamesKeyAndLine) {
  expectBad(replaced(kGood, "height: 0.01", "height: -0.01"), "obstacles[0].height", 11);
}

TEST(Scene, NumbersBeyondASiteAreRejectedByKey) {
  // A typo of a few orders of magnitude must end in exit 2, not in a world that fills the memory or a drift
  // that never ends.
  expectBad(replaced(kGood, "length: 0.1,", "length: 1e12,"), "obstacles[0].length", 11);
  expectBad(replaced(kGood, "x_max: 2,", "x_max: 1e12,"), "floor.regions[0].x_max", 9);
  expectBad(replaced(kGood, "{x: 1, y: 0, speed: 0.5}", "{x: 1e9, y: 0, speed: 0.5}"), "path.waypoints[1].x",
            15);
}

TEST(Scene, OneWaypointIsRejected) {
  expectBad(replaced(kGood, "    - {x: 1, y: 0, speed: 0.5}\n", ""), "path.waypoints", 14);
}

TEST(Scene, MissingMaterialNamesKeyAndLine) {
  expectBad(replaced(kGood, "height: 0.01, material: pvc", "height: 0.01, material: marble"),
            "obstacles[0].material", 11);
  expectBad(replaced(kGood, "{material: grass,", "{material: moss,"), "floor.regions[0].material", 9);
}

TEST(Scene, SpeedAboveTheModelledLimitIsRejected) {
  expectBad(replaced(kGood, "speed: 0.5", "speed: 3.0"), "path.waypoints[1].speed", 15);
}

const char* kLidar3d = R"(lidar3d:
  preset: vlp16
  mount: {z: 1.0}
)";

TEST(Scene, Lidar3dSectionTakesThePresetAndWhatTheSceneSets) {
  test::TempDir dir;
  auto plain = loadScene(writeScene(dir, kGood));
  ASSERT_TRUE(plain) << plain.status().message();
  EXPECT_FALSE(plain->lidar3d) << "no lidar3d section: no 3D lidar";
  auto s = loadScene(writeScene(dir, std::string(kGood) + kLidar3d));
  ASSERT_TRUE(s) << s.status().message();
  ASSERT_TRUE(s->lidar3d);
  const SceneLidar3d& l = *s->lidar3d;
  EXPECT_EQ(l.preset, "vlp16");
  ASSERT_EQ(l.elevations.size(), 16u);
  EXPECT_NEAR(l.elevations.front(), -15.0 * std::numbers::pi / 180.0, 1e-12);
  EXPECT_NEAR(l.elevations.back(), 15.0 * std::numbers::pi / 180.0, 1e-12);
  EXPECT_EQ(l.columns, 1800);
  EXPECT_DOUBLE_EQ(l.rate_hz, 10.0);
  EXPECT_DOUBLE_EQ(l.noise_sigma, 0.02);
  EXPECT_DOUBLE_EQ(l.range_max, 100.0);
  EXPECT_DOUBLE_EQ(l.mount.z, 1.0);
  EXPECT_EQ(l.topic, "/points");
  EXPECT_EQ(l.frame_id, "velodyne");
  // At 20 Hz the VLP-16 fires half as many columns per turn.
  auto fast = loadScene(writeScene(dir, std::string(kGood) + kLidar3d +
                                            "  rate: 20\n  noise_sigma: 0.03\n  topic: /velodyne_points\n"
                                            "  frame_id: lidar\n  range_min: 1\n  range_max: 50\n"));
  ASSERT_TRUE(fast) << fast.status().message();
  EXPECT_EQ(fast->lidar3d->columns, 900);
  EXPECT_DOUBLE_EQ(fast->lidar3d->noise_sigma, 0.03);
  EXPECT_EQ(fast->lidar3d->topic, "/velodyne_points");
  EXPECT_EQ(fast->lidar3d->frame_id, "lidar");
  EXPECT_DOUBLE_EQ(fast->lidar3d->range_min, 1.0);
  EXPECT_DOUBLE_EQ(fast->lidar3d->range_max, 50.0);
}

TEST(Scene, BadLidar3dKeysNameTheKeyAndLine) {
  // The section starts at line 19 of the scene; its keys follow.
  const std::string base = std::string(kGood) + kLidar3d;
  const std::pair<std::string, std::pair<std::string, int>> cases[] = {
      {"  colour: red\n", {"lidar3d.colour", 22}},
      {"  rate: 30\n", {"lidar3d.rate", 22}},
      {"  rate: fast\n", {"lidar3d.rate", 22}},
      {"  noise_sigma: -0.01\n", {"lidar3d.noise_sigma", 22}},
      {"  range_min: 20\n  range_max: 10\n", {"lidar3d.range_max", 23}},
      {"  topic: /scan\n", {"lidar3d.topic", 22}},
      {"  topic: points\n", {"lidar3d.topic", 22}},
      {"  frame_id: laser\n", {"lidar3d.frame_id", 22}},
      {"  frame_id: [a]\n", {"lidar3d.frame_id", 22}},
  };
  for (const auto& [extra, want] : cases) expectBad(base + extra, want.first, want.second);
  expectBad(replaced(base, "preset: vlp16", "preset: hdl32"), "lidar3d.preset", 20);
  expectBad(replaced(base, "  preset: vlp16\n", ""), "lidar3d.preset", 20);
  expectBad(replaced(base, "mount: {z: 1.0}", "mount: {z: 1000}"), "lidar3d.mount.z", 21);
  expectBad(replaced(base, "mount: {z: 1.0}", "mount: {height: 1}"), "lidar3d.mount.height", 21);
  expectBad(std::string(kGood) + "lidar3d: vlp16\n", "lidar3d", 19);
}

TEST(Scene, ValidateSceneChecksALidar3dBuiltInCode) {
  test::TempDir dir;
  auto s = loadScene(writeScene(dir, std::string(kGood) + kLidar3d));
  ASSERT_TRUE(s) << s.status().message();
  EXPECT_TRUE(validateScene(*s).isOk());
  Scene too_many = *s;
  too_many.lidar3d->columns = 10000;  // 16 x 10000 beams: beyond the beam table's bound of one record
  EXPECT_EQ(validateScene(too_many).code(), StatusCode::BadInput);
  EXPECT_NE(validateScene(too_many).message().find("100000"), std::string::npos)
      << validateScene(too_many).message();
  Scene unsorted = *s;
  std::swap(unsorted.lidar3d->elevations[0], unsorted.lidar3d->elevations[1]);
  EXPECT_EQ(validateScene(unsorted).code(), StatusCode::BadInput);
  Scene same_frame = *s;
  same_frame.lidar3d->frame_id = same_frame.sensor.frame_id;
  EXPECT_EQ(validateScene(same_frame).code(), StatusCode::BadInput);
}

TEST(Scene, ShippedScenesLoad) {
  const auto dir = test::sourceDir() / "data/scenes";
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    auto s = loadScene(e.path().string());
    EXPECT_TRUE(s) << e.path() << ": " << s.status().message();
    ++n;
  }
  EXPECT_GE(n, 8);
}

TEST(Scene, CommandLineExitsTwoOnBadScene) {
  test::TempDir dir;
  const std::string path = writeScene(dir, replaced(kGood, "height: 0.01", "height: -0.01"));
  const auto r = test::runTread("simulate --scene '" + path + "' --out '" + (dir / "bag").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("obstacles[0].height"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line 11"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "bag"));
}

TEST(Scene, ADriveFileReplacesThePathOnly) {
  test::TempDir dir;
  auto s = loadScene(writeScene(dir, kGood));
  ASSERT_TRUE(s) << s.status().message();
  const std::string drive = (dir / "drive.yaml").string();
  std::ofstream(drive) << "path:\n  yaw_rate: 0.5\n  waypoints:\n    - {x: 0, y: 1, wait: 2}\n"
                          "    - {x: 2, y: 1, speed: 0.3}\n    - {x: 2, y: -1, speed: 0.4}\n";
  Scene driven = *s;
  ASSERT_TRUE(loadScenePath(drive, driven).isOk());
  ASSERT_EQ(driven.path.size(), 3u);
  EXPECT_DOUBLE_EQ(driven.path[0].y, 1.0);
  EXPECT_DOUBLE_EQ(driven.path[0].wait, 2.0);
  EXPECT_DOUBLE_EQ(driven.path[2].speed, 0.4);
  EXPECT_DOUBLE_EQ(driven.yaw_rate, 0.5);
  EXPECT_EQ(driven.obstacles.size(), s->obstacles.size()) << "the world is unchanged";
  EXPECT_TRUE(validateScene(driven).isOk());
  // A bad drive names the file and key and leaves the scene as it was.
  std::ofstream(drive) << "path:\n  waypoints:\n    - {x: 0, y: 0}\n    - {x: 1, y: 0, speed: 9}\n";
  Scene kept = *s;
  const Status bad = loadScenePath(drive, kept);
  EXPECT_EQ(bad.code(), StatusCode::BadInput);
  EXPECT_NE(bad.message().find("path.waypoints[1].speed"), std::string::npos) << bad.message();
  EXPECT_EQ(kept.path.size(), s->path.size());
  std::ofstream(drive) << "path:\n  waypoints: [{x: 0, y: 0}, {x: 1, y: 0}]\nextra: 1\n";
  EXPECT_EQ(loadScenePath(drive, kept).code(), StatusCode::BadInput) << "unknown keys are refused";
}

TEST(Scene, ShippedDrivesLoadOnTheirScenes) {
  // Drives are named SCENE_WHAT.yaml (indoor_hall_train, box_field_0.2): the longest prefix before an
  // underscore that names a shipped scene is the scene the drive is for.
  const auto dir = test::sourceDir() / "data/drives";
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string stem = e.path().stem().string();
    std::filesystem::path scene;
    for (auto cut = stem.rfind('_'); cut != std::string::npos && cut > 0; cut = stem.rfind('_', cut - 1)) {
      const auto candidate = test::sourceDir() / "data/scenes" / (stem.substr(0, cut) + ".yaml");
      if (std::filesystem::exists(candidate)) {
        scene = candidate;
        break;
      }
    }
    ASSERT_FALSE(scene.empty()) << e.path()
                                << ": drives are named SCENE_WHAT.yaml after a scene of data/scenes";
    auto s = loadScene(scene.string());
    ASSERT_TRUE(s) << s.status().message();
    EXPECT_TRUE(loadScenePath(e.path().string(), *s).isOk()) << e.path();
    ++n;
  }
  EXPECT_GE(n, 4);
}

TEST(Scene, FlatFloorSceneIsStatic) {
  const Scene s = flatFloorScene("lms111", 0.8, 0.96, 2.0, 7);
  EXPECT_TRUE(validateScene(s).isOk());
  EXPECT_EQ(s.sensor.model.beamCount(), 541);
  EXPECT_DOUBLE_EQ(s.sensor.model.mount().z, 0.8);
  EXPECT_EQ(s.path.front().x, s.path.back().x);
  EXPECT_THROW(flatFloorScene("nope", 0.8, 0.9, 1.0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace tread
