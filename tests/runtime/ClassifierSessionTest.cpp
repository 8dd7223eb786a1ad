// The ROS 2 node's harness: a bag's messages fed in bag order through a ClassifierSession, exactly as the
// node's subscription callbacks feed them, emit the same messages, byte for byte, as `tread classify
// --map-out` writes into its output bag from the same bag and files.
#include "tread/runtime/ClassifierSession.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>

#include "SessionReplay.hpp"
#include "TestData.hpp"
#include "tread/io/Bag.hpp"
#include "tread/io/SensorLog.hpp"
#include "tread/runtime/BagReplay.hpp"
#include "tread/runtime/ClassifiedBagWriter.hpp"
#include "tread/runtime/ClassifierSetup.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

using test::q;

/// The indoor hall shortened to `seconds`.
fs::path hallScene(const test::TempDir& dir, double seconds) {
  return test::shortHallScene(dir.path(), seconds);
}

/// The output messages of one run, per topic in the order they were emitted or stored.
struct EmittedMessages {
  std::vector<std::pair<int64_t, std::vector<uint8_t>>> clouds, grids;  ///< (log time, CDR bytes)
};

/// The messages of an output bag of `tread classify --map-out` or ClassifiedBagWriter.
EmittedMessages readOutputBag(const fs::path& bag_path) {
  EmittedMessages out;
  auto bag = BagReader::open(bag_path.string());
  EXPECT_TRUE(bag) << bag.status().message();
  if (!bag) return out;
  BagMessage msg;
  for (;;) {
    auto more = (*bag)->next(msg);
    EXPECT_TRUE(more) << more.status().message();
    if (!more || !*more) break;
    auto& list = msg.topic == "/tread/grid" ? out.grids : out.clouds;
    list.emplace_back(msg.log_time_ns, msg.data);
  }
  return out;
}

/// Records what a session emits, encoded as the bag writer encodes it.
void record(ClassifierSession& session, EmittedMessages& out) {
  session.setCloudCallback([&out](const PointCloud2Message& m) {
    out.clouds.emplace_back(m.stamp_ns, encodePointCloud2(m));
    return Status::ok();
  });
  session.setGridCallback([&out](const OccupancyGridMessage& m) {
    out.grids.emplace_back(m.stamp_ns, encodeOccupancyGrid(m));
    return Status::ok();
  });
}

/// A PointCloud2 as a 3D lidar driver would publish it (the session accepts it; nothing consumes it yet).
PointCloud2Message velodyneLikeCloud(int64_t stamp_ns) {
  PointCloud2Message m;
  m.stamp_ns = stamp_ns;
  m.frame_id = "velodyne";
  m.height = 1;
  m.width = 2;
  m.point_step = 12;
  m.row_step = 24;
  m.fields = {{"x", 0, 7, 1}, {"y", 4, 7, 1}, {"z", 8, 7, 1}};
  m.data.assign(24, 0);
  m.is_dense = true;
  return m;
}

/// Feeds every decoded message of the bag, in bag order, to the session as the node's callbacks do, with a
/// PointCloud2 after the first `cloud_after` messages; then ends the stream.
void replayThroughSession(const fs::path& bag, ClassifierSession& session, int64_t cloud_after = -1) {
  int64_t messages = 0;
  test::replayThroughSession(bag, session, {}, [&](const SensorLogEvent& ev) {
    if (++messages == cloud_after) session.onPointCloud(velodyneLikeCloud(ev.log_time_ns), ev.log_time_ns);
  });
}

/// Same count and the same bytes of every message, topic by topic.
void expectIdentical(const EmittedMessages& session, const EmittedMessages& bag) {
  ASSERT_EQ(session.clouds.size(), bag.clouds.size());
  ASSERT_EQ(session.grids.size(), bag.grids.size());
  for (size_t k = 0; k < bag.clouds.size(); ++k) {
    EXPECT_EQ(session.clouds[k].first, bag.clouds[k].first) << "cloud " << k;
    EXPECT_TRUE(session.clouds[k].second == bag.clouds[k].second) << "cloud " << k << " differs";
  }
  for (size_t k = 0; k < bag.grids.size(); ++k) {
    EXPECT_EQ(session.grids[k].first, bag.grids[k].first) << "grid " << k;
    EXPECT_TRUE(session.grids[k].second == bag.grids[k].second) << "grid " << k << " differs";
  }
}

ScanResult scanAt(int64_t stamp_ns) {
  ScanResult r;
  r.stamp_ns = stamp_ns;
  r.has_pose = true;
  r.point_odom = {
      {1.0f, 0.5f, 0.02f}, {std::numeric_limits<float>::quiet_NaN(), 0.0f, 0.0f}, {1.2f, -0.5f, 0.0f}};
  return r;
}

