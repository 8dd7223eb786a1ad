// `tread features` and `tread features fit-gp` end to end on a simulated bag and on a real one.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "../common/TestData.hpp"
#include "tread/features/FeatureConfigFile.hpp"
#include "tread/io/BeamTableFile.hpp"
#include "tread/sim/Simulator.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

/// A few seconds of the indoor hall (URG-04LX, 682 beams): 1 s standing, then driving.
std::string simulateBag(const test::TempDir& dir, double seconds) {
  auto scene = loadScene((test::sourceDir() / "data/scenes/indoor_hall.yaml").string());
  EXPECT_TRUE(scene) << scene.status().message();
  if (!scene) return "";
  scene->duration = seconds;
  const std::string bag = (dir / "bag").string();
  const Status s = writeSimulation(*scene, 3, bag, BagStorage::Sqlite3);
  EXPECT_TRUE(s) << s.message();
  return bag;
}

/// Checks a features table: shape, finite values, and the documented meaning of the flags.
struct TableCounts {
  int64_t scans = 0, valid = 0, d_valid = 0, invalid_range = 0;
};
TableCounts checkFeatureTable(const BeamTable& t, int beams) {
  TableCounts c;
  EXPECT_EQ(t.header.kind, "features");
  EXPECT_EQ(t.header.beam_count, beams);
  const int col_d = t.header.columnIndex("d"), col_r = t.header.columnIndex("r");
  const int col_valid = t.header.columnIndex("valid"), col_dv = t.header.columnIndex("d_valid");
  const int col_reason = t.header.columnIndex("reason");
  const int col_step = t.header.columnIndex("step"), col_score = t.header.columnIndex("score");
  for (const char* n : {"d", "r", "residual", "height", "x", "y", "z", "step", "score", "valid", "d_valid",
                        "ground", "reason"})
    EXPECT_GE(t.header.columnIndex(n), 0) << n;
  if (col_d < 0 || col_r < 0 || col_valid < 0 || col_dv < 0 || col_reason < 0 || col_step < 0 ||
      col_score < 0)
    return c;
  c.scans = static_cast<int64_t>(t.records.size());
  for (const BeamTableRecord& rec : t.records) {
    EXPECT_EQ(rec.columns.size(), t.header.columns.size());
    for (const auto& col : rec.columns) EXPECT_EQ(static_cast<int>(col.size()), beams);
    for (int i = 0; i < beams; ++i) {
      const auto b = static_cast<size_t>(i);
      // Nothing is NaN anywhere: unavailable values are written as 0.
      for (size_t k = 0; k < rec.columns.size(); ++k)
        if (!std::isfinite(rec.columns[k][b])) {
          ADD_FAILURE() << "non-finite " << t.header.columns[k].name << " at stamp " << rec.stamp_ns
                        << " beam " << i;
          return c;
        }
      const bool valid = rec.columns[static_cast<size_t>(col_valid)][b] != 0.0f;
      const bool dv = rec.columns[static_cast<size_t>(col_dv)][b] != 0.0f;
      const int reason = static_cast<int>(rec.columns[static_cast<size_t>(col_reason)][b]);
      c.valid += valid;
      c.d_valid += dv;
      c.invalid_range += reason == 1;
      if (valid) {
        EXPECT_GE(rec.columns[static_cast<size_t>(col_r)][b], 0.0f);
      }
      if (dv) {
        EXPECT_GE(rec.columns[static_cast<size_t>(col_d)][b], 0.0f);
      }
      if (!dv) {
        EXPECT_EQ(rec.columns[static_cast<size_t>(col_d)][b], 0.0f);
      }
      const float step = rec.columns[static_cast<size_t>(col_step)][b];
      const float score = rec.columns[static_cast<size_t>(col_score)][b];
      EXPECT_GE(step, 0.0f);
      EXPECT_GE(score, 0.0f);
      if (!valid) {
        EXPECT_EQ(score, 0.0f) << "beam " << i;
      }
      if (reason == 1) {
        EXPECT_EQ(step, 0.0f) << "beam " << i;
      }
      if (reason == 1) {
        EXPECT_FALSE(valid || dv) << "beam " << i;
      }
      if (reason == 0) {
        EXPECT_TRUE(valid && dv) << "beam " << i;
      }
      EXPECT_TRUE(reason >= 0 && reason <= 3);
    }
  }
  return c;
}

