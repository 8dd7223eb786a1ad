// tread train, boundaries and plot-boundary from the command line, including kills mid-training.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <random>
#include <thread>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "SyntheticSamples.hpp"
#include "TestData.hpp"
#include "tread/io/DescriptionYaml.hpp"
#include "tread/svdd/Boundary.hpp"
#include "tread/svdd/BoundaryStore.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

struct Fixture {
  test::TempDir tmp;
  std::string robot = (test::sourceDir() / "data/robots/isr_m1.yaml").string();
  SensorModel sensor;
  std::string samples = (tmp / "drive.smp").string();
  std::string store = (tmp / "store").string();

  explicit Fixture(int n = 6000, double with_d = 1.0) {
    auto r = loadRobotDescription(robot);
    EXPECT_TRUE(r);
    auto s = loadRobotSensor(robot, *r);
    EXPECT_TRUE(s);
    sensor = *s;
    EXPECT_TRUE(writeSamplesFile(samples, test::syntheticSamples(sensor, r->name, n, 5, with_d)));
  }
  std::string trainArgs(const std::string& extra = "") const {
    return "train --samples " + test::shellQuote(samples) + " --robot " + test::shellQuote(robot) +
           " --terrain asphalt --store " + test::shellQuote(store) + " " + extra;
  }
  /// A small grid and volume: the kill test is about the store, not about the search (and runs under ASan).
  std::string quickTrainArgs() const {
    const std::string cfg = (tmp / "quick.yaml").string();
    test::writeBytes(
        cfg, "subsample: 1500\nselection: {gammas: [0.1, 0.5], nus: [0.002, 0.01], volume_points: 20000}\n");
    return trainArgs("--config " + test::shellQuote(cfg));
  }
  BoundaryKey key() const { return {"isr-m1", sensor.id(), "asphalt"}; }
};