BeamDecisions decisions() {
  BeamDecisions d;
  d.reset(3);
  d.label = {labelCode(PredictedLabel::Obstacle), labelCode(PredictedLabel::Unknown),
             labelCode(PredictedLabel::Traversable)};
  d.score = {-0.3f, std::numeric_limits<float>::quiet_NaN(), 0.4f};
  d.margin = {-0.9f, std::numeric_limits<float>::quiet_NaN(), 0.8f};
  assignLevels(d, LevelParams{});
  return d;
}

float floatAt(const std::vector<uint8_t>& data, size_t at) {
  float v;
  std::memcpy(&v, data.data() + at, sizeof v);
  return v;
}

ClassifierFiles baselineFiles() {
  ClassifierFiles f;
  f.method = "baseline";
  f.robot = (test::sourceDir() / "data/robots/tetra_ds.yaml").string();
  return f;
}

TEST(ClassifierSession, TheLabelledCloudHoldsEveryBeamWithAHitPoint) {
  const PointCloud2Message m = labelledPointCloud(scanAt(7), decisions(), "odom");
  EXPECT_EQ(m.width, 2u) << "the beam without a hit point is left out";
  EXPECT_EQ(m.height, 1u);
  EXPECT_EQ(m.row_step, m.width * m.point_step);
  ASSERT_EQ(m.data.size(), m.row_step);
  ASSERT_EQ(m.fields.size(), 6u);
  EXPECT_EQ(m.fields[4].name, "label");
  EXPECT_FLOAT_EQ(floatAt(m.data, 0), 1.0f);
  EXPECT_FLOAT_EQ(floatAt(m.data, 12), -0.3f);
  EXPECT_EQ(m.data[16], labelCode(PredictedLabel::Obstacle));
  EXPECT_EQ(m.data[17], labelCode(TraversabilityLevel::Obstacle));
  EXPECT_EQ(m.data[m.point_step + 16], labelCode(PredictedLabel::Traversable));
  EXPECT_EQ(m.data[m.point_step + 17], labelCode(TraversabilityLevel::Safe));
}

TEST(ClassifierSession, EmitsACloudPerScanAndTheGridAtItsRateOfScanTime) {
  auto setup = makeClassifier(baselineFiles());
  ASSERT_TRUE(setup) << setup.status().message();
  auto session = ClassifierSession::create(*setup->classifier);
  ASSERT_TRUE(session) << session.status().message();
  EmittedMessages out;
  record(**session, out);
  const BeamDecisions d = decisions();
  for (int k = 0; k < 6; ++k)  // 10 Hz for 0.5 s at 5 Hz: grids at 0, 0.2, 0.4 s, and at 0.5 s at the end
    ASSERT_TRUE((*session)->emitScan(scanAt(k * 100'000'000LL), d));
  EXPECT_EQ(out.grids.size(), 3u);
  ASSERT_TRUE((*session)->finish());
  ASSERT_TRUE((*session)->finish());
  ASSERT_EQ(out.grids.size(), 4u) << "one last grid at the end, once";
  EXPECT_EQ(out.clouds.size(), 6u);
  const std::vector<int64_t> grid_stamps = {out.grids[0].first, out.grids[1].first, out.grids[2].first,
                                            out.grids[3].first};
  EXPECT_EQ(grid_stamps, (std::vector<int64_t>{0, 200'000'000, 400'000'000, 500'000'000}));
  auto grid = decodeOccupancyGrid(out.grids.back().second);
  ASSERT_TRUE(grid) << grid.status().message();
  EXPECT_EQ(grid->frame_id, "odom");
  EXPECT_EQ(grid->width, 400u) << "the rolling window of runtime.yaml's defaults";
  EXPECT_EQ((*session)->stats().clouds, 6);
  EXPECT_EQ((*session)->stats().grids, 4);
}

