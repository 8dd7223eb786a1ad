#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>

#include <gtest/gtest.h>

#include "TestData.hpp"
#include "tread/io/Bag.hpp"
#include "tread/io/BeamTableFile.hpp"
#include "tread/io/RosMessages.hpp"
#include "tread/sim/Simulator.hpp"
#include "tread/yaml/YamlMapReader.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

Scene shortScene() {
  auto s = loadScene((test::sourceDir() / "data/scenes/tuning.yaml").string());
  if (!s) throw StatusError(s.status());
  s->duration = 1.0;
  return *s;
}

TEST(SimulationWriter, SameSceneAndSeedGiveByteIdenticalBags) {
  for (BagStorage storage : {BagStorage::Sqlite3, BagStorage::Mcap}) {
    test::TempDir a, b;
    const Scene s = shortScene();
    ASSERT_TRUE(writeSimulation(s, 3, (a / "bag").string(), storage).isOk());
    ASSERT_TRUE(writeSimulation(s, 3, (b / "bag").string(), storage).isOk());
    int files = 0;
    for (const auto& e : fs::recursive_directory_iterator(a / "bag")) {
      if (!e.is_regular_file()) continue;
      const fs::path rel = fs::relative(e.path(), a / "bag");
      ASSERT_TRUE(fs::exists(b / "bag" / rel)) << rel;
      EXPECT_EQ(slurp(e.path()), slurp(b / "bag" / rel)) << rel;
      ++files;
    }
    // storage file, metadata.yaml, truth/labels.tbt, sensor.yaml, classes.yaml, objects.yaml, poses.tbt
    EXPECT_GE(files, 7);
  }
}

TEST(SimulationWriter, TheStagingFoldersOfAKilledRunAreRemovedByTheNext) {
  test::TempDir dir;
  // A run killed halfway leaves the bag's and the truth's staging folders beside the target; pid 2^22 + 1 is
  // above Linux's pid_max, so no such process runs. One of a running process (this one) stays.
  const fs::path bag_stale = dir / ".bag.partial-4194305", truth_stale = dir / ".bag.truth.partial-4194305";
  const fs::path running = dir / (".other.truth.partial-" + std::to_string(::getpid()));
  for (const fs::path& p : {bag_stale, truth_stale, running}) fs::create_directory(p);
  ASSERT_TRUE(writeSimulation(shortScene(), 3, (dir / "bag").string(), BagStorage::Sqlite3).isOk());
  EXPECT_TRUE(fs::exists(dir / "bag" / "truth" / "labels.tbt"));
  EXPECT_FALSE(fs::exists(bag_stale));
  EXPECT_FALSE(fs::exists(truth_stale));
  EXPECT_TRUE(fs::exists(running));
  // And the run leaves no staging folder of its own.
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_TRUE(e.path() == dir / "bag" || e.path() == running) << e.path();
}

TEST(SimulationWriter, WritesTopicsAndTruthKeyedByScanStamp) {
  test::TempDir dir;
  const Scene s = shortScene();
  const std::string bag = (dir / "bag").string();
  ASSERT_TRUE(writeSimulation(s, 1, bag, BagStorage::Sqlite3).isOk());
  auto reader = BagReader::open(bag);
  ASSERT_TRUE(reader) << reader.status().message();
  int64_t scans = 0;
  std::vector<std::string> names;
  for (const auto& t : (*reader)->topics()) {
    names.push_back(t.name);
    if (t.name == "/scan") scans = t.message_count;
  }
  for (const char* want : {"/scan", "/odom", "/imu", "/tf"})
    EXPECT_NE(std::find(names.begin(), names.end(), want), names.end()) << want;
  Simulator sim(s, 1);
  EXPECT_EQ(scans, sim.frameCount());
  auto table = readBeamTable(bag + "/truth/labels.tbt");
  ASSERT_TRUE(table) << table.status().message();
  EXPECT_EQ(table->header.kind, "truth");
  EXPECT_EQ(table->header.beam_count, sim.sensor().beamCount());
  ASSERT_EQ(static_cast<int64_t>(table->records.size()), sim.frameCount());
  for (const char* col : {"class", "obstacle_type", "material", "height", "hit_x", "hit_y", "hit_z"})
    EXPECT_GE(table->header.columnIndex(col), 0) << col;
  SimulatedFrame f;
  ASSERT_TRUE(sim.next(f));
  EXPECT_GE(table->find(f.scan.stamp_ns), 0);
  auto yaml = loadYamlFile(bag + "/truth/sensor.yaml");
  ASSERT_TRUE(yaml);
  EXPECT_EQ((*yaml)["range_bias"].size(), static_cast<size_t>(sim.sensor().beamCount()));
  EXPECT_NEAR((*yaml)["mount"]["pitch"].as<double>(), s.sensor.model.mount().pitch, 1e-9);
  EXPECT_NEAR((*yaml)["range_bias"][300].as<double>(), sim.trueRangeBias()[300], 1e-9);
  auto classes = loadYamlFile(bag + "/truth/classes.yaml");
  ASSERT_TRUE(classes);
  EXPECT_EQ((*classes)["materials"].size(), s.materials.size());
  // An existing output is refused, not overwritten.
  EXPECT_EQ(writeSimulation(s, 1, bag, BagStorage::Sqlite3).code(), StatusCode::BadInput);
}

