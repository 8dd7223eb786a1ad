#include "tread/runtime/Classifier.hpp"

#include <thread>

#include <gtest/gtest.h>

#include "TestData.hpp"
#include "tread/baseline/CascadeParams.hpp"
#include "tread/io/MessageConversion.hpp"
#include "tread/runtime/BaselineBeamClassifier.hpp"
#include "tread/sim/Scene.hpp"
#include "tread/sim/Simulator.hpp"

namespace tread {
namespace {

/// The first seconds of the indoor hall (boxes, walls, the stairs down at its end), frames in memory.
struct HallDrive {
  Scene scene;
  std::vector<SimulatedFrame> frames;
};

const HallDrive& hallDrive() {
  static const HallDrive drive = [] {
    HallDrive d;
    auto s = loadScene((test::sourceDir() / "data/scenes/indoor_hall.yaml").string());
    EXPECT_TRUE(s) << s.status().message();
    d.scene = *s;
    d.scene.duration = 18.0;
    Simulator sim(d.scene, 7);
    SimulatedFrame f;
    while (sim.next(f)) d.frames.push_back(f);
    return d;
  }();
  return drive;
}

std::unique_ptr<Classifier> baselineClassifier(const Scene& scene) {
  auto beams = std::make_unique<BaselineBeamClassifier>(scene.robot, CascadeParams{},
                                                        scene.sensor.model.rangeNoiseSigma());
  return std::make_unique<Classifier>(scene.sensor.model, ScanPipelineConfig{}, std::move(beams));
}

/// Everything one run produced: labels, levels and the final window and map.
struct RunOutput {
  std::vector<std::vector<uint8_t>> labels, levels;
  OccupancyRaster window, map;
  ClassifierStats stats;
};

RunOutput run(const HallDrive& drive) {
  auto c = baselineClassifier(drive.scene);
  RunOutput out;
  c->setResultCallback([&](const ScanResult&, const BeamDecisions& d) {
    out.labels.push_back(d.label);
    out.levels.push_back(d.level);
  });
  for (const SimulatedFrame& f : drive.frames) {
    c->onOdometry(toOdometrySample(f.odom));
    c->onImu(toImuSample(f.imu));
    EXPECT_TRUE(c->onScan(f.scan));
  }
  out.window = c->grid().window(drive.frames.back().scan.stamp_ns);
  out.map = c->grid().globalMap();
  out.stats = c->stats();
  return out;
}

TEST(Classifier, StreamsScansIntoLabelsLevelsAndTheGrid) {
  const HallDrive& drive = hallDrive();
  const RunOutput out = run(drive);
  EXPECT_EQ(out.stats.scans, static_cast<int64_t>(drive.frames.size()));
  EXPECT_EQ(out.stats.rejected_scans, 0);
  EXPECT_EQ(out.stats.traversable + out.stats.obstacle + out.stats.unknown, out.stats.beams);
  EXPECT_EQ(out.stats.safe + out.stats.risky + out.stats.obstacle_level,
            out.stats.traversable + out.stats.obstacle);
  EXPECT_GT(out.stats.obstacle, 1000) << "walls and boxes";
  EXPECT_GT(out.stats.risky, 0);
  EXPECT_GT(out.stats.drops, 0) << "the stairs down lie ahead of the robot within 18 s";
  int occupied = 0, safe = 0;
  for (int8_t v : out.map.values) {
    occupied += v == kOccupancyObstacle;
    safe += v == kOccupancySafe;
  }
  EXPECT_GT(occupied, 50);
  EXPECT_GT(safe, occupied) << "the hall floor is mostly safe";
}

TEST(Classifier, PullGivesWhatTheCallbackGot) {
  const HallDrive& drive = hallDrive();
  auto c = baselineClassifier(drive.scene);
  std::vector<uint8_t> from_callback;
  c->setResultCallback([&](const ScanResult&, const BeamDecisions& d) { from_callback = d.label; });
  for (size_t k = 0; k < 5; ++k) {
    c->onOdometry(toOdometrySample(drive.frames[k].odom));
    ASSERT_TRUE(c->onScan(drive.frames[k].scan));
    ASSERT_TRUE(c->lastScanClassified());
    EXPECT_EQ(c->lastDecisions().label, from_callback);
    EXPECT_EQ(c->lastScan().stamp_ns, drive.frames[k].scan.stamp_ns);
  }
}

TEST(Classifier, TwoClassifiersInParallelThreadsMatchASerialRun) {
  const HallDrive& drive = hallDrive();
  const RunOutput serial = run(drive);
  RunOutput a, b;
  std::thread ta([&] { a = run(drive); });
  std::thread tb([&] { b = run(drive); });
  ta.join();
  tb.join();
  for (const RunOutput* o : {&a, &b}) {
    EXPECT_EQ(o->labels, serial.labels);
    EXPECT_EQ(o->levels, serial.levels);
    EXPECT_EQ(o->window.values, serial.window.values);
    EXPECT_EQ(o->map.values, serial.map.values);
  }
}

TEST(Classifier, AScanOfAnotherAngleGridIsUnknownAndTheRunGoesOn) {
  const HallDrive& drive = hallDrive();
  auto c = baselineClassifier(drive.scene);
  std::vector<PipelineProblem> problems;
  c->setProblemCallback([&](const PipelineProblem& p) { problems.push_back(p); });
  c->onOdometry(toOdometrySample(drive.frames[0].odom));
  ASSERT_TRUE(c->onScan(drive.frames[0].scan));
  LaserScan odd = drive.frames[1].scan;
  odd.ranges.resize(odd.ranges.size() / 5);  // another sensor: a fifth of the beams, five times the step
  odd.intensities.clear();
  odd.angle_increment *= 5.0f;
  ASSERT_TRUE(c->onScan(odd));
  EXPECT_FALSE(c->lastScanClassified());
  EXPECT_EQ(c->stats().rejected_scans, 1);
  ASSERT_FALSE(problems.empty());
  EXPECT_NE(problems.back().message.find("rejected"), std::string::npos);
  ASSERT_TRUE(c->onScan(drive.frames[2].scan));
  EXPECT_TRUE(c->lastScanClassified());
  EXPECT_EQ(c->stats().scans, 2);
}

TEST(Classifier, ARepeatedStampStopsTheRunUnderTheErrorPolicy) {
  const HallDrive& drive = hallDrive();
  auto c = baselineClassifier(drive.scene);
  ASSERT_TRUE(c->onScan(drive.frames[0].scan));
  const Status s = c->onScan(drive.frames[0].scan);
  EXPECT_EQ(s.code(), StatusCode::BadInput);
  EXPECT_EQ(c->stats().rejected_scans, 0);
}

}  // namespace
}  // namespace tread
