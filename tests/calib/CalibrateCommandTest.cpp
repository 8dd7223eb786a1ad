// `tread calibrate` end to end: a simulated static bag with known truth, bad inputs, and the real RPLIDAR
// bags.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <numbers>

#include <gtest/gtest.h>

#include "Angles.hpp"
#include "TestData.hpp"
#include "tread/calib/MountFitter.hpp"
#include "tread/io/CalibrationFile.hpp"
#include "tread/io/DescriptionYaml.hpp"
#include "tread/sim/Scene.hpp"
#include "tread/sim/Simulator.hpp"
#include "tread/yaml/YamlMapReader.hpp"

namespace tread {
namespace {

using test::runTread;
using test::TempDir;

using test::kDeg;
#ifdef TREAD_SANITIZE_BUILD
constexpr double kBagSeconds = 8.0;
#else
constexpr double kBagSeconds = 30.0;
#endif

void writeText(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

const char* kRobotYaml =
    "name: test-robot\nfootprint: [[0.3, 0.25], [-0.3, 0.25], [-0.3, -0.25], [0.3, -0.25]]\n";

TEST(CalibrateCommand, HelpNamesTheOptions) {
  const auto r = runTread("calibrate --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* opt : {"--bag", "--robot", "--sensor", "--out", "--scan-topic", "--plot", "--json"})
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
}

TEST(CalibrateCommand, MissingBagIsBadInputNamingIt) {
  TempDir dir;
  writeText(dir / "robot.yaml", kRobotYaml);
  writeText(dir / "sensor.yaml", "preset: urg04lx\nmount: {z: 0.4, pitch: 0.45}\n");
  const auto r =
      runTread("calibrate --bag " + (dir / "nope").string() + " --robot " + (dir / "robot.yaml").string() +
               " --sensor " + (dir / "sensor.yaml").string() + " --out " + (dir / "c.yaml").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find((dir / "nope").string()), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "c.yaml"));
}

TEST(CalibrateCommand, RecoversTheSimulatorsTruthFromAStaticBag) {
  TempDir dir;
  const double h = 0.40, tilt = 0.45;
  const Scene scene = flatFloorScene("urg04lx", h, tilt, kBagSeconds, 7);
  const std::string bag = (dir / "still").string();
  ASSERT_TRUE(writeSimulation(scene, 3, bag, BagStorage::Sqlite3).isOk());
  writeText(dir / "robot.yaml", kRobotYaml);
  // The operator's nominal mount: height measured exactly, tilt 1 degree off.
  writeText(dir / "sensor.yaml", "preset: urg04lx\nid: urg04lx\nmount: {x: 0.2, z: 0.40, pitch: " +
                                     std::to_string(tilt + 1.0 * kDeg) + "}\n");
  const std::string out = (dir / "CALIB.yaml").string();
  const auto r = runTread("calibrate --bag " + bag + " --robot " + (dir / "robot.yaml").string() +
                          " --sensor " + (dir / "sensor.yaml").string() + " --out " + out + " --plot " +
                          (dir / "calib.png").string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"motion_source\":\"odometry\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"faults\":{\"nan\":"), std::string::npos) << r.out;  // as every bag command's
  EXPECT_TRUE(std::filesystem::file_size(dir / "calib.png") > 1000);
  auto calib = loadCalibration(out);
  ASSERT_TRUE(calib) << calib.status().message();
  EXPECT_FALSE(calib->input_hash.empty());
  EXPECT_EQ(calib->held.back(), "z");

  // Truth as the simulator wrote it (the same key names).
  auto truth_node = loadYamlFile((dir / "still" / "truth" / "sensor.yaml").string());
  ASSERT_TRUE(truth_node);
  const auto true_bias = (*truth_node)["range_bias"].as<std::vector<double>>();
  SensorModel truth = scene.sensor.model;
  const int n = truth.beamCount();
  ASSERT_EQ(static_cast<int>(true_bias.size()), n);
  std::vector<uint8_t> floor(static_cast<size_t>(n), 1);
  for (int i : calib->uncalibrated) floor[static_cast<size_t>(i)] = 0;
  // Gauge-equivalent truth: least-squares mount for the noise-free biased floor ranges over the calibrated
  // beams.
  const MountFitter f(truth);
  std::vector<double> range(static_cast<size_t>(n), std::nan(""));
  for (int i = 0; i < n; ++i)
    if (floor[static_cast<size_t>(i)])
      range[static_cast<size_t>(i)] = -h / f.directionZ(i, truth.mount()) + true_bias[static_cast<size_t>(i)];
  auto g = f.fit(range, floor, truth.mount(), {});
  ASSERT_TRUE(g);
  EXPECT_LE(std::abs(calib->mount.pitch - g->mount.pitch), 0.1 * kDeg);
  EXPECT_LE(std::abs(calib->mount.roll - g->mount.roll), 0.1 * kDeg);
  double ss = 0.0;
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<size_t>(i);
    if (!floor[ii]) continue;
    const double gauge_bias = range[ii] + g->mount.z / f.directionZ(i, g->mount);
    ss += std::pow(calib->range_bias[ii] - gauge_bias, 2);
    ++m;
  }
  const double N = static_cast<double>(calib->scans_used);
  const double sigma = truth.rangeNoiseSigma();
  EXPECT_GT(m, n / 3);
  EXPECT_LE(std::sqrt(ss / m), 1.5 * sigma / std::sqrt(N) + 0.5e-3);