TEST(SimulationWriter, WritesTheTruePoseOfEveryScanAndTheObjects) {
  test::TempDir dir;
  const Scene s = shortScene();
  const std::string bag = (dir / "bag").string();
  ASSERT_TRUE(writeSimulation(s, 2, bag, BagStorage::Mcap).isOk());
  auto poses = readBeamTable(bag + "/truth/poses.tbt");
  ASSERT_TRUE(poses) << poses.status().message();
  EXPECT_EQ(poses->header.kind, "poses");
  EXPECT_EQ(poses->header.beam_count, 1);
  Simulator sim(s, 2);
  ASSERT_EQ(static_cast<int64_t>(poses->records.size()), sim.frameCount());
  const int cx = poses->header.columnIndex("x"), cyaw = poses->header.columnIndex("yaw"),
            cox = poses->header.columnIndex("odom_x"), coyaw = poses->header.columnIndex("odom_yaw");
  ASSERT_GE(std::min({cx, cyaw, cox, coyaw}), 0);
  SimulatedFrame f;
  for (const BeamTableRecord& rec : poses->records) {
    ASSERT_TRUE(sim.next(f));
    EXPECT_EQ(rec.stamp_ns, f.scan.stamp_ns);
    EXPECT_NEAR(rec.columns[static_cast<size_t>(cx)][0], f.true_pose.x, 1e-5);
    EXPECT_NEAR(rec.columns[static_cast<size_t>(cyaw)][0], f.true_pose.yaw, 1e-5);
    EXPECT_NEAR(rec.columns[static_cast<size_t>(cox)][0], f.odom.position[0], 1e-5);
    const auto& q = f.odom.orientation;
    EXPECT_NEAR(std::remainder(rec.columns[static_cast<size_t>(coyaw)][0] - 2.0 * std::atan2(q[2], q[3]),
                               2.0 * std::numbers::pi),
                0.0, 1e-5);
  }
  auto objects = loadYamlFile(bag + "/truth/objects.yaml");
  ASSERT_TRUE(objects) << objects.status().message();
  ASSERT_EQ((*objects)["objects"].size(), s.obstacles.size());
  EXPECT_EQ((*objects)["robot"]["name"].as<std::string>(), s.robot.name);
  for (size_t k = 0; k < s.obstacles.size(); ++k)
    EXPECT_EQ((*objects)["objects"][k]["type"].as<std::string>(), s.obstacles[k].type) << k;
}