TEST(FeaturesCommand, SimulatedBagGivesACompleteFiniteTable) {
  test::TempDir dir;
#ifdef TREAD_SANITIZE_BUILD
  const double seconds = 2.5;
#else
  const double seconds = 4.0;
#endif
  const std::string bag = simulateBag(dir, seconds);
  ASSERT_FALSE(bag.empty());
  const std::string out = (dir / "features.tbt").string(), csv = (dir / "features.csv").string();
  const auto run = test::runTread("features --bag " + bag + " --sensor " +
                                  (test::sourceDir() / "data/sensors/urg04lx.yaml").string() + " --out " +
                                  out + " --csv " + csv + " --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  auto table = readBeamTable(out);
  ASSERT_TRUE(table) << table.status().message();
  auto truth = readBeamTable(bag + "/truth/labels.tbt");
  ASSERT_TRUE(truth) << truth.status().message();
  const TableCounts c = checkFeatureTable(*table, 682);
  EXPECT_EQ(c.scans, static_cast<int64_t>(truth->records.size()));
  EXPECT_GT(c.scans, 20);
  // Most beams of an indoor scan see the floor or a wall; the robot drives after 1 s, so d becomes available.
  EXPECT_GT(c.valid, c.scans * 682 / 2);
  EXPECT_GT(c.d_valid, 0);
  EXPECT_LT(c.d_valid, c.valid + c.scans * 682);
  EXPECT_NE(run.out.find("\"scans\":" + std::to_string(c.scans)), std::string::npos) << run.out;
  EXPECT_TRUE(fs::exists(csv));
}

std::string fileBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), {});
}

TEST(FeaturesCommand, TheSensorCanComeFromTheRobotDescription) {
  // `tread features --bag BAG --robot ROBOT.yaml --out F`: the robot's one sensor, its file relative to the
  // robot YAML, placed at the robot's mount when the robot gives one.
  test::TempDir dir;
  const std::string bag = simulateBag(dir, 2.0);
  ASSERT_FALSE(bag.empty());
  const std::string urg = (test::sourceDir() / "data/sensors/urg04lx.yaml").string();
  // A fixed step window: the default is the robot's wheel radius (0.4 m without a robot), and this test is
  // about where the sensor sits, not about the window.
  const std::string window = (dir / "window.yaml").string();
  std::ofstream(window) << "step:\n  radius: 0.4\n";
  auto features = [&](const std::string& args, const std::string& name) {
    const std::string out = (dir / name).string();
    auto run = test::runTread("features --bag " + bag + " " + args + " --config " + window + " --out " + out);
    EXPECT_EQ(run.exit_code, 0) << args << ": " << run.err;
    return fileBytes(out);
  };
  const std::string by_sensor = features("--sensor " + urg, "a.tbt");
  EXPECT_GT(by_sensor.size(), 1000u);
  // The Tetra-DS lists the URG-04LX (../sensors/urg04lx.yaml) at the mount the sensor file gives too.
  EXPECT_TRUE(by_sensor ==
              features("--robot " + (test::sourceDir() / "data/robots/tetra_ds.yaml").string(), "b.tbt"));
  // A robot that mounts it 4 deg flatter: the robot's mount wins, as a sensor file with that mount would
  // give.
  const std::string footprint = "footprint: [[-0.2, -0.2], [0.2, -0.2], [0.2, 0.2], [-0.2, 0.2]]\n";
  const std::string flatter = "{x: 0.2, y: 0.0, z: 0.6, roll: 0.0, pitch: 1.15, yaw: 0.0}";
  std::ofstream(dir / "flatter_robot.yaml")
      << "name: flatter\n"
      << footprint << "sensors:\n  - {name: front, sensor: " << urg << ", mount: " << flatter << "}\n";
  std::ofstream(dir / "flatter_sensor.yaml") << "preset: urg04lx\nid: urg04lx\nmount: " << flatter << "\n";
  const std::string by_robot = features("--robot " + (dir / "flatter_robot.yaml").string(), "c.tbt");
  EXPECT_FALSE(by_robot == by_sensor);
  EXPECT_TRUE(by_robot == features("--sensor " + (dir / "flatter_sensor.yaml").string(), "d.tbt"));
  // A robot entry without a mount leaves the sensor file's.
  std::ofstream(dir / "no_mount.yaml") << "name: bare\n"
                                       << footprint << "sensors:\n  - {name: front, sensor: " << urg << "}\n";
  EXPECT_TRUE(by_sensor == features("--robot " + (dir / "no_mount.yaml").string(), "e.tbt"));

  // A robot with two sensors needs --sensor: one line naming the robot file, exit 2, no output.
  const std::string two = (dir / "two.yaml").string();
  std::ofstream(two) << "name: two\n"
                     << footprint << "sensors:\n  - {name: a, sensor: " << urg << "}\n"
                     << "  - {name: b, sensor: " << urg << "}\n";
  const std::string out = (dir / "f.tbt").string();
  auto c = test::runTread("features --bag " + bag + " --robot " + two + " --out " + out);
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.err.find(two), std::string::npos) << c.err;
  EXPECT_EQ(std::count(c.err.begin(), c.err.end(), '\n'), 1) << c.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(FeaturesCommand, TheStepWindowIsTheRobotsWheelRadius) {
  // features.yaml's default `step.radius: wheel_radius`: with the Tetra-DS (wheel radius 0.075 m) the features
  // are those of an explicit 0.075 m window, and not those of the 0.4 m fallback.
  test::TempDir dir;
  const std::string bag = simulateBag(dir, 2.0);
  ASSERT_FALSE(bag.empty());
  const std::string robot = (test::sourceDir() / "data/robots/tetra_ds.yaml").string();
  auto features = [&](const std::string& config, const std::string& name) {
    std::string args = "features --bag " + bag + " --robot " + robot + " --out " + (dir / name).string();
    if (!config.empty()) {
      std::ofstream((dir / (name + ".yaml")).string()) << config;
      args += " --config " + (dir / (name + ".yaml")).string();
    }
    auto run = test::runTread(args);
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return fileBytes((dir / name).string());
  };
  const std::string by_default = features("", "default.tbt");
  EXPECT_GT(by_default.size(), 1000u);
  EXPECT_TRUE(by_default == features("step:\n  radius: 0.075\n", "wheel.tbt"));
  EXPECT_FALSE(by_default == features("step:\n  radius: 0.4\n", "fallback.tbt"));
}