  // The calibration belongs to this beam table only.
  SensorModel other = SensorModel::fromPreset(*findSensorPreset("lms111"), "front");
  const Status mismatch = checkCalibrationMatches(*calib, other, out);
  EXPECT_EQ(mismatch.code(), StatusCode::BadInput);
  EXPECT_NE(mismatch.message().find("682"), std::string::npos) << mismatch.message();
  EXPECT_NE(mismatch.message().find("541"), std::string::npos) << mismatch.message();
  // ... and to this sensor: another id on the same beam table is refused too.
  SensorModel renamed = SensorModel::fromPreset(*findSensorPreset("urg04lx"), "urg04lx-spare");
  const Status other_id = checkCalibrationMatches(*calib, renamed, out);
  EXPECT_EQ(other_id.code(), StatusCode::BadInput);
  EXPECT_NE(other_id.message().find("urg04lx-spare"), std::string::npos) << other_id.message();
}

TEST(CalibrateCommand, ADescriptionOfPartOfTheTurnCalibratesButCoarserBinsAreRefused) {
  TempDir dir;
  const Scene scene = flatFloorScene("urg04lx", 0.40, 0.45, 8.0, 7);
  const std::string bag = (dir / "still").string();
  ASSERT_TRUE(writeSimulation(scene, 3, bag, BagStorage::Sqlite3).isOk());
  const std::string mount = "mount: {x: 0.2, z: 0.40, pitch: 0.45}\n";
  // The middle half of the URG-04LX's table (341 of its 682 bins): the other beams lie beyond the bins' span,
  // and the bins described are calibrated.
  writeText(dir / "half.yaml",
            "preset: urg04lx\nid: urg04lx\nangle_min: -1.04719758\nangle_increment: "
            "0.00613592332\nbeam_count: 341\n" +
                mount);
  auto r = runTread("calibrate --bag " + bag + " --sensor " + (dir / "half.yaml").string() + " --out " +
                    (dir / "half-calib.yaml").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto calib = loadCalibration((dir / "half-calib.yaml").string());
  ASSERT_TRUE(calib) << calib.status().message();
  EXPECT_EQ(calib->range_bias.size(), 341u);
  // The same span in bins twice as wide: every second beam falls into a bin a nearer one took.
  writeText(dir / "coarse.yaml",
            "preset: urg04lx\nid: urg04lx\nangle_min: -2.09132720\nangle_increment: "
            "0.01227184664\nbeam_count: 341\n" +
                mount);
  r = runTread("calibrate --bag " + bag + " --sensor " + (dir / "coarse.yaml").string() + " --out " +
               (dir / "coarse-calib.yaml").string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("that a nearer beam took"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "coarse-calib.yaml"));
}

// The shared RPLIDAR bags: a servo nods the lidar, there is no odometry and the IMU's orientations are mostly
// all-zero. Every bag with a /scan topic must be refused with the reason (exit 2), never crash.
TEST(CalibrateCommand, RealNoddingRplidarBagsAreRefusedWithTheReason) {
  TREAD_REQUIRE_SHARED_DATA("turboslam-tilted-rplidar");
  TempDir dir;
  writeText(dir / "robot.yaml", kRobotYaml);
  writeText(dir / "sensor.yaml", "preset: rplidar_c1\nmount: {x: 0.1, z: 0.15, pitch: 0.35}\n");
  const auto root = test::sharedDataDir() / "turboslam-tilted-rplidar";
  const std::string common = " --robot " + (dir / "robot.yaml").string() + " --sensor " +
                             (dir / "sensor.yaml").string() + " --out " + (dir / "c.yaml").string();
  // lidar_scan's driver publishes a fixed table of 720 beams, finer than the preset's 500 bins: on the
  // preset's table 30 % of its beams fit no bin, and a calibration of that table is refused; with its own
  // table (what `tread sensor init` writes from it) it is refused for the reason the others are.
  const auto preset_table = runTread("calibrate --bag " + (root / "lidar_scan").string() + common);
  EXPECT_EQ(preset_table.exit_code, 2) << preset_table.err;
  EXPECT_NE(preset_table.err.find("rplidar_c1's table (500 bins) that a nearer beam took"), std::string::npos)
      << preset_table.err;
  writeText(dir / "lidar_scan.yaml",
            "preset: rplidar_c1\nangle_min: -3.12413907\nangle_increment: 0.0087145092\nbeam_count: 720\n"
            "mount: {x: 0.1, z: 0.15, pitch: 0.35}\n");
  const std::string own_table = " --robot " + (dir / "robot.yaml").string() + " --sensor " +
                                (dir / "lidar_scan.yaml").string() + " --out " + (dir / "c.yaml").string();
  for (const char* name : {"lidar_imu_servo_ultrasonic", "lidar_scan_microros", "lidar_servoAngle_2.5hz_5hz",
                           "lidar_servoAngle_imu_3hz_8hz_8hz"}) {
    const auto r = runTread("calibrate --bag " + (root / name).string() + common);
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.err;
    EXPECT_NE(r.err.find("never stands still for 5 s"), std::string::npos) << name << ": " << r.err;
    EXPECT_NE(r.err.find("no odometry"), std::string::npos) << name << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "c.yaml"));
  }
  // The IMU bags: the zero quaternions are noticed, not trusted.
  const auto imu = runTread("calibrate --bag " + (root / "lidar_imu_servo_ultrasonic").string() + common);
  EXPECT_NE(imu.err.find("IMU not trusted"), std::string::npos) << imu.err;
  // lidar_scan (no servo) on its own table holds still stretches the scans judge still; the floor check
  // refuses them: with any plausible nominal tilt most beams that should see a floor do not (so it does with
  // the shorter stretches of --min-static 3).
  for (const char* min_static : {"", " --min-static 3"}) {
    const auto r = runTread("calibrate --bag " + (root / "lidar_scan").string() + own_table + min_static);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("beams that should see the floor"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "c.yaml"));
  }
  // A bag without any LaserScan topic names what it has.
  const auto pcl = runTread("calibrate --bag " + (root / "raw_pcl").string() + common);
  EXPECT_EQ(pcl.exit_code, 2);
  EXPECT_NE(pcl.err.find("/point_cloud"), std::string::npos) << pcl.err;
}

}  // namespace
}  // namespace tread