TEST(SimulationWriter, WritesThe3dLidarsCloudsInLogOrderWithTheirTruth) {
  auto loaded = loadScene((test::sourceDir() / "data/scenes/mixed_street_3d.yaml").string());
  ASSERT_TRUE(loaded) << loaded.status().message();
  Scene s = *loaded;
  s.duration = 1.2;
  for (BagStorage storage : {BagStorage::Sqlite3, BagStorage::Mcap}) {
    test::TempDir dir;
    const std::string bag = (dir / "bag").string();
    ASSERT_TRUE(writeSimulation(s, 9, bag, storage).isOk());
    Simulator sim(s, 9);
    ASSERT_EQ(sim.cloudCount(), 12);
    auto reader = BagReader::open(bag);
    ASSERT_TRUE(reader) << reader.status().message();
    bool listed = false;
    for (const auto& t : (*reader)->topics())
      if (t.name == "/points") listed = t.type == "sensor_msgs/msg/PointCloud2" && t.message_count == 12;
    EXPECT_TRUE(listed);
    auto table = readBeamTable(bag + "/truth/cloud_labels.tbt");
    ASSERT_TRUE(table) << table.status().message();
    EXPECT_EQ(table->header.kind, "cloud_truth");
    EXPECT_EQ(table->header.beam_count, 28800);
    ASSERT_EQ(table->records.size(), 12u);
    const int cls = table->header.columnIndex("class"), hx = table->header.columnIndex("hit_x");
    ASSERT_GE(
        std::min({cls, hx, table->header.columnIndex("obstacle_type"), table->header.columnIndex("material"),
                  table->header.columnIndex("hit_y"), table->header.columnIndex("hit_z")}),
        0);
    // In log-time order with the other topics; each cloud is the simulator's, with one truth record (same
    // stamp) whose returned beams are its points; the 3D lidar's mount is in /tf beside the 2D one's.
    BagMessage msg;
    int64_t last = 0;
    int clouds = 0, tf_with_lidar = 0;
    SimulatedCloud want;
    for (;;) {
      auto more = (*reader)->next(msg);
      ASSERT_TRUE(more) << more.status().message();
      if (!*more) break;
      EXPECT_GE(msg.log_time_ns, last) << msg.topic;
      last = msg.log_time_ns;
      if (msg.topic == "/tf") {
        auto tf = decodeTf(msg.data);
        ASSERT_TRUE(tf);
        for (const auto& t : tf->transforms)
          if (t.child_frame_id == "velodyne") {
            ++tf_with_lidar;
            EXPECT_EQ(t.frame_id, "base_link");
            EXPECT_DOUBLE_EQ(t.translation[2], s.lidar3d->mount.z);
          }
      }
      if (msg.topic != "/points") continue;
      ASSERT_TRUE(sim.nextCloud(want));
      EXPECT_EQ(msg.log_time_ns, want.log_time_ns);
      auto cloud = decodePointCloud2(msg.data);
      ASSERT_TRUE(cloud) << cloud.status().message();
      EXPECT_EQ(cloud->data, want.cloud.data);
      const BeamTableRecord& rec = table->records[static_cast<size_t>(clouds)];
      EXPECT_EQ(rec.stamp_ns, cloud->stamp_ns);
      uint32_t returned = 0;
      for (size_t b = 0; b < 28800; ++b) {
        returned += rec.columns[static_cast<size_t>(cls)][b] != 2.0f;
        if (want.truth.point[b] >= 0) {
          EXPECT_EQ(rec.columns[static_cast<size_t>(hx)][b], want.truth.hit[b].x()) << b;
        }
      }
      EXPECT_EQ(returned, cloud->width);
      ++clouds;
    }
    EXPECT_EQ(clouds, 12);
    EXPECT_EQ(tf_with_lidar, sim.frameCount());
    auto lidar = loadYamlFile(bag + "/truth/lidar3d.yaml");
    ASSERT_TRUE(lidar) << lidar.status().message();
    EXPECT_EQ((*lidar)["rings"].as<int>(), 16);
    EXPECT_EQ((*lidar)["columns"].as<int>(), 1800);
    EXPECT_EQ((*lidar)["topic"].as<std::string>(), "/points");
    EXPECT_NEAR((*lidar)["mount"]["z"].as<double>(), s.lidar3d->mount.z, 1e-12);
  }
}

TEST(SimulationWriter, AScene3dLidarLeavesTheOtherFilesOfTheBagAsTheyWere) {
  // The 2D topics and truth of a scene with the 3D lidar equal those of the same scene without it (the /tf
  // messages aside, which gain the 3D lidar's transform).
  auto loaded = loadScene((test::sourceDir() / "data/scenes/mixed_street_3d.yaml").string());
  ASSERT_TRUE(loaded) << loaded.status().message();
  Scene with = *loaded;
  with.duration = 0.6;
  Scene without = with;
  without.lidar3d.reset();
  test::TempDir a, b;
  ASSERT_TRUE(writeSimulation(with, 4, (a / "bag").string(), BagStorage::Mcap).isOk());
  ASSERT_TRUE(writeSimulation(without, 4, (b / "bag").string(), BagStorage::Mcap).isOk());
  for (const char* file : {"labels.tbt", "poses.tbt", "sensor.yaml", "classes.yaml", "objects.yaml"})
    EXPECT_EQ(slurp(a / "bag/truth" / file), slurp(b / "bag/truth" / file)) << file;
  EXPECT_FALSE(fs::exists(b / "bag/truth/cloud_labels.tbt"));
  auto ra = BagReader::open((a / "bag").string()), rb = BagReader::open((b / "bag").string());
  ASSERT_TRUE(ra && rb);
  BagMessage ma, mb;
  int compared = 0;
  for (;;) {
    auto more = (*rb)->next(mb);
    ASSERT_TRUE(more);
    if (!*more) break;
    do {
      auto more_a = (*ra)->next(ma);
      ASSERT_TRUE(more_a && *more_a);
    } while (ma.topic == "/points");
    ASSERT_EQ(ma.topic, mb.topic);
    EXPECT_EQ(ma.log_time_ns, mb.log_time_ns);
    if (mb.topic != "/tf") {
      EXPECT_EQ(ma.data, mb.data) << mb.topic << " at " << mb.log_time_ns;
      ++compared;
    }
  }
  EXPECT_GT(compared, 80);
}

TEST(SimulationWriter, CommandLineSimulatesAScene) {
  test::TempDir dir;
  const auto scene = test::sourceDir() / "data/scenes/flat_xv11.yaml";
  const auto r = test::runTread("simulate --scene '" + scene.string() + "' --out '" + (dir / "bag").string() +
                                "' --seed 4 --storage mcap --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"scans\":150"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir / "bag" / "truth" / "labels.tbt"));
  EXPECT_TRUE(fs::exists(dir / "bag" / "metadata.yaml"));
}

}  // namespace
}  // namespace tread
