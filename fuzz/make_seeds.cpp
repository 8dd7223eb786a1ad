// fuzz_make_seeds OUT SCENE [BAG...]: the seeds that have to be made rather than taken from files
// (scripts/test --fuzz runs it; doc/fuzzing.md). Deterministic: the same inputs give the same files.
//  - OUT/sim_db3, OUT/sim_mcap: SCENE simulated (seed 1) into a bag of each storage, with its truth folder;
//  - OUT/fuzz_cdr/: the first messages of every type tread decodes from the simulated bag and each BAG
//    (one type byte, then the payload), plus one encoded message of every type;
//  - OUT/fuzz_beam_table/: a small predictions table, a features table and a samples file;
//  - OUT/fuzz_calib_yaml/: a small CALIB.yaml;
//  - OUT/regressions/<harness>/: regression inputs that are binary files, rebuilt here rather than committed:
//    bag_db3/sqlite-nomem-on-corrupt-file.db3, the file fuzz_bag_db3 found (sqlite answers "out of memory"
//    on a corrupt file). scripts/test --fuzz replays them with fuzz/regressions/<harness>/.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "SqliteNomemMutant.hpp"
#include "tread/io/Bag.hpp"
#include "tread/io/CalibrationFile.hpp"
#include "tread/io/FeaturesFile.hpp"
#include "tread/io/PredictionsFile.hpp"
#include "tread/io/RosMessages.hpp"
#include "tread/io/SamplesFile.hpp"
#include "tread/sim/Scene.hpp"
#include "tread/sim/Simulator.hpp"

namespace fs = std::filesystem;
using namespace tread;

