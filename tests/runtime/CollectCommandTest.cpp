// tread collect: the simulator truth test of the footprint rule (the acceptance test) and the
// command's refusals.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>

#include "tread/core/Polygon.hpp"

#include "../common/TestData.hpp"
#include "tread/io/Bag.hpp"
#include "tread/io/BeamTableFile.hpp"
#include "tread/io/RosMessages.hpp"
#include "tread/io/SamplesFile.hpp"
#include "tread/sim/Scene.hpp"
#include "tread/sim/Simulator.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

constexpr double kMargin = 0.02;     // the command's default footprint shrink [m]
constexpr double kHorizon = 3.0;     // the command's default horizon [m]
constexpr double kPoseStep = 0.005;  // true poses sampled every 5 ms: at most 6 mm apart at 1.2 m/s
// Random-walk odometry noise is noise * sqrt(d) * N(0, 1) per axis; 5 sigma bounds every sample of a run.
constexpr double kNoiseSigmas = 5.0;

/// A shipped scene shortened to `seconds`, with its robot path made absolute, written into `dir`.
fs::path shortScene(const test::TempDir& dir, const std::string& name, double seconds) {
  std::ifstream in(test::sourceDir() / "data/scenes" / (name + ".yaml"));
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::string key = "robot: ../robots/";
  const size_t at = text.find(key);
  text.replace(at, key.size(), "robot: " + (test::sourceDir() / "data/robots").string() + "/");
  if (seconds > 0.0) text = test::withTopLevelKey(text, "duration", std::to_string(seconds));
  const fs::path p = dir / (name + ".yaml");
  std::ofstream(p) << text;
  return p;
}

/// Distance by which a base-frame point lies outside a polygon (0 inside).
double outside(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  return polygonContains(poly, p) ? 0.0 : distanceToPolygonEdges(poly, p);
}

/// The true path: poses every kPoseStep seconds with the true distance travelled.
struct TruePath {
  std::vector<PlanarPose> pose;
  std::vector<double> travelled;
  int64_t start_ns = 0;

  TruePath(const Simulator& sim, double seconds) {
    double s = 0.0;
    for (double t = 0.0; t <= seconds + 1.0; t += kPoseStep) {
      const PlanarPose p = sim.poseAt(t);
      if (!pose.empty()) s += std::hypot(p.x - pose.back().x, p.y - pose.back().y);
      pose.push_back(p);
      travelled.push_back(s);
    }
    start_ns = pose.front().stamp_ns;
  }
  size_t indexAt(int64_t stamp_ns) const {
    const double t = static_cast<double>(stamp_ns - start_ns) * 1e-9;
    return std::min(pose.size() - 1, static_cast<size_t>(std::max(0.0, std::floor(t / kPoseStep))));
  }
};

/// The odometry error bound after `dist` metres of travel, for a point `lever` metres from the robot:
/// the scene's odometry replays the true motion with (1 + scale_error) on distance (scale_error * dist along
/// the path), yaw_drift rad per metre (a yaw error of yaw_drift * dist, which swings the point about the
/// robot by that angle times the lever and bends the path itself by yaw_drift * dist^2 / 2), and a position
/// random walk noise * sqrt(dist) per axis (bounded at kNoiseSigmas sigmas, both axes).
double odometryBound(const SceneOdometry& o, double dist, double lever) {
  return o.scale_error * dist + o.yaw_drift * dist * (lever + 0.5 * dist) +
         kNoiseSigmas * std::sqrt(2.0) * o.noise * std::sqrt(dist);
}

struct TruthFigures {
  size_t samples = 0, traversable = 0, outside_bound = 0;
  double max_outside = 0.0;  ///< largest distance of a true hit outside the whole true swept footprint [m]
  double seconds = 0.0;      ///< simulate + collect
};

/// For one sample: the least distance outside the true footprint over the true poses after its scan (within
/// the horizon), and whether some pose has it within margin + the odometry bound at that pose's travel.
std::pair<double, bool> coverage(const TruePath& path, const Scene& scene, int64_t stamp,
                                 const Eigen::Vector2d& hit) {
  const size_t k0 = path.indexAt(stamp);
  const Eigen::Vector2d at_scan(path.pose[k0].x, path.pose[k0].y);
  const double lever = (hit - at_scan).norm();
  double best = INFINITY;
  bool ok = false;
  for (size_t k = k0; k < path.pose.size(); ++k) {
    const double dist = path.travelled[k] - path.travelled[k0];
    if (dist > kHorizon + 0.5) break;
    const PlanarPose& p = path.pose[k];
    const double c = std::cos(p.yaw), s = std::sin(p.yaw);
    const Eigen::Vector2d d = hit - Eigen::Vector2d(p.x, p.y);
    const double out = outside(scene.robot.footprint, {c * d.x() + s * d.y(), -s * d.x() + c * d.y()});
    best = std::min(best, out);
    ok = ok || out <= kMargin + odometryBound(scene.odometry, dist, lever);
  }
  return {best, ok};
}