TEST(TrainCommand, TrainsListsShowsPlotsAndRemoves) {
  Fixture f;
  const test::RunResult t = test::runTread(f.trainArgs("--json"));
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("\"moving\":{\"present\":true"), std::string::npos) << t.out;
  // The CV tables as printed, one chosen cell in each model's.
  size_t chosen = 0;
  for (size_t at = t.out.find("\"chosen\":true"); at != std::string::npos;
       at = t.out.find("\"chosen\":true", at + 1))
    ++chosen;
  EXPECT_EQ(chosen, 2u) << t.out;
  EXPECT_NE(t.out.find("\"cv\":[{\"gamma\":"), std::string::npos) << t.out;
  const test::RunResult list = test::runTread("boundaries list --store " + test::shellQuote(f.store));
  ASSERT_EQ(list.exit_code, 0) << list.err;
  EXPECT_NE(list.out.find("isr-m1/" + f.sensor.id() + "/asphalt"), std::string::npos) << list.out;
  const std::string key_args = " --store " + test::shellQuote(f.store) + " --robot " +
                               test::shellQuote(f.robot) + " --terrain asphalt";
  const test::RunResult show = test::runTread("boundaries show" + key_args);
  ASSERT_EQ(show.exit_code, 0) << show.err;
  EXPECT_NE(show.out.find("<- chosen"), std::string::npos) << show.out;
  // The moving model [d, score, residual] was trained on the mirror images of its folded deviations.
  EXPECT_NE(show.out.find("trained mirrored in [d,score]"), std::string::npos) << show.out;
  const std::string png = (f.tmp / "b.png").string();
  const test::RunResult plot = test::runTread(
      "plot-boundary --store " + test::shellQuote(f.store) + " --robot " + test::shellQuote(f.robot) +
      " --terrain asphalt --out " + test::shellQuote(png) + " --samples " + test::shellQuote(f.samples));
  ASSERT_EQ(plot.exit_code, 0) << plot.err;
  EXPECT_EQ(test::readBytes(png).substr(1, 3), "PNG");
  {
    // The moving model's three features: three panels side by side, every title inside the image (the title
    // band's last 8 columns are white: a title that ran off the right edge would be cut there).
    const cv::Mat moving = cv::imread(png, cv::IMREAD_COLOR);
    ASSERT_FALSE(moving.empty());
    EXPECT_GT(moving.cols, 3 * 520);
    int ink = 0;
    for (int r = 0; r < 40; ++r)
      for (int c = moving.cols - 8; c < moving.cols; ++c)
        ink += moving.at<cv::Vec3b>(r, c) != cv::Vec3b(255, 255, 255);
    EXPECT_EQ(ink, 0) << "a panel title runs off the image";
  }
  // The single_scan model's [residual, step] with the square-rooted step: the samples land inside the axes
  // (they are drawn as grey dots; a wrong axis unit would put them all outside and draw none).
  const test::RunResult single =
      test::runTread("plot-boundary --store " + test::shellQuote(f.store) + " --robot " +
                     test::shellQuote(f.robot) + " --terrain asphalt --model single_scan --out " +
                     test::shellQuote(png) + " --samples " + test::shellQuote(f.samples));
  ASSERT_EQ(single.exit_code, 0) << single.err;
  const cv::Mat img = cv::imread(png, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  int grey = 0;
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c) grey += img.at<cv::Vec3b>(r, c) == cv::Vec3b(150, 150, 150);
  EXPECT_GT(grey, 500) << "sample dots drawn";
  // Samples of another robot are drawn in no boundary's feature space: refused, as train refuses them.
  const std::string other = (f.tmp / "other.smp").string();
  ASSERT_TRUE(writeSamplesFile(other, test::syntheticSamples(f.sensor, "tetra-ds", 2000, 5, 1.0)));
  const test::RunResult foreign =
      test::runTread("plot-boundary --store " + test::shellQuote(f.store) + " --robot " +
                     test::shellQuote(f.robot) + " --terrain asphalt --out " +
                     test::shellQuote((f.tmp / "c.png").string()) + " --samples " + test::shellQuote(other));
  EXPECT_EQ(foreign.exit_code, 2);
  EXPECT_NE(foreign.err.find("samples of robot 'tetra-ds', not of 'isr-m1'"), std::string::npos)
      << foreign.err;
  EXPECT_FALSE(fs::exists(f.tmp / "c.png"));
  // The plot is a PNG whatever the name says: a name of another format is refused before anything is drawn.
  const test::RunResult jpg = test::runTread(
      "plot-boundary --store " + test::shellQuote(f.store) + " --robot " + test::shellQuote(f.robot) +
      " --terrain asphalt --out " + test::shellQuote((f.tmp / "c.jpg").string()));
  EXPECT_EQ(jpg.exit_code, 2);
  EXPECT_NE(jpg.err.find("c.jpg: writes a PNG image, so its name must end in .png"), std::string::npos)
      << jpg.err;
  EXPECT_FALSE(fs::exists(f.tmp / "c.jpg"));
  const test::RunResult twice_terrain = test::runTread(
      "plot-boundary --store " + test::shellQuote(f.store) + " --robot " + test::shellQuote(f.robot) +
      " --terrain asphalt asphalt --out " + test::shellQuote((f.tmp / "c.png").string()));
  EXPECT_EQ(twice_terrain.exit_code, 2);
  EXPECT_NE(twice_terrain.err.find("--terrain: asphalt is given twice"), std::string::npos)
      << twice_terrain.err;
  {
    // The sensor file the robot names is an input as much as --robot: never the plot (here a description
    // named like a PNG, which the extension check lets through).
    fs::create_directories(f.tmp / "robots");
    std::string robot = test::readBytes(f.robot);
    robot.replace(robot.find("../sensors/lms111.yaml"), 22, "lidar.png");
    test::writeBytes(f.tmp / "robots" / "isr_m1.yaml", robot);
    fs::copy_file(test::sourceDir() / "data/sensors/lms111.yaml", f.tmp / "robots" / "lidar.png");
    const std::string before = test::readBytes(f.tmp / "robots" / "lidar.png");
    const test::RunResult named =
        test::runTread("plot-boundary --store " + test::shellQuote(f.store) + " --robot " +
                       test::shellQuote(f.tmp / "robots" / "isr_m1.yaml") + " --terrain asphalt --out " +
                       test::shellQuote(f.tmp / "robots" / "lidar.png"));
    EXPECT_EQ(named.exit_code, 2);
    EXPECT_EQ(std::count(named.err.begin(), named.err.end(), '\n'), 1) << named.err;
    EXPECT_NE(named.err.find("named by --robot"), std::string::npos) << named.err;
    EXPECT_EQ(test::readBytes(f.tmp / "robots" / "lidar.png"), before);
  }
  {
    // A damaged combination beside a good one: list says which and prints nothing of the rest (no list cut
    // off half way), and the good one still loads on its own.
    const fs::path asphalt = fs::path(f.store) / "isr-m1" / f.sensor.id() / "asphalt";
    const fs::path broken = asphalt.parent_path() / "zz_broken";
    fs::create_directories(broken);
    fs::create_symlink("v000009", broken / "current");
    const test::RunResult listed = test::runTread("boundaries list --store " + test::shellQuote(f.store));
    EXPECT_EQ(listed.exit_code, 2);
    EXPECT_TRUE(listed.out.empty()) << listed.out;
    EXPECT_NE(listed.err.find("zz_broken"), std::string::npos) << listed.err;
    EXPECT_EQ(test::runTread("boundaries show" + key_args).exit_code, 0);
    fs::remove_all(broken);
    // A model file cut short in a copy of the store: list and show load the boundary as classify does, so
    // both refuse it naming the file, not only a manifest that parses.
    const fs::path copy = f.tmp / "store-copy";
    fs::copy(f.store, copy, fs::copy_options::recursive | fs::copy_options::copy_symlinks);
    const fs::path svm =
        fs::canonical(copy / "isr-m1" / f.sensor.id() / "asphalt" / "current") / "moving.svm";
    fs::resize_file(svm, fs::file_size(svm) / 2);
    for (const std::string& command : {"boundaries list --store " + test::shellQuote(copy),
                                       "boundaries show --store " + test::shellQuote(copy) + " --robot " +
                                           test::shellQuote(f.robot) + " --terrain asphalt"}) {
      const test::RunResult damaged = test::runTread(command);
      EXPECT_EQ(damaged.exit_code, 2) << command;
      EXPECT_TRUE(damaged.out.empty()) << damaged.out;
      EXPECT_NE(damaged.err.find(svm.string() + ": truncated or corrupt"), std::string::npos) << damaged.err;
    }
  }
  const test::RunResult rm = test::runTread("boundaries remove" + key_args);
  ASSERT_EQ(rm.exit_code, 0) << rm.err;
  EXPECT_EQ(test::runTread("boundaries show" + key_args).exit_code, 2);
}