namespace {

// The type byte fuzz_cdr.cpp dispatches on.
const std::map<std::string, uint8_t> kTypeByte = {{ros_types::kLaserScan, 0},    {ros_types::kImu, 1},
                                                  {ros_types::kOdometry, 2},     {ros_types::kTf, 3},
                                                  {ros_types::kInt32, 4},        {ros_types::kPointCloud2, 5},
                                                  {ros_types::kOccupancyGrid, 6}};
constexpr size_t kMaxSeedBytes = 16384;
constexpr int kPerTypeAndBag = 3;

[[noreturn]] void die(const std::string& what) {
  std::fprintf(stderr, "fuzz_make_seeds: %s\n", what.c_str());
  std::exit(1);
}

void check(const Status& s) {
  if (!s) die(s.message());
}

void writeCdr(const fs::path& dir, const std::string& name, uint8_t type, const std::vector<uint8_t>& cdr) {
  std::ofstream out(dir / name, std::ios::binary);
  out.put(static_cast<char>(type));
  out.write(reinterpret_cast<const char*>(cdr.data()), static_cast<std::streamsize>(cdr.size()));
  if (!out) die((dir / name).string() + ": write failed");
}

void messagesOf(const std::string& bag_path, int index, const fs::path& dir) {
  auto bag = BagReader::open(bag_path);
  if (!bag) die(bag.status().message());
  std::map<std::string, std::string> type_of;
  for (const auto& t : (*bag)->topics()) type_of[t.name] = t.type;
  std::map<std::string, int> taken;
  BagMessage msg;
  while (true) {
    auto more = (*bag)->next(msg);
    if (!more) die(more.status().message());
    if (!*more) break;
    const auto type = kTypeByte.find(type_of[msg.topic]);
    if (type == kTypeByte.end() || msg.data.size() > kMaxSeedBytes) continue;
    int& k = taken[type->first];
    if (k >= kPerTypeAndBag) continue;
    writeCdr(dir,
             "bag" + std::to_string(index) + "_t" + std::to_string(type->second) + "_" + std::to_string(k),
             type->second, msg.data);
    ++k;
  }
}

void encodedMessages(const fs::path& dir) {
  LaserScan scan;
  scan.stamp_ns = 1700000000123456789;
  scan.frame_id = "laser";
  scan.angle_min = -1.5f;
  scan.angle_increment = 0.5f;
  scan.angle_max = 1.5f;
  scan.range_min = 0.1f;
  scan.range_max = 10.0f;
  scan.ranges = {1.0f, 2.0f, 0.0f, 1.0f / 0.0f, 3.0f, 4.0f, 5.0f};
  scan.intensities = {1, 2, 3, 4, 5, 6, 7};
  writeCdr(dir, "enc_t0", 0, encodeLaserScan(scan));
  ImuMessage imu;
  imu.stamp_ns = 1700000000000000000;
  imu.frame_id = "imu";
  imu.orientation = {0.0, 0.0, 0.0, 1.0};
  imu.linear_acceleration = {0.0, 0.0, 9.81};
  writeCdr(dir, "enc_t1", 1, encodeImu(imu));
  OdometryMessage odom;
  odom.stamp_ns = 1700000000000000000;
  odom.frame_id = "odom";
  odom.child_frame_id = "base_link";
  odom.position = {1.0, 2.0, 0.0};
  odom.orientation = {0.0, 0.0, 0.3826834, 0.9238795};
  odom.linear_velocity = {0.5, 0.0, 0.0};
  writeCdr(dir, "enc_t2", 2, encodeOdometry(odom));
  TfMessage tf;
  TransformMessage t;
  t.stamp_ns = 1700000000000000000;
  t.frame_id = "odom";
  t.child_frame_id = "base_link";
  tf.transforms = {t, t};
  tf.transforms[1].frame_id = "base_link";
  tf.transforms[1].child_frame_id = "laser";
  writeCdr(dir, "enc_t3", 3, encodeTf(tf));
  writeCdr(dir, "enc_t4", 4, encodeInt32(90));
  PointCloud2Message pc;
  pc.stamp_ns = 1700000000000000000;
  pc.frame_id = "velodyne";
  pc.height = 1;
  pc.width = 2;
  pc.fields = {{"x", 0, 7, 1}, {"y", 4, 7, 1}, {"z", 8, 7, 1}, {"ring", 12, 4, 1}};
  pc.point_step = 14;
  pc.row_step = 28;
  pc.data.assign(28, 0x3f);
  pc.is_dense = true;
  writeCdr(dir, "enc_t5", 5, encodePointCloud2(pc));
  OccupancyGridMessage grid;
  grid.stamp_ns = 1700000000000000000;
  grid.frame_id = "map";
  grid.resolution = 0.05f;
  grid.width = 3;
  grid.height = 2;
  grid.data = {0, 100, -1, 0, 50, -1};
  writeCdr(dir, "enc_t6", 6, encodeOccupancyGrid(grid));
}

void tables(const fs::path& dir) {
  Predictions p;
  p.beam_count = 4;
  p.meta = {{"method", "baseline"}, {"bag", "sim"}};
  p.has_sigma_h = true;
  for (int k = 0; k < 2; ++k) {
    PredictionScan s;
    s.stamp_ns = 1000 + k;
    s.label = {0, 1, 2, 0};
    s.score = {0.5f, -1.0f, 0.0f / 0.0f, 2.0f};
    s.sigma_h = {0.01f, 0.02f, 0.01f, 0.0f};
    p.scans.push_back(s);
  }
  check(writePredictions((dir / "predictions.tbt").string(), p));
  auto f =
      FeaturesFileWriter::create((dir / "features.tbt").string(), 3, {{"sensor", "xv11"}, {"gp", "fast"}});
  if (!f) die(f.status().message());
  for (int k = 0; k < 2; ++k) {
    FeatureScanRecord r;
    r.stamp_ns = 2000 + k;
    r.d = r.r = r.residual = r.height = r.x = r.y = r.z = r.step = r.score = {0.1f, 0.2f, 0.3f};
    r.valid = r.d_valid = r.ground = {1, 0, 1};
    r.reason = {0, 3, 1};
    check(f->append(r));
  }
  check(f->close());
  SampleSet set;
  set.header.robot = "tetra-ds";
  set.header.sensor_id = "xv11";
  set.header.beam_count = 4;
  set.header.angle_min = -0.5;
  set.header.angle_increment = 0.25;
  set.header.collection = "footprint";
  set.header.margin = 0.05;
  set.header.horizon = 2.0;
  set.header.sources = {"bag_a"};
  set.header.materials = {"pvc", "grass"};
  for (int k = 0; k < 3; ++k) {
    Sample s;
    s.stamp_ns = 3000 + k;
    s.bin = static_cast<uint16_t>(k);
    s.material = static_cast<uint8_t>(k % 2);
    s.d_valid = 1;
    s.features = {0.1f, 0.2f, 0.3f, 0.4f, 0.5f};
    s.x = 1.0f;
    s.y = 2.0f;
    set.samples.push_back(s);
  }
  check(writeSamplesFile((dir / "samples.smp").string(), set));
}

void calibration(const fs::path& dir) {
  SensorCalibration c;
  c.sensor_id = "xv11";
  c.preset = "xv11";
  c.beam_count = 4;
  c.angle_min = -0.5;
  c.angle_increment = 0.25;
  c.mount = {0.2, 0.0, 0.3, 0.0, 0.52, 0.0};
  c.held = {"z"};
  c.range_bias = {0.001, -0.002, 0.0, 0.003};
  c.range_bias_variance = {1e-6, 1e-6, 1.0, 1e-6};
  c.uncalibrated = {2};
  c.noise_sigma = 0.01;
  c.scans_used = 12;
  check(saveCalibration((dir / "CALIB.yaml").string(), c));
}

/// The mutant's source: a bag like rosbag2's multiple_files_2.db3 (one /chatter std_msgs/msg/String topic,
/// 529 messages "test"), written with the repository's writer, then corrupted.
void sqliteNomemRegression(const fs::path& file) {
  const fs::path bag = file.parent_path().parent_path() / "chatter_nomem_source";
  std::error_code ec;
  fs::remove_all(bag, ec);
  check(fuzz::writeNomemSourceBag(bag.string()));
  const fs::path db = bag / "chatter_nomem_source_0.db3";
  std::ifstream in(db, std::ios::binary);
  std::vector<uint8_t> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (!fuzz::corruptLikeTheSqliteNomemMutant(bytes)) die(db.string() + ": no messages page to corrupt");
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) die(file.string() + ": write failed");
  fs::remove_all(bag, ec);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) die("usage: fuzz_make_seeds OUT SCENE [BAG...]");
  const fs::path out = argv[1];
  std::error_code ec;
  for (const char* sub : {"fuzz_cdr", "fuzz_beam_table", "fuzz_calib_yaml"})
    fs::create_directories(out / sub, ec);
  auto scene = loadScene(argv[2]);
  if (!scene) die(scene.status().message());
  const std::vector<std::pair<std::string, BagStorage>> sims = {{"sim_db3", BagStorage::Sqlite3},
                                                                {"sim_mcap", BagStorage::Mcap}};
  for (const auto& [name, storage] : sims) {
    fs::remove_all(out / name, ec);
    check(writeSimulation(*scene, 1, (out / name).string(), storage));
  }
  fs::create_directories(out / "regressions" / "bag_db3", ec);
  sqliteNomemRegression(out / "regressions" / "bag_db3" / "sqlite-nomem-on-corrupt-file.db3");
  std::vector<std::string> bags = {(out / "sim_db3").string()};  // sim_mcap holds the same messages
  for (int i = 3; i < argc; ++i) bags.push_back(argv[i]);
  for (size_t i = 0; i < bags.size(); ++i) messagesOf(bags[i], static_cast<int>(i), out / "fuzz_cdr");
  encodedMessages(out / "fuzz_cdr");
  tables(out / "fuzz_beam_table");
  calibration(out / "fuzz_calib_yaml");
  return 0;
}