// Simulator stamps start at this fixed epoch (doc/simulator.md): Simulator::poseAt(t) is at epoch + t.
constexpr int64_t kSimEpochNs = 1'700'000'000'000'000'000;

TruthFigures runTruth(const std::string& name, uint64_t seed, double seconds) {
  test::TempDir dir;
  const fs::path scene_path = shortScene(dir, name, seconds);
  auto scene = loadScene(scene_path.string());
  EXPECT_TRUE(scene) << scene.status().message();
  if (!scene) return {};
  const auto t0 = std::chrono::steady_clock::now();
  const auto bag = dir / "bag";
  auto r = test::runTread("simulate --scene " + test::shellQuote(scene_path) + " --seed " +
                          std::to_string(seed) + " --out " + test::shellQuote(bag));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto smp = dir / "s.smp";
  const std::string robot_yaml =
      (test::sourceDir() / "data/robots" / (name == "indoor_hall" ? "tetra_ds.yaml" : "isr_m1.yaml"))
          .string();
  r = test::runTread("collect --bag " + test::shellQuote(bag) + " --robot " + test::shellQuote(robot_yaml) +
                     " --terrain floor --out " + test::shellQuote(smp));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  TruthFigures fig;
  fig.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  auto set = readSamplesFile(smp.string());
  auto truth = readBeamTable((bag / "truth/labels.tbt").string());
  EXPECT_TRUE(set && truth);
  if (!set || !truth) return fig;
  const int cls = truth->header.columnIndex("class");
  const int hx = truth->header.columnIndex("hit_x"), hy = truth->header.columnIndex("hit_y");
  Simulator sim(*scene, seed);
  const auto last = truth->records.empty() ? kSimEpochNs : truth->records.back().stamp_ns;
  const TruePath path(sim, static_cast<double>(last - kSimEpochNs) * 1e-9);
  for (const Sample& s : set->samples) {
    const int k = truth->find(s.stamp_ns);
    EXPECT_GE(k, 0) << "sample stamp " << s.stamp_ns << " is no scan of the truth";
    if (k < 0) continue;
    const auto& rec = truth->records[static_cast<size_t>(k)];
    ++fig.samples;
    fig.traversable += rec.columns[static_cast<size_t>(cls)][s.bin] == 0.0f;
    const Eigen::Vector2d hit(rec.columns[static_cast<size_t>(hx)][s.bin],
                              rec.columns[static_cast<size_t>(hy)][s.bin]);
    const auto [best, ok] = coverage(path, *scene, s.stamp_ns, hit);
    fig.max_outside = std::max(fig.max_outside, best);
    fig.outside_bound += !ok;
  }
  return fig;
}

TruthFigures printTruth(const std::string& name, uint64_t seed, double seconds) {
  const TruthFigures f = runTruth(name, seed, seconds);
  std::cout << name << " (" << seconds << " s, seed " << seed << "): " << f.samples << " samples, "
            << 100.0 * static_cast<double>(f.traversable) / std::max<double>(1.0, f.samples)
            << " % truly traversable, max outside the true swept footprint " << f.max_outside << " m, "
            << f.outside_bound << " outside the bound; simulate + collect " << f.seconds << " s\n";
  return f;
}

void expectTruth(const std::string& name, uint64_t seed, double seconds) {
  const TruthFigures f = printTruth(name, seed, seconds);
  EXPECT_GT(f.samples, 1000u);
  EXPECT_GE(static_cast<double>(f.traversable), 0.999 * static_cast<double>(f.samples));
  EXPECT_EQ(f.outside_bound, 0u);
}

TEST(CollectCommand, SimulatedIndoorHallSamplesAreTrulyTraversableAndUnderTheTrueFootprint) {
  expectTruth("indoor_hall", 11, 25.0);
}

// The first 6 s: the wait, the 3 cm curb (traversable for the ISR-M1's 4 cm) and onto the granite, up to the
// first drain. Beyond it the campus path is not a clean truth test (doc/collect.md, "Limits"): it passes 2.5
// cm beside a drain whose wheel-radius band the truth calls obstacle, and it drives off the far end of the
// ramp's 8 cm platform.
TEST(CollectCommand, SimulatedOutdoorCampusSamplesAreTrulyTraversableAndUnderTheTrueFootprint) {
  expectTruth("outdoor_campus", 12, 6.0);
}

