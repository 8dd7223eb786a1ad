// tread sensor init: the beam table written is the bag's most common one, a few scans of another table are
// counted, and a bag whose table varies is refused.
#include <algorithm>
#include <fstream>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>

#include "../common/TestData.hpp"
#include "tread/io/Bag.hpp"
#include "tread/io/DescriptionYaml.hpp"
#include "tread/io/RosMessages.hpp"

namespace tread {
namespace {

/// A bag of `count` LaserScans on /scan, 10 Hz from t = 1 s, each made by `scan(k)` (which sets the table
/// and ranges; the stamp and range limits are set here), and with `garbage_odom` an /odom topic whose one
/// message does not decode.
template <typename MakeScan>
void writeScanBag(const std::filesystem::path& bag, int count, MakeScan scan, bool garbage_odom = false) {
  auto w = BagWriter::create(bag.string(), BagStorage::Sqlite3, "none");
  ASSERT_TRUE(w) << w.status().message();
  BagTopic topic;
  topic.name = "/scan";
  topic.type = ros_types::kLaserScan;
  ASSERT_TRUE((*w)->addTopic(topic));
  if (garbage_odom) {
    BagTopic odom;
    odom.name = "/odom";
    odom.type = ros_types::kOdometry;
    ASSERT_TRUE((*w)->addTopic(odom));
    ASSERT_TRUE((*w)->write({"/odom", 1'000'000'000, {1, 2, 3}}));
  }
  for (int k = 0; k < count; ++k) {
    LaserScan s = scan(k);
    s.stamp_ns = 1'000'000'000 + k * 100'000'000LL;
    s.range_min = 0.05f;
    s.range_max = 10.0f;
    ASSERT_TRUE((*w)->write({"/scan", s.stamp_ns, encodeLaserScan(s)}));
  }
  ASSERT_TRUE((*w)->close());
}

TEST(SensorInitCommand, WritesTheBagsBeamTableAndItLoads) {
  test::TempDir dir;
  const auto scene = test::sourceDir() / "data/scenes/flat_urg04lx.yaml";
  // A short simulated URG-04LX bag: the simulator publishes the preset's table.
  auto sim = test::runTread("simulate --scene " + test::shellQuote(scene) + " --seed 2 --out " +
                            test::shellQuote(dir / "bag"));
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  auto r =
      test::runTread("sensor init --bag " + test::shellQuote(dir / "bag") +
                     " --preset urg04lx --id front --out " + test::shellQuote(dir / "s.yaml") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"beam_count\":682"), std::string::npos) << r.out;
  auto s = loadSensorDescription((dir / "s.yaml").string());
  ASSERT_TRUE(s) << s.status().message();
  auto preset = findSensorPreset("urg04lx");
  ASSERT_TRUE(preset);
  EXPECT_EQ(s->id(), "front");
  EXPECT_EQ(s->beamCount(), preset->beam_count);
  EXPECT_NEAR(s->angleMin(), preset->angle_min, 1e-6);
  EXPECT_NEAR(s->angleIncrement(), preset->angle_increment, 1e-9);

  // The file is the one the user then edits (the mount): a rerun does not replace it unless --force.
  { std::ofstream(dir / "s.yaml", std::ios::app) << "# measured mount\n"; }
  const std::string again = "sensor init --bag " + test::shellQuote(dir / "bag") +
                            " --preset urg04lx --out " + test::shellQuote(dir / "s.yaml");
  r = test::runTread(again);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_NE(test::readBytes(dir / "s.yaml").find("# measured mount"), std::string::npos);
  r = test::runTread(again + " --force");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(test::readBytes(dir / "s.yaml").find("# measured mount"), std::string::npos);
  // Its mount is a placeholder (all zero): used as it is, every command says so, naming the file.
  r = test::runTread("features --bag " + test::shellQuote(dir / "bag") + " --sensor " +
                     test::shellQuote(dir / "s.yaml") + " --out " + test::shellQuote(dir / "f.tbt"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find((dir / "s.yaml").string() + ": the sensor's mount is all zero"), std::string::npos)
      << r.err;
  // The same warning before a refusal is held back: a run refused as bad input prints its one error line.
  r = test::runTread("features --bag " + test::shellQuote(dir / "no-bag") + " --sensor " +
                     test::shellQuote(dir / "s.yaml") + " --out " + test::shellQuote(dir / "h.tbt"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("no-bag"), std::string::npos) << r.err;
  r = test::runTread("features --bag " + test::shellQuote(dir / "bag") + " --robot " +
                     test::shellQuote(test::sourceDir() / "data/robots/tetra_ds.yaml") + " --out " +
                     test::shellQuote(dir / "g.tbt"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("mount is all zero"), std::string::npos) << r.err;
}

TEST(SensorInitCommand, ScansWithoutBeamsAreSkippedAndCounted) {
  test::TempDir dir;
  const std::filesystem::path bag = dir / "bag";
  // Ten 101-beam scans; the first and every third have no beams (and a driver's junk increment).
  writeScanBag(bag, 10, [](int k) {
    LaserScan s;
    const bool empty = k % 3 == 0;
    s.angle_min = -0.5f;
    s.angle_increment = empty ? std::numeric_limits<float>::infinity() : 0.01f;
    if (!empty) s.ranges.assign(101, 2.0f);
    return s;
  });
  if (HasFatalFailure()) return;
  auto r = test::runTread("sensor init --bag " + test::shellQuote(bag) + " --preset urg04lx --out " +
                          test::shellQuote(dir / "s.yaml") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"beam_count\":101"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"scans\":6"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"empty_scans\":4"), std::string::npos) << r.out;
  auto s = loadSensorDescription((dir / "s.yaml").string());
  ASSERT_TRUE(s) << s.status().message();
  EXPECT_NEAR(s->angleIncrement(), 0.01, 1e-7);
}

TEST(SensorInitCommand, AFewScansOfAnotherTableAreCountedAndTheCommonOneWrittenAndOdometryIsNotRead) {
  test::TempDir dir;
  const std::filesystem::path bag = dir / "bag";
  // Twenty 101-beam scans; the driver's first turn is short (99 beams) and scan 12 starts elsewhere. The
  // odometry topic's one message does not decode: sensor init reads the scans alone.
  writeScanBag(
      bag, 20,
      [](int k) {
        LaserScan s;
        s.angle_min = k == 12 ? -0.4f : -0.5f;
        s.angle_increment = 0.01f;
        s.ranges.assign(k == 0 ? 99 : 101, 2.0f);
        return s;
      },
      true);
  if (HasFatalFailure()) return;
  auto r = test::runTread("sensor init --bag " + test::shellQuote(bag) + " --preset urg04lx --out " +
                          test::shellQuote(dir / "s.yaml") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"beam_count\":101"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"other_table_scans\":2"), std::string::npos) << r.out;
  // One warning line, naming the bag, the count and the first scan that differs.
  EXPECT_NE(r.err.find(bag.string() + ": 2 of 20 scans have another table"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("first: scan 0, 99 beams"), std::string::npos) << r.err;
  auto s = loadSensorDescription((dir / "s.yaml").string());
  ASSERT_TRUE(s) << s.status().message();
  EXPECT_EQ(s->beamCount(), 101);
  EXPECT_NEAR(s->angleMin(), -0.5, 1e-7);
  // The id is a store key; and this 57-degree table is far from the URG-04LX preset's 240 degrees: said.
  EXPECT_NE(r.err.find("the preset urg04lx's 239.7"), std::string::npos) << r.err;
  r = test::runTread("sensor init --bag " + test::shellQuote(bag) + " --preset urg04lx --id ../x --out " +
                     test::shellQuote(dir / "t.yaml"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--id: sensor key '../x' cannot name"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "t.yaml"));
}

TEST(SensorInitCommand, UnknownPresetAndMissingBagAreBadInput) {
  test::TempDir dir;
  auto r = test::runTread("sensor init --bag " + test::shellQuote(dir / "none") + " --preset nope --out " +
                          test::shellQuote(dir / "s.yaml"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--preset"), std::string::npos) << r.err;
  r = test::runTread("sensor init --bag " + test::shellQuote(dir / "none") + " --preset urg04lx --out " +
                     test::shellQuote(dir / "s.yaml"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "s.yaml"));
}

TEST(SensorInitCommand, ABagWhoseAngleTableVariesIsRefusedWithTheReason) {
  TREAD_REQUIRE_SHARED_DATA("turboslam-tilted-rplidar");
  test::TempDir dir;
  // lidar_scan_microros: the RPLIDAR driver's increment changes with the beams it got in each turn.
  const auto varying = test::sharedDataDir() / "turboslam-tilted-rplidar/lidar_scan_microros";
  auto r = test::runTread("sensor init --bag " + test::shellQuote(varying) + " --preset rplidar_c1 --out " +
                          test::shellQuote(dir / "s.yaml"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("angle table varies"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("distinct angle_increment values"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "s.yaml"));
  // lidar_scan publishes one fixed table of 720 beams: that one is written.
  const auto fixed = test::sharedDataDir() / "turboslam-tilted-rplidar/lidar_scan";
  r = test::runTread("sensor init --bag " + test::shellQuote(fixed) + " --preset rplidar_c1 --out " +
                     test::shellQuote(dir / "s.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto s = loadSensorDescription((dir / "s.yaml").string());
  ASSERT_TRUE(s) << s.status().message();
  EXPECT_EQ(s->beamCount(), 720);
}

}  // namespace
}  // namespace tread
