// tread classify on every shared turboslam bag (a real servo-nodded RPLIDAR C1: inf, zero and above-range_max
// ranges, empty scans, beam counts and angle increments that change from scan to scan, no odometry, IMU
// quaternions of zero) with a boundary trained on simulated data: every run finishes, every scan is there and
// the faults are counted as the data's README describes them.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "TestData.hpp"
#include "tread/io/PredictionsFile.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

using test::q;

/// The rplidar_c1 flat-floor scene made to drive 6 m, so that footprints give samples.
fs::path drivingRplidarScene(const test::TempDir& dir) {
  std::ifstream in(test::sourceDir() / "data/scenes/flat_rplidar_c1.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::string robot = "robot: ../robots/";
  text.replace(text.find(robot), robot.size(),
               "robot: " + (test::sourceDir() / "data/robots").string() + "/");
  const std::string path = "    - {x: 0, y: 0, wait: 30}\n    - {x: 0, y: 0}\n";
  text.replace(text.find(path), path.size(), "    - {x: 0, y: 0, wait: 1}\n    - {x: 6, y: 0, speed: 0.5}\n");
  text.replace(text.find("duration: 30"), 12, "duration: 0");
  const fs::path p = dir / "drive.yaml";
  std::ofstream(p) << text;
  return p;
}

TEST(ClassifyRealBags, EveryTurboslamBagRunsToTheEndWithEveryScan) {
  TREAD_REQUIRE_SHARED_DATA("turboslam-tilted-rplidar/lidar_scan");
  test::TempDir dir;
  const std::string robot = q(test::sourceDir() / "data/robots/tetra_ds.yaml");
  const std::string sensor = q(test::sourceDir() / "data/sensors/rplidar_c1.yaml");
  ASSERT_EQ(
      test::runTread("simulate --scene " + q(drivingRplidarScene(dir)) + " --seed 3 --out " + q(dir / "sim"))
          .exit_code,
      0);
  auto collect = test::runTread("collect --bag " + q(dir / "sim") + " --robot " + robot + " --sensor " +
                                sensor + " --terrain pvc --out " + q(dir / "s.smp"));
  ASSERT_EQ(collect.exit_code, 0) << collect.err;
  auto train = test::runTread("train --samples " + q(dir / "s.smp") + " --robot " + robot + " --sensor " +
                              sensor + " --terrain pvc --store " + q(dir / "store") + " --subsample 2000");
  ASSERT_EQ(train.exit_code, 0) << train.err;
  // Scan messages per bag, counted from the sqlite files by the bag's own README (an independent decode).
  // Bags whose scan plane never nods toward the floor find no ground segment: their beams stay unknown.
  // The faults as the data's README states them: no NaN, inf only in lidar_scan, and an IMU in two bags whose
  // orientations are all-zero quaternions about two thirds of the time.
  // Three bags record the servo that nods the scan plane (/lidar_servo_angle, std_msgs/Int32): said once.
  struct RealBag {
    const char* name;
    int scans;
    bool sees_floor, has_inf, has_imu, has_servo;
  };
  const RealBag bags[] = {{"lidar_imu_servo_ultrasonic", 194, true, false, true, true},
                          {"lidar_scan", 420, true, true, false, false},
                          {"lidar_scan_microros", 353, false, false, false, false},
                          {"lidar_servoAngle_2.5hz_5hz", 179, true, false, false, true},
                          {"lidar_servoAngle_imu_3hz_8hz_8hz", 204, true, false, true, true}};
  for (const auto& [name, scans, sees_floor, has_inf, has_imu, has_servo] : bags) {
    SCOPED_TRACE(name);
    const fs::path bag = test::sharedDataDir() / "turboslam-tilted-rplidar" / name;
    const fs::path out = dir / (std::string(name) + ".tbt");
    auto run = test::runTread("classify --method svdd --bag " + q(bag) + " --robot " + robot + " --sensor " +
                              sensor + " --store " + q(dir / "store") + " --terrain pvc --out " + q(out) +
                              " --json");
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const std::string servo_warning = "/lidar_servo_angle (std_msgs/msg/Int32) looks like a servo";
    EXPECT_EQ(run.err.find(servo_warning) != std::string::npos, has_servo) << run.err;
    auto pred = readPredictions(out.string());
    ASSERT_TRUE(pred) << pred.status().message();
    const auto number = [&](const std::string& key) {
      const size_t at = run.out.find("\"" + key + "\":");
      return at == std::string::npos ? -1000 : std::stoi(run.out.substr(at + key.size() + 3));
    };
    EXPECT_EQ(static_cast<int>(pred->scans.size()) + number("rejected_scans"), scans);
    EXPECT_EQ(number("nan"), 0);
    EXPECT_EQ(number("inf") > 0, has_inf) << number("inf");
    EXPECT_EQ(number("scans_without_pose"), static_cast<int>(pred->scans.size()))
        << "no odometry in these bags";
    if (has_imu) {
      const double zero_share =
          static_cast<double>(number("imu_without_orientation")) / number("imu_messages");
      EXPECT_GT(zero_share, 0.5);
      EXPECT_LT(zero_share, 0.85);
    } else {
      EXPECT_EQ(number("imu_messages"), 0);
    }
    ASSERT_GT(pred->beam_count, 0);
    int64_t decided = 0;
    for (const auto& s : pred->scans) {
      EXPECT_EQ(static_cast<int>(s.label.size()), pred->beam_count)
          << "every scan on the sensor's fixed bins";
      for (uint8_t l : s.label) decided += l != labelCode(PredictedLabel::Unknown);
    }
    if (sees_floor) {
      EXPECT_GT(decided, 0) << "the single_scan model decides beams without odometry";
    }
  }
}

}  // namespace
}  // namespace tread
