// BagReplay: a bag through a ScanPipeline in log order; a scan the pipeline cannot bin is a faulty scan in
// good data: counted, told once, and the replay goes on.
#include "tread/runtime/BagReplay.hpp"

#include <cmath>
#include <filesystem>
#include <vector>

#include <gtest/gtest.h>

#include "TestData.hpp"
#include "tread/io/Bag.hpp"
#include "tread/io/RosMessages.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

/// A bag of five 101-beam scans at 10 Hz on the grid of SensorModel::planar("s", -0.5, 0.01, 101); scan k
/// gets `increment(k)` as its angle_increment and `angle_min(k)` as its angle_min.
fs::path writeScanBag(const fs::path& dir, double (*increment)(int), double (*angle_min)(int)) {
  const fs::path bag = dir / "bag";
  auto w = BagWriter::create(bag.string(), BagStorage::Mcap, "none");
  EXPECT_TRUE(w) << w.status().message();
  BagTopic topic;
  topic.name = "/scan";
  topic.type = ros_types::kLaserScan;
  EXPECT_TRUE((*w)->addTopic(topic));
  for (int k = 0; k < 5; ++k) {
    LaserScan s;
    s.stamp_ns = 1'000'000'000 + k * 100'000'000LL;
    s.angle_min = static_cast<float>(angle_min(k));
    s.angle_increment = static_cast<float>(increment(k));
    s.range_min = 0.05f;
    s.range_max = 10.0f;
    s.ranges.assign(101, 2.0f);
    EXPECT_TRUE((*w)->write({"/scan", s.stamp_ns, encodeLaserScan(s)}));
  }
  EXPECT_TRUE((*w)->close());
  return bag;
}

struct Replayed {
  Status status;
  int callbacks = 0;
  std::vector<std::string> problems;
  PipelineStats stats;
};

Replayed replayBag(const fs::path& bag) {
  Replayed r;
  auto replay = BagReplay::open(bag.string(), SensorLogTopics{});
  EXPECT_TRUE(replay) << replay.status().message();
  ScanPipeline pipeline(SensorModel::planar("s", -0.5, 0.01, 101), ScanPipelineConfig{});
  (*replay)->onProblem([&](const PipelineProblem& p) { r.problems.push_back(p.message); });
  r.status = (*replay)->run(pipeline, [&](const ScanResult&, const SensorLogEvent&) {
    ++r.callbacks;
    return Status::ok();
  });
  r.stats = pipeline.stats();
  return r;
}

TEST(BagReplay, AScanWhoseAngleTableFitsNoBinGridIsCountedToldOnceAndPassedOver) {
  test::TempDir dir;
  // Scans 1 and 3: an angle_increment of 0, which no bin grid has; the others are on the sensor's grid.
  const fs::path bag = writeScanBag(
      dir.path(), [](int k) { return k == 1 || k == 3 ? 0.0 : 0.01; }, [](int) { return -0.5; });
  const Replayed r = replayBag(bag);
  ASSERT_TRUE(r.status) << r.status.message();
  EXPECT_EQ(r.callbacks, 3);
  EXPECT_EQ(r.stats.scans, 3);
  EXPECT_EQ(r.stats.unbinnable_scans, 2);
  ASSERT_EQ(r.problems.size(), 1u) << "told once, then counted";
  EXPECT_NE(r.problems[0].find("/scan message 1"), std::string::npos) << r.problems[0];
  EXPECT_NE(r.problems[0].find("angle_increment 0"), std::string::npos) << r.problems[0];
  EXPECT_NE(pipelineFaultsText(r.stats).find("2 scans refused"), std::string::npos)
      << pipelineFaultsText(r.stats);
}

TEST(BagReplay, EveryScanRefusedIsTheWrongSensorDescriptionNotFaultyData) {
  test::TempDir dir;
  const fs::path bag = writeScanBag(
      dir.path(), [](int) { return 0.05; }, [](int) { return -0.5; });  // five times the sensor's step
  const Replayed r = replayBag(bag);
  ASSERT_FALSE(r.status);
  EXPECT_EQ(r.status.code(), StatusCode::BadInput);
  EXPECT_NE(r.status.message().find("/scan message 0: angle_increment 0.05"), std::string::npos)
      << r.status.message();
  EXPECT_NE(r.status.message().find("and so do the other 4 scans of the bag"), std::string::npos)
      << r.status.message();
}

TEST(BagReplay, ANonFiniteAngleMinIsNamedAsWhatIsWrong) {
  test::TempDir dir;
  const fs::path bag = writeScanBag(
      dir.path(), [](int) { return 0.01; }, [](int k) { return k == 2 ? NAN : -0.5; });
  const Replayed r = replayBag(bag);
  ASSERT_TRUE(r.status) << r.status.message();
  EXPECT_EQ(r.callbacks, 4);
  EXPECT_EQ(r.stats.unbinnable_scans, 1);
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_NE(r.problems[0].find("angle_min nan is not a finite angle"), std::string::npos) << r.problems[0];
}

TEST(BagReplay, ABagWithoutAScanMessageIsBadInputNotAnEmptyRun) {
  test::TempDir dir;
  const fs::path bag = dir / "bag";
  {
    auto w = BagWriter::create(bag.string(), BagStorage::Sqlite3, "none");
    ASSERT_TRUE(w) << w.status().message();
    BagTopic scan, other;
    scan.name = "/scan";
    scan.type = ros_types::kLaserScan;
    other.name = "/n";
    other.type = "std_msgs/msg/Int32";
    ASSERT_TRUE((*w)->addTopic(scan));
    ASSERT_TRUE((*w)->addTopic(other));
    ASSERT_TRUE((*w)->write({"/n", 1000, encodeInt32(7)}));
    ASSERT_TRUE((*w)->close());
  }
  const Replayed r = replayBag(bag);
  ASSERT_FALSE(r.status);
  EXPECT_EQ(r.status.code(), StatusCode::BadInput);
  EXPECT_NE(r.status.message().find(bag.string() + ": no message on the scan topic /scan"), std::string::npos)
      << r.status.message();
}

}  // namespace
}  // namespace tread