TEST(ClassifierSession, RefusesABadRateOrFrameAndAFailedCallbackStopsTheStream) {
  auto setup = makeClassifier(baselineFiles());
  ASSERT_TRUE(setup) << setup.status().message();
  for (double rate : {0.0, -1.0, 101.0, std::numeric_limits<double>::quiet_NaN()}) {
    ClassifierSessionOptions o;
    o.grid_rate_hz = rate;
    EXPECT_EQ(ClassifierSession::create(*setup->classifier, o).status().code(), StatusCode::BadInput) << rate;
    ClassifierSessionOptions e;
    e.grid_event_rate_hz = rate;
    EXPECT_EQ(ClassifierSession::create(*setup->classifier, e).status().code(), StatusCode::BadInput) << rate;
  }
  ClassifierSessionOptions no_frame;
  no_frame.frame_id = "";
  EXPECT_EQ(ClassifierSession::create(*setup->classifier, no_frame).status().code(), StatusCode::BadInput);
  auto session = ClassifierSession::create(*setup->classifier);
  ASSERT_TRUE(session);
  (*session)->setCloudCallback([](const PointCloud2Message&) { return Status::ioError("disk full"); });
  const Status s = (*session)->emitScan(scanAt(0), decisions());
  EXPECT_EQ(s.code(), StatusCode::IoError);
  EXPECT_EQ((*session)->stats().clouds, 0);
  EXPECT_EQ((*session)->stats().grids, 0) << "nothing after the failed cloud";
}

TEST(ClassifierSession, ABagThroughTheNodesCallbacksGivesTheBytesOfClassifyMapOut) {
  test::TempDir dir;
  const fs::path robot = test::sourceDir() / "data/robots/tetra_ds.yaml";
  auto sim =
      test::runTread("simulate --scene " + q(hallScene(dir, 6.0)) + " --seed 11 --out " + q(dir / "sim"));
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  auto classify = test::runTread("classify --method baseline --bag " + q(dir / "sim") + " --robot " +
                                 q(robot) + " --grid-rate 4 --grid-rate-only --map-out " + q(dir / "map") +
                                 " --out " + q(dir / "p.tbt"));
  ASSERT_EQ(classify.exit_code, 0) << classify.err;
  const EmittedMessages from_bag = readOutputBag(dir / "map/classified");

  auto setup = makeClassifier(baselineFiles());
  ASSERT_TRUE(setup) << setup.status().message();
  ClassifierSessionOptions options;
  options.grid_rate_hz = 4.0;
  options.grid_on_new_obstacle = false;
  auto session = ClassifierSession::create(*setup->classifier, options);
  ASSERT_TRUE(session) << session.status().message();
  EmittedMessages emitted;
  record(**session, emitted);
  replayThroughSession(dir / "sim", **session, 25);
  expectIdentical(emitted, from_bag);

  const ClassifierSessionStats& st = (*session)->stats();
  EXPECT_EQ(st.point_clouds, 1);
  EXPECT_GT(st.imu, 0);
  EXPECT_GT(st.odometry, 0);
  EXPECT_EQ(st.clouds, st.scans) << "every simulated scan is classified";
  // At 4 Hz of scan time: a grid with the first scan, then with the first scan at least 250 ms after the last
  // grid, and one at the last scan.
  std::vector<int64_t> expected_grid_stamps;
  for (const auto& [stamp, bytes] : from_bag.clouds)
    if (expected_grid_stamps.empty() || stamp - expected_grid_stamps.back() >= 250'000'000)
      expected_grid_stamps.push_back(stamp);
  if (expected_grid_stamps.back() != from_bag.clouds.back().first)
    expected_grid_stamps.push_back(from_bag.clouds.back().first);
  std::vector<int64_t> grid_stamps;
  for (const auto& [stamp, bytes] : from_bag.grids) grid_stamps.push_back(stamp);
  EXPECT_EQ(grid_stamps, expected_grid_stamps);
  EXPECT_GE(grid_stamps.size(), 6u * 3u) << "6 s at 4 Hz, on scans of at least 10 Hz";
  EXPECT_EQ(from_bag.grids.back().first, from_bag.clouds.back().first);
  int64_t labelled_points = 0;
  for (const auto& [stamp, bytes] : from_bag.clouds) {
    auto c = decodePointCloud2(bytes);
    ASSERT_TRUE(c) << c.status().message();
    labelled_points += c->width;
  }
  EXPECT_GT(labelled_points, 100 * st.scans) << "the hall's floor and walls give hit points";
  auto last_grid = decodeOccupancyGrid(from_bag.grids.back().second);
  ASSERT_TRUE(last_grid) << last_grid.status().message();
  const auto seen =
      std::count_if(last_grid->data.begin(), last_grid->data.end(), [](int8_t v) { return v >= 0; });
  EXPECT_GT(seen, 1000) << "the grid compared holds evidence, not only unknown cells";

  // The default also publishes right after a scan that made a new obstacle cell: the same scans, more grids,
  // and never more than the rate's period between two.
  auto again = makeClassifier(baselineFiles());
  ASSERT_TRUE(again) << again.status().message();
  options.grid_on_new_obstacle = true;
  auto eager = ClassifierSession::create(*again->classifier, options);
  ASSERT_TRUE(eager);
  EmittedMessages eager_out;
  record(**eager, eager_out);
  replayThroughSession(dir / "sim", **eager);
  EXPECT_EQ(eager_out.clouds.size(), from_bag.clouds.size());
  EXPECT_GT(eager_out.grids.size(), from_bag.grids.size())
      << "the hall's walls and boxes appear between ticks";
  for (size_t k = 1; k < eager_out.grids.size(); ++k) {
    const int64_t gap = eager_out.grids[k].first - eager_out.grids[k - 1].first;
    EXPECT_LE(gap, 250'000'000 + 100'000'000) << k;
    if (k + 1 < eager_out.grids.size()) {
      EXPECT_GE(gap, 50'000'000) << k << ": at most 20 Hz";
    }
  }
}