TEST(TrainCommand, BadInputExitsTwoAndWritesNoBoundary) {
  Fixture f(200);
  const test::RunResult few = test::runTread(f.trainArgs());
  EXPECT_EQ(few.exit_code, 2);
  EXPECT_NE(few.err.find("200 samples"), std::string::npos) << few.err;
  EXPECT_NE(few.err.find("minimum is 500"), std::string::npos) << few.err;
  EXPECT_NE(few.err.find(f.samples), std::string::npos) << "names the samples file: " << few.err;
  EXPECT_FALSE(fs::exists(f.store)) << "a failed run creates no store";
  // The same drive twice would count twice.
  const test::RunResult twice = test::runTread(f.trainArgs() + " --samples " + test::shellQuote(f.samples));
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_NE(twice.err.find("given twice to --samples"), std::string::npos) << twice.err;
  const test::RunResult zero = test::runTread(f.trainArgs() + " --subsample 0");
  EXPECT_EQ(zero.exit_code, 2);
  EXPECT_NE(zero.err.find("--subsample"), std::string::npos) << zero.err;
  // Below the minimum a boundary may be trained from: refused, not published from 10 samples.
  const test::RunResult ten = test::runTread(f.trainArgs() + " --subsample 10");
  EXPECT_EQ(ten.exit_code, 2);
  EXPECT_NE(ten.err.find("min_samples (500)"), std::string::npos) << ten.err;
  // The config's own subsample (default 5000) under its min_samples: refused naming the config; a
  // --subsample that lifts it is checked after the override, so that run fails only for its 200 samples.
  test::writeBytes(f.tmp / "strict.yaml", "min_samples: 6000\n");
  const std::string strict = " --config " + test::shellQuote((f.tmp / "strict.yaml").string());
  const test::RunResult under = test::runTread(f.trainArgs() + strict);
  EXPECT_EQ(under.exit_code, 2);
  EXPECT_NE(under.err.find("strict.yaml: subsample 5000: below"), std::string::npos) << under.err;
  const test::RunResult lifted = test::runTread(f.trainArgs() + strict + " --subsample 10000");
  EXPECT_EQ(lifted.exit_code, 2);
  EXPECT_EQ(lifted.err.find("below min_samples"), std::string::npos) << lifted.err;
  EXPECT_NE(lifted.err.find("minimum is 6000"), std::string::npos) << lifted.err;
  // The single_scan model is for the beams without d: d in its features is refused, by flag or by file.
  const test::RunResult d_flag = test::runTread(f.trainArgs() + " --single-scan-features d,step");
  EXPECT_EQ(d_flag.exit_code, 2);
  EXPECT_NE(d_flag.err.find("tread: --single-scan-features: single_scan features list d"), std::string::npos)
      << d_flag.err;
  test::writeBytes(f.tmp / "with_d.yaml", "single_scan_features: [d, step]\n");
  const test::RunResult d_file =
      test::runTread(f.trainArgs() + " --config " + test::shellQuote((f.tmp / "with_d.yaml").string()));
  EXPECT_EQ(d_file.exit_code, 2);
  EXPECT_NE(d_file.err.find("with_d.yaml: single_scan features list d"), std::string::npos) << d_file.err;
  EXPECT_FALSE(fs::exists(f.store));
  test::writeBytes(f.tmp / "file", "x");
  const test::RunResult file_store = test::runTread(
      "train --samples " + test::shellQuote(f.samples) + " --robot " + test::shellQuote(f.robot) +
      " --terrain asphalt --store " + test::shellQuote((f.tmp / "file").string()));
  EXPECT_EQ(file_store.exit_code, 2);
  EXPECT_NE(file_store.err.find("not a folder"), std::string::npos) << file_store.err;
  const test::RunResult terrain =
      test::runTread("train --samples " + test::shellQuote(f.samples) + " --robot " +
                     test::shellQuote(f.robot) + " --terrain grass --store " + test::shellQuote(f.store));
  EXPECT_EQ(terrain.exit_code, 2);
  EXPECT_NE(terrain.err.find("grass"), std::string::npos);
  // Samples of another sensor's beam table.
  const std::string other = (f.tmp / "other.smp").string();
  ASSERT_TRUE(writeSamplesFile(
      other, test::syntheticSamples(SensorModel::planar("x", -1, 0.01, 100), "isr-m1", 2000, 1)));
  const test::RunResult mixed =
      test::runTread("train --samples " + test::shellQuote(other) + " --robot " + test::shellQuote(f.robot) +
                     " --terrain asphalt --store " + test::shellQuote(f.store));
  EXPECT_EQ(mixed.exit_code, 2);
  EXPECT_NE(mixed.err.find("sensor"), std::string::npos) << mixed.err;
  // The same id and beam count on another angle table: the message says the tables.
  const std::string shifted = (f.tmp / "shifted.smp").string();
  ASSERT_TRUE(writeSamplesFile(
      shifted, test::syntheticSamples(SensorModel::planar(f.sensor.id(), f.sensor.angleMin() + 0.01,
                                                          f.sensor.angleIncrement(), f.sensor.beamCount()),
                                      "isr-m1", 2000, 1)));
  const test::RunResult table =
      test::runTread("train --samples " + test::shellQuote(shifted) + " --robot " +
                     test::shellQuote(f.robot) + " --terrain asphalt --store " + test::shellQuote(f.store));
  EXPECT_EQ(table.exit_code, 2);
  EXPECT_NE(table.err.find("angle_min"), std::string::npos) << table.err;
  EXPECT_TRUE(!fs::exists(f.store) || BoundaryStore::open(f.store, false)->list().empty());
}