// The whole shipped scenes, for the figures of doc/collect.md (run with --gtest_also_run_disabled_tests).
TEST(CollectCommand, DISABLED_FullScenesFigures) {
  printTruth("indoor_hall", 1, 0.0);
  printTruth("outdoor_campus", 1, 0.0);
}

/// A short simulated bag of a scene.
fs::path simulate(const test::TempDir& dir, const std::string& scene, double seconds) {
  const fs::path p = shortScene(dir, scene, seconds);
  const auto bag = dir / "bag";
  auto r =
      test::runTread("simulate --scene " + test::shellQuote(p) + " --seed 3 --out " + test::shellQuote(bag));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return bag;
}

std::string robot(const std::string& name) {
  return test::shellQuote(test::sourceDir() / "data/robots" / name);
}

TEST(CollectCommand, JsonSummaryParsesAndCountsAdd) {
  test::TempDir dir;
  const auto bag = simulate(dir, "indoor_hall", 12.0);
  auto r = test::runTread("collect --bag " + test::shellQuote(bag) + " --robot " + robot("tetra_ds.yaml") +
                          " --terrain pvc --out " + test::shellQuote(dir / "s.smp") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_FALSE(r.out.empty());
  EXPECT_EQ(r.out.front(), '{');
  for (const char* key :
       {"\"samples\":", "\"samples_with_d\":", "\"beams_hit\":", "\"distance\":", "\"scans\":"})
    EXPECT_NE(r.out.find(key), std::string::npos) << key << " in " << r.out;
  auto set = readSamplesFile((dir / "s.smp").string());
  ASSERT_TRUE(set) << set.status().message();
  EXPECT_NE(r.out.find("\"samples\":" + std::to_string(set->samples.size()) + ","), std::string::npos)
      << r.out;
  EXPECT_EQ(set->header.collection, "footprint");
  EXPECT_EQ(set->header.materials, std::vector<std::string>{"pvc"});
  EXPECT_EQ(set->header.robot, "tetra-ds");
  EXPECT_EQ(set->header.feature_config_hash.size(), 16u);
  // A short drive: the thin-drive warning names the bag.
  EXPECT_NE(r.err.find("warning: "), std::string::npos) << r.err;
}

/// A copy of `in` with every `every`-th odometry message's position made NaN. @return how many were.
int withNanOdometry(const fs::path& in, const fs::path& out, int every) {
  auto reader = BagReader::open(in.string());
  auto writer = BagWriter::create(out.string(), BagStorage::Sqlite3);
  EXPECT_TRUE(reader && writer);
  if (!reader || !writer) return 0;
  std::string odom_topic;
  for (BagTopic t : (*reader)->topics()) {
    if (t.type == ros_types::kOdometry) odom_topic = t.name;
    t.message_count = 0;
    EXPECT_TRUE((*writer)->addTopic(t));
  }
  int seen = 0, spoilt = 0;
  BagMessage msg;
  for (;;) {
    auto more = (*reader)->next(msg);
    EXPECT_TRUE(more) << more.status().message();
    if (!more || !*more) break;
    if (msg.topic == odom_topic && ++seen % every == 0) {
      auto odom = decodeOdometry(msg.data);
      EXPECT_TRUE(odom) << odom.status().message();
      if (!odom) continue;
      odom->position[0] = std::numeric_limits<double>::quiet_NaN();
      msg.data = encodeOdometry(*odom);
      ++spoilt;
    }
    EXPECT_TRUE((*writer)->write(msg));
  }
  EXPECT_TRUE((*writer)->close());
  return spoilt;
}

TEST(CollectCommand, NanOdometryMessagesAreDroppedAndCountedAndTheDriveStillGivesItsSamples) {
  test::TempDir dir;
  const auto bag = simulate(dir, "indoor_hall", 12.0);
  const int spoilt = withNanOdometry(bag, dir / "nan_bag", 10);
  ASSERT_GT(spoilt, 5);
  const auto collect = [&](const fs::path& b, const std::string& out) {
    return test::runTread("collect --bag " + test::shellQuote(b) + " --robot " + robot("tetra_ds.yaml") +
                          " --terrain pvc --out " + test::shellQuote(dir / out) + " --json");
  };
  auto clean = collect(bag, "clean.smp");
  auto faulty = collect(dir / "nan_bag", "nan.smp");
  ASSERT_EQ(clean.exit_code, 0) << clean.err;
  ASSERT_EQ(faulty.exit_code, 0) << faulty.err;
  EXPECT_NE(faulty.out.find("\"odometry_not_finite\":" + std::to_string(spoilt) + ","), std::string::npos)
      << faulty.out;
  EXPECT_NE(faulty.err.find("non-finite position"), std::string::npos) << "said once: " << faulty.err;
  auto a = readSamplesFile((dir / "clean.smp").string());
  auto b = readSamplesFile((dir / "nan.smp").string());
  ASSERT_TRUE(a && b);
  // Before, NaN poses went into the path length and the footprint's interpolation, and samples were lost.
  EXPECT_GT(a->samples.size(), 1000u);
  EXPECT_GT(static_cast<double>(b->samples.size()), 0.97 * static_cast<double>(a->samples.size()));
}

TEST(CollectCommand, MaterialMapLabelsByPolygon) {
  test::TempDir dir;
  const auto bag = simulate(dir, "indoor_hall", 25.0);
  // The hall's granite region starts at x = 4 (the odometry frame starts at the true start pose).
  std::ofstream(dir / "map.yaml")
      << "default: pvc\nmaterials:\n"
         "  - {name: granite, frame: odom, polygon: [[4, -2], [9.5, -2], [9.5, 2], [4, 2]]}\n";
  auto r = test::runTread("collect --bag " + test::shellQuote(bag) + " --robot " + robot("tetra_ds.yaml") +
                          " --material-map " + test::shellQuote(dir / "map.yaml") + " --out " +
                          test::shellQuote(dir / "s.smp"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto set = readSamplesFile((dir / "s.smp").string());
  ASSERT_TRUE(set);
  ASSERT_EQ(set->header.materials, (std::vector<std::string>{"granite", "pvc"}));
  size_t granite = 0;
  for (const Sample& s : set->samples) {
    EXPECT_EQ(s.material == 0, s.x >= 4.0f && s.x <= 9.5f) << s.x;
    granite += s.material == 0;
  }
  EXPECT_GT(granite, 0u);
}

TEST(CollectCommand, NeverMovingRobotExits2NamingTheBag) {
  test::TempDir dir;
  const auto bag = simulate(dir, "flat_urg04lx", 3.0);
  auto r = test::runTread("collect --bag " + test::shellQuote(bag) + " --robot " + robot("tetra_ds.yaml") +
                          " --terrain pvc --out " + test::shellQuote(dir / "s.smp"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(bag.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("never moves"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "s.smp"));
}

TEST(CollectCommand, BagWithoutOdometryExits2NamingTheBag) {
  TREAD_REQUIRE_SHARED_DATA("turboslam-tilted-rplidar/lidar_scan");
  test::TempDir dir;
  const auto bag = test::sharedDataDir() / "turboslam-tilted-rplidar/lidar_scan";
  auto r =
      test::runTread("collect --bag " + test::shellQuote(bag) + " --robot " + robot("tetra_ds.yaml") +
                     " --sensor " + test::shellQuote(test::sourceDir() / "data/sensors/rplidar_c1.yaml") +
                     " --terrain pvc --out " + test::shellQuote(dir / "s.smp"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(bag.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("odometry"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "s.smp"));
}

TEST(CollectCommand, OutNamingAnInputOrAFolderExits2AndLeavesItIntact) {
  test::TempDir dir;
  const auto bag = simulate(dir, "flat_urg04lx", 1.0);
  fs::path db3;
  for (const auto& e : fs::directory_iterator(bag))
    if (e.path().extension() == ".db3") db3 = e.path();
  ASSERT_FALSE(db3.empty());
  const std::string before = test::readBytes(db3);
  // Through a symlink, so the check must resolve it.
  fs::create_symlink(db3, dir / "link.smp");
  for (const fs::path& out : {db3, dir / "link.smp"}) {
    auto r = test::runTread("collect --bag " + test::shellQuote(bag) + " --robot " + robot("tetra_ds.yaml") +
                            " --terrain pvc --out " + test::shellQuote(out));
    EXPECT_EQ(r.exit_code, 2) << out;
    EXPECT_NE(r.err.find(out.string()), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("input"), std::string::npos) << r.err;
  }
  EXPECT_EQ(test::readBytes(db3), before);
  const std::string robot_file = (test::sourceDir() / "data/robots/tetra_ds.yaml").string();
  auto r =
      test::runTread("collect --bag " + test::shellQuote(bag) + " --robot " + test::shellQuote(robot_file) +
                     " --terrain pvc --out " + test::shellQuote(robot_file));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(robot_file), std::string::npos) << r.err;
  r = test::runTread("collect --bag " + test::shellQuote(bag) + " --robot " + robot("tetra_ds.yaml") +
                     " --terrain pvc --out " + test::shellQuote(bag));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not a regular file"), std::string::npos) << r.err;
}

TEST(CollectCommand, UsageErrorsExit2) {
  test::TempDir dir;
  const std::string out = " --out " + test::shellQuote(dir / "s.smp");
  auto r = test::runTread("collect --robot " + robot("tetra_ds.yaml") + " --terrain pvc" + out);
  EXPECT_EQ(r.exit_code, 2);
  r = test::runTread("collect --bag x --robot " + robot("tetra_ds.yaml") + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--terrain"), std::string::npos) << r.err;
  r = test::runTread("collect --bag x --robot " + robot("tetra_ds.yaml") + " --terrain pvc --margin -1" +
                     out);
  EXPECT_EQ(r.exit_code, 2);
  r = test::runTread("collect --casia x --robot " + robot("casia_vehicle.yaml") + " --terrain road" + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--corridor"), std::string::npos) << r.err;
}

TEST(CollectCommand, CasiaCorridorFromUnlabelledFrames) {
  TREAD_REQUIRE_SHARED_DATA("casia-curb-vlp16");
  test::TempDir dir;
  auto r = test::runTread("collect --casia " + test::shellQuote(test::sharedDataDir() / "casia-curb-vlp16") +
                          " --corridor " + test::shellQuote(test::sourceDir() / "data/casia/corridor.yaml") +
                          " --robot " + robot("casia_vehicle.yaml") + " --terrain road --out " +
                          test::shellQuote(dir / "c.smp") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto set = readSamplesFile((dir / "c.smp").string());
  ASSERT_TRUE(set) << set.status().message();
  EXPECT_EQ(set->header.collection, "corridor");
  EXPECT_EQ(set->header.beam_count, 3600);
  EXPECT_GT(set->samples.size(), 1000u);
  EXPECT_NE(r.out.find("\"lines_skipped_labelled\":70"), std::string::npos)
      << "10 frames x 7 rings: " << r.out;
  for (const Sample& s : set->samples) {
    EXPECT_EQ(s.d_valid, 0);
    EXPECT_TRUE(std::isnan(s.x));
  }
}

TEST(CollectCommand, ACasiaFolderOfLabelledFramesOnlyIsExit2AndWritesNothing) {
  TREAD_REQUIRE_SHARED_DATA("casia-curb-vlp16");
  test::TempDir dir;
  // Two labelled frames of the shared folder, linked.
  const fs::path src = test::sharedDataDir() / "casia-curb-vlp16";
  fs::create_directories(dir / "casia" / "frames");
  fs::create_directories(dir / "casia" / "labels");
  int linked = 0;
  for (const auto& e : fs::directory_iterator(src / "labels")) {
    if (linked == 2) break;
    const std::string stem = e.path().stem().string();
    fs::create_symlink(e.path(), dir / "casia" / "labels" / e.path().filename());
    fs::create_symlink(src / "frames" / (stem + ".bin"), dir / "casia" / "frames" / (stem + ".bin"));
    ++linked;
  }
  ASSERT_EQ(linked, 2);
  auto r = test::runTread("collect --casia " + test::shellQuote(dir / "casia") + " --corridor " +
                          test::shellQuote(test::sourceDir() / "data/casia/corridor.yaml") + " --robot " +
                          robot("casia_vehicle.yaml") + " --terrain road --out " +
                          test::shellQuote(dir / "c.smp"));
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("all 2 frames are labelled"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "c.smp"));
  // A corridor on a ring the folder's scan lines do not reach (rings 0-6) promises rings it cannot give.
  std::string corridor = test::readBytes(test::sourceDir() / "data/casia/corridor.yaml");
  corridor.replace(corridor.find("max_ring: 6"), 11, "max_ring: 9");
  test::writeBytes(dir / "corridor.yaml", corridor);
  r = test::runTread("collect --casia " + test::shellQuote(dir / "casia") + " --corridor " +
                     test::shellQuote(dir / "corridor.yaml") + " --robot " + robot("casia_vehicle.yaml") +
                     " --terrain road --out " + test::shellQuote(dir / "c.smp"));
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("corridor.yaml: max_ring 9 lies beyond the folder's scan lines (rings 0-6)"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "c.smp"));
}

}  // namespace
}  // namespace tread