TEST(FeaturesCommand, FitGpWritesALoadableConfigWithPositiveHyperparameters) {
  test::TempDir dir;
  const std::string bag = simulateBag(dir, 3.0);
  ASSERT_FALSE(bag.empty());
  const std::string cfg = (dir / "fitted.yaml").string();
  const auto run = test::runTread("features fit-gp --bag " + bag + " --sensor " +
                                  (test::sourceDir() / "data/sensors/urg04lx.yaml").string() +
                                  " --max-scans 5 --max-points 150 --out " + cfg + " --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  auto loaded = loadFeatureConfig(cfg);
  ASSERT_TRUE(loaded) << loaded.status().message();
  for (double v :
       {loaded->gp.hyper.signal_sigma, loaded->gp.hyper.length_scale, loaded->gp.hyper.noise_sigma}) {
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_GT(v, 0.0);
  }
  // The rest of the config is carried over unchanged.
  EXPECT_DOUBLE_EQ(loaded->gp.guard_radius, FeatureConfig{}.gp.guard_radius);

  // With a robot, the file keeps `step.radius: wheel_radius`: the robot's number is not written into it.
  const std::string robot_cfg = (dir / "robot_fitted.yaml").string();
  const auto with_robot = test::runTread("features fit-gp --bag " + bag + " --robot " +
                                         (test::sourceDir() / "data/robots/tetra_ds.yaml").string() +
                                         " --max-scans 5 --max-points 150 --out " + robot_cfg);
  ASSERT_EQ(with_robot.exit_code, 0) << with_robot.err;
  auto robot_loaded = loadFeatureConfig(robot_cfg);
  ASSERT_TRUE(robot_loaded) << robot_loaded.status().message();
  EXPECT_TRUE(robot_loaded->step.wheel_radius);
}

TEST(FeaturesCommand, UnknownConfigKeyIsExit2NamingTheFile) {
  test::TempDir dir;
  const std::string cfg = (dir / "bad.yaml").string();
  std::ofstream(cfg) << "gp:\n  lenght_scale: 0.4\n";
  const std::string out = (dir / "f.tbt").string();
  const auto run = test::runTread("features --bag " + (dir / "nobag").string() + " --sensor " +
                                  (test::sourceDir() / "data/sensors/urg04lx.yaml").string() + " --config " +
                                  cfg + " --out " + out);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(cfg), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(FeaturesCommand, RealRplidarBagRunsToTheEndCountingInvalidBeams) {
  TREAD_REQUIRE_SHARED_DATA("turboslam-tilted-rplidar/lidar_scan");
  test::TempDir dir;
  const std::string out = (dir / "features.tbt").string();
  const auto run = test::runTread(
      "features --bag " + (test::sharedDataDir() / "turboslam-tilted-rplidar/lidar_scan").string() +
      " --sensor " + (test::sourceDir() / "data/sensors/rplidar_c1.yaml").string() + " --out " + out +
      " --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  auto table = readBeamTable(out);
  ASSERT_TRUE(table) << table.status().message();
  const TableCounts c = checkFeatureTable(*table, table->header.beam_count);
  EXPECT_EQ(c.scans, 420);
  // The bag holds 51,513 inf ranges and many below range_min: invalid beams are counted, not fatal.
  EXPECT_GT(c.invalid_range, 0);
  // No odometry in this bag: the window never advances, d is never available.
  EXPECT_EQ(c.d_valid, 0);
}

}  // namespace
}  // namespace tread