TEST(TrainCommand, TheRobotsTrainingFileForItsSensorIsTheDefaultOfConfig) {
  Fixture f(3000);
  // isr_m1.yaml with a training file named in its sensor entry (relative to the robot file).
  std::string robot = test::readBytes(f.robot);
  const std::string entry = "    sensor: ../sensors/lms111.yaml\n";
  const size_t at = robot.find(entry);
  ASSERT_NE(at, std::string::npos) << robot;
  robot.replace(at, entry.size(),
                "    sensor: " + (test::sourceDir() / "data/sensors/lms111.yaml").string() +
                    "\n    training: cfg/small.yaml\n");
  const fs::path robot_file = f.tmp / "robot.yaml";
  test::writeBytes(robot_file, robot);
  fs::create_directories(f.tmp / "cfg");
  test::writeBytes(
      f.tmp / "cfg/small.yaml",
      "subsample: 1500\nselection: {gammas: [0.1, 0.5], nus: [0.002, 0.01], volume_points: 20000}\n");
  const auto train = [&](const std::string& extra) {
    return test::runTread("train --samples " + test::shellQuote(f.samples) + " --robot " +
                          test::shellQuote(robot_file) + " --terrain asphalt --store " +
                          test::shellQuote(f.store) + " --json " + extra);
  };
  const auto samplesUsed = [](const std::string& json) {
    const std::string k = "\"samples_used\":";
    const size_t p = json.find(k);
    return p == std::string::npos ? -1 : std::stoi(json.substr(p + k.size()));
  };
  const test::RunResult robots = train("");
  ASSERT_EQ(robots.exit_code, 0) << robots.err;
  EXPECT_EQ(samplesUsed(robots.out), 1500) << robots.out;
  // --config replaces the robot's file; --sensor names another sensor, whose training the robot does not
  // name.
  test::writeBytes(f.tmp / "other.yaml", "subsample: 1200\nselection: {gammas: [0.1], nus: [0.01]}\n");
  const test::RunResult config = train("--config " + test::shellQuote(f.tmp / "other.yaml"));
  ASSERT_EQ(config.exit_code, 0) << config.err;
  EXPECT_EQ(samplesUsed(config.out), 1200) << config.out;
  const test::RunResult sensor =
      train("--sensor " + test::shellQuote(test::sourceDir() / "data/sensors/lms111.yaml"));
  ASSERT_EQ(sensor.exit_code, 0) << sensor.err;
  EXPECT_EQ(samplesUsed(sensor.out), 3000) << "the default subsample (5000) takes all: " << sensor.out;
  // A training file the robot names but that is not there: exit 2 naming it, no boundary written.
  fs::remove(f.tmp / "cfg/small.yaml");
  const size_t versions = BoundaryStore::open(f.store, false)->list().size();
  const test::RunResult missing = train("");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("training file named by --robot"), std::string::npos) << missing.err;
  EXPECT_NE(missing.err.find("small.yaml"), std::string::npos) << missing.err;
  EXPECT_EQ(std::count(missing.err.begin(), missing.err.end(), '\n'), 1) << "one line: " << missing.err;
  EXPECT_EQ(BoundaryStore::open(f.store, false)->list().size(), versions);
}