TEST(ClassifierSession, AnSvddRunThroughTheNodesCallbacksGivesTheBytesOfClassifyMapOut) {
  test::TempDir dir;
  const fs::path robot = test::sourceDir() / "data/robots/tetra_ds.yaml";
  for (const auto& [seed, bag] : {std::pair{"4", "train"}, {"12", "test"}}) {
    auto sim = test::runTread("simulate --scene " + q(hallScene(dir, 10.0)) + " --seed " + seed + " --out " +
                              q(dir / bag));
    ASSERT_EQ(sim.exit_code, 0) << sim.err;
  }
  auto collect = test::runTread("collect --bag " + q(dir / "train") + " --robot " + q(robot) +
                                " --terrain pvc --out " + q(dir / "s.smp"));
  ASSERT_EQ(collect.exit_code, 0) << collect.err;
  auto train = test::runTread("train --samples " + q(dir / "s.smp") + " --robot " + q(robot) +
                              " --terrain pvc --store " + q(dir / "store") + " --subsample 2000");
  ASSERT_EQ(train.exit_code, 0) << train.err;
  // granite has no boundary of its own: the tightest stored one (pvc) scores it, and both paths say so.
  auto classify = test::runTread("classify --method svdd --bag " + q(dir / "test") + " --robot " + q(robot) +
                                 " --store " + q(dir / "store") + " --terrain granite --map-out " +
                                 q(dir / "map") + " --out " + q(dir / "p.tbt"));
  ASSERT_EQ(classify.exit_code, 0) << classify.err;
  const EmittedMessages from_bag = readOutputBag(dir / "map/classified");

  ClassifierFiles files;
  files.robot = robot.string();
  files.store = (dir / "store").string();
  files.terrain = "granite";
  std::vector<std::string> warnings;
  auto setup = makeClassifier(files, [&](const std::string& w) { warnings.push_back(w); });
  ASSERT_TRUE(setup) << setup.status().message();
  EXPECT_EQ(setup->fallback_terrain, "pvc");
  EXPECT_EQ(setup->terrains_without_boundary, std::vector<std::string>{"granite"});
  auto session = ClassifierSession::create(*setup->classifier);
  ASSERT_TRUE(session);
  // Health while driving, as the node runs it: the same counts as classify's summary.
  ASSERT_NE(setup->material_source, nullptr);
  FootprintHealthParams health;
  health.footprint.footprint = setup->robot.footprint;
  (*session)->enableHealth(health, setup->material_source);
  EmittedMessages emitted;
  record(**session, emitted);
  replayThroughSession(dir / "test", **session);
  expectIdentical(emitted, from_bag);
  ASSERT_NE((*session)->health(), nullptr);
  const MaterialHealth& granite = (*session)->health()->byMaterial().at(0);
  EXPECT_GT(granite.footprint_beams, 1000);
  EXPECT_NE(classify.out.find("health 'granite': " + std::to_string(granite.false_alarms) + " of " +
                              std::to_string(granite.footprint_beams) + " footprint beams"),
            std::string::npos)
      << classify.out;
  // The node's save_map: the same files as classify --map-out writes at the end of the bag.
  ASSERT_TRUE((*session)->saveMap((dir / "saved").string()));
  for (const char* f : {"map.pgm", "map.yaml", "overview.png"})
    EXPECT_EQ(test::readBytes(dir / "saved" / f), test::readBytes(dir / "map" / f)) << f;
  const Status again = (*session)->saveMap((dir / "saved").string());
  EXPECT_EQ(again.code(), StatusCode::BadInput) << "an existing folder is not overwritten";
  ASSERT_EQ(warnings.size(), 1u) << "said once";
  EXPECT_NE(warnings[0].find("granite"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("pvc"), std::string::npos) << warnings[0];
  EXPECT_GT(from_bag.clouds.size(), 50u);
}

TEST(ClassifierSession, ARealTurboslamBagGivesTheBytesOfTheBagReplayPath) {
  const std::string name = "turboslam-tilted-rplidar/lidar_imu_servo_ultrasonic";
  TREAD_REQUIRE_SHARED_DATA(name);
  const fs::path bag = test::sharedDataDir() / name;
  ClassifierFiles files = baselineFiles();
  files.sensor = (test::sourceDir() / "data/sensors/rplidar_c1.yaml").string();

  // `tread classify --map-out`'s path: BagReplay drives the classifier, the session emits, the writer writes.
  test::TempDir dir;
  auto replayed = makeClassifier(files);
  ASSERT_TRUE(replayed) << replayed.status().message();
  auto replay = BagReplay::open(bag.string(), SensorLogTopics{});
  ASSERT_TRUE(replay) << replay.status().message();
  auto writer = ClassifiedBagWriter::create((dir / "classified").string());
  ASSERT_TRUE(writer) << writer.status().message();
  auto bag_session = ClassifierSession::create(*replayed->classifier);
  ASSERT_TRUE(bag_session);
  (*bag_session)->setCloudCallback([&](const PointCloud2Message& m) { return (*writer)->writeCloud(m); });
  (*bag_session)->setGridCallback([&](const OccupancyGridMessage& m) { return (*writer)->writeGrid(m); });
  ASSERT_TRUE((*replay)->run(*replayed->classifier,
                             [&](const ScanResult& r, const BeamDecisions& d, const SensorLogEvent&) {
                               return (*bag_session)->emitScan(r, d);
                             }));
  ASSERT_TRUE((*bag_session)->finish());
  ASSERT_TRUE((*writer)->close());

  auto live = makeClassifier(files);
  ASSERT_TRUE(live) << live.status().message();
  auto session = ClassifierSession::create(*live->classifier);
  ASSERT_TRUE(session);
  EmittedMessages emitted;
  record(**session, emitted);
  replayThroughSession(bag, **session);
  expectIdentical(emitted, readOutputBag(dir / "classified"));
  // This bag has no odometry: there is no map to save, and nothing is written.
  const Status no_map = (*session)->saveMap((dir / "saved").string());
  EXPECT_EQ(no_map.code(), StatusCode::BadInput);
  EXPECT_NE(no_map.message().find("no map"), std::string::npos) << no_map.message();
  EXPECT_FALSE(fs::exists(dir / "saved"));
  // 194 scan messages (the bag's sqlite file, counted in ClassifyRealBagsTest), with IMU and no odometry.
  EXPECT_EQ((*session)->stats().scans, 194);
  EXPECT_GT((*session)->stats().imu, 0);
  EXPECT_EQ((*session)->stats().odometry, 0);
  EXPECT_EQ((*session)->stats().clouds + live->classifier->stats().rejected_scans, 194);
  // Without odometry no hit point is placed in the odometry frame: empty clouds, an unknown grid
  // (doc/ros.md).
  for (const auto& [stamp, bytes] : emitted.clouds) {
    auto c = decodePointCloud2(bytes);
    ASSERT_TRUE(c) << c.status().message();
    EXPECT_EQ(c->width, 0u) << stamp;
  }
  ASSERT_FALSE(emitted.grids.empty());
  auto grid = decodeOccupancyGrid(emitted.grids.back().second);
  ASSERT_TRUE(grid) << grid.status().message();
  EXPECT_EQ(std::count(grid->data.begin(), grid->data.end(), int8_t{-1}),
            static_cast<std::ptrdiff_t>(grid->data.size()));
}

TEST(ClassifierSetup, RefusesMissingParametersAndNamesABadFile) {
  ClassifierFiles f = baselineFiles();
  f.method = "forest";
  EXPECT_EQ(makeClassifier(f).status().code(), StatusCode::BadInput);
  f = baselineFiles();
  f.robot = "";
  EXPECT_EQ(makeClassifier(f).status().code(), StatusCode::BadInput);
  f = baselineFiles();
  f.method = "svdd";
  f.store = "/nonexistent";
  auto both = makeClassifier(f);
  EXPECT_EQ(both.status().code(), StatusCode::BadInput) << "svdd needs a terrain or a material map";
  test::TempDir dir;
  const fs::path bad = dir / "runtime.yaml";
  std::ofstream(bad) << "grid:\n  resolution: banana\n";
  f = baselineFiles();
  f.runtime_config = bad.string();
  auto refused = makeClassifier(f);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.status().message().find(bad.string()), std::string::npos) << refused.status().message();
}

}  // namespace
}  // namespace tread