// 24 kills in the Release run; under the sanitizers a few cover the same paths (see KillDuringWriteTest).
#ifdef TREAD_SANITIZE_BUILD
constexpr int kTrainKills = 6;
#else
constexpr int kTrainKills = 24;
#endif

/// Runs `tread train` in a child and kills it with SIGKILL after `delay`.
void trainAndKill(const Fixture& f, std::chrono::microseconds delay) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl(
        "/bin/sh", "sh", "-c",
        ("exec " + test::shellQuote(test::treadExecutable()) + " " + f.quickTrainArgs() + " >/dev/null 2>&1")
            .c_str(),
        static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::this_thread::sleep_for(delay);
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
}

TEST(TrainCommand, AKillAtAnyMomentLeavesThePreviousBoundaryLoadable) {
  Fixture f;
  ASSERT_EQ(test::runTread(f.quickTrainArgs()).exit_code, 0);
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(test::runTread(f.quickTrainArgs()).exit_code, 0);
  const auto full =
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - start);
  auto store = BoundaryStore::open(f.store, false);
  ASSERT_TRUE(store);
  BoundaryExpectations expect;
  expect.beam_count = f.sensor.beamCount();
  expect.angle_min = f.sensor.angleMin();
  expect.angle_increment = f.sensor.angleIncrement();
  std::mt19937 rng(11);
  std::uniform_int_distribution<int64_t> when(0, full.count() * 11 / 10);
  for (int kill = 0; kill < kTrainKills; ++kill) {
    trainAndKill(f, std::chrono::microseconds(when(rng)));
    auto dir = store->currentDir(f.key());
    ASSERT_TRUE(dir) << "kill " << kill << ": " << dir.status().message();
    auto b = Boundary::load(*dir, f.key(), expect);
    ASSERT_TRUE(b) << "kill " << kill << ": " << b.status().message();
  }
  // The next run cleans what the killed ones left and publishes normally.
  ASSERT_EQ(test::runTread(f.quickTrainArgs()).exit_code, 0);
  for (const auto& e : fs::directory_iterator(store->combinationDir(f.key()))) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(name == "current" || (name.size() == 7 && name[0] == 'v')) << "stray " << name;
  }
}

}  // namespace
}  // namespace tread
