// `tread terrain3d train | classify` (apps/src/cmd_terrain3d.cpp) and `tread eval` on its per-point
// predictions: the round trip on the shared SemanticKITTI folder, the model file checks (exit 2 naming the
// file) and the output checks.
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "KittiSequence.hpp"
#include "TerrainTestData.hpp"
#include "TestData.hpp"
#include "tread/terrain/TerrainForest.hpp"
#include "tread/terrain/TraversabilityForest.hpp"

namespace tread {
namespace {

using test::shellQuote;
namespace fs = std::filesystem;

std::string kitti() {
  return shellQuote(test::kittiDir());
}

TEST(Terrain3dCommand, TrainClassifyAndEvalOnSemanticKitti) {
  TREAD_REQUIRE_SHARED_DATA("semantickitti-00");
  test::TempDir dir;
  const auto model = dir / "forest.trf", basic = dir / "basic.tbt", adaptive = dir / "adaptive.tbt";
  auto r = test::runTread("terrain3d train --semantickitti " + kitti() + " --out " + shellQuote(model));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("no dirt cells"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("KITTI sequence 00 holds no dirt"), std::string::npos) << r.out;
  r = test::runTread("terrain3d classify --semantickitti " + kitti() + " --out " + shellQuote(basic));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("6 frames"), std::string::npos) << r.out;
  r = test::runTread("terrain3d classify --semantickitti " + kitti() + " --model " + shellQuote(model) +
                     " --robot " + shellQuote(test::sourceDir() / "data/robots/kitti_car.yaml") + " --out " +
                     shellQuote(adaptive));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("terrain updates"), std::string::npos) << r.out;
  r = test::runTread("eval --pred " + shellQuote(basic) + " --pred " + shellQuote(adaptive) + " --truth " +
                     kitti() + " --label-map " +
                     shellQuote(test::sourceDir() / "data/label_maps/semantickitti.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("terrain3d-basic"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("terrain3d-adaptive"), std::string::npos) << r.out;
  // Scan 0 as two records of 65,536 points; the other five scans are unlabelled.
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(unlabelled records of points \(not scored\) +10 )")))
      << r.out;
  // Frames and records are counted apart: one labelled frame, two records of its points.
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(labelled frames scored +1 )"))) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(records of points scored +2 )"))) << r.out;
  std::printf("%s", r.out.substr(0, r.out.find("specificity by obstacle type")).c_str());
  // Per-point predictions need a label map.
  r = test::runTread("eval --pred " + shellQuote(basic) + " --truth " + kitti());
  EXPECT_EQ(r.exit_code, 2);
}

TEST(Terrain3dCommand, PointsThatAreNotFiniteAreUnknownAndCounted) {
  TREAD_REQUIRE_SHARED_DATA("semantickitti-00");
  test::TempDir dir;
  const fs::path copy = dir / "kitti";
  fs::copy(test::kittiDir(), copy, fs::copy_options::recursive);
  // Three points of scan 2 (x, y, z, reflectance as float32) lose a coordinate: NaN, +inf, -inf.
  const fs::path scan2 = copy / "velodyne" / "000002.bin";
  fs::permissions(scan2, fs::perms::owner_write, fs::perm_options::add);
  std::string bytes = test::readBytes(scan2);
  const float faults[] = {std::nanf(""), std::numeric_limits<float>::infinity(),
                          -std::numeric_limits<float>::infinity()};
  for (size_t k = 0; k < 3; ++k) std::memcpy(&bytes[(100 + 1000 * k) * 16 + 4 * k], &faults[k], 4);
  test::writeBytes(scan2, bytes);
  // Scan 4 is an empty file and times.txt is gone: faults in good data, each said once.
  const fs::path scan4 = copy / "velodyne" / "000004.bin";
  fs::permissions(scan4, fs::perms::owner_write, fs::perm_options::add);
  test::writeBytes(scan4, "");
  fs::permissions(copy, fs::perms::owner_write, fs::perm_options::add);
  fs::remove(copy / "times.txt");
  auto r = test::runTread("terrain3d classify --semantickitti " + shellQuote(copy) + " --out " +
                          shellQuote(dir / "p.tbt"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("(3 of them not a finite point)"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("1 of 6 frames hold no point (first: 000004.bin)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("has no times.txt: scans stamped at KITTI's nominal 10 Hz"), std::string::npos)
      << r.err;
  r = test::runTread("terrain3d classify --semantickitti " + kitti() + " --out " + shellQuote(dir / "q.tbt"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("(0 of them not a finite point)"), std::string::npos) << r.out;
}

TEST(Terrain3dCommand, TrainTakesAnotherTerrainLabelMap) {
  TREAD_REQUIRE_SHARED_DATA("semantickitti-00");
  test::TempDir dir;
  // SemanticKITTI's terrain (72) trained as dirt instead of grass: the classes follow the file.
  const auto labels = dir / "labels.yaml";
  {
    std::ofstream f(labels);
    f << "dataset: semantickitti\nstreet: [40, 44, 48, 60]\ndirt: [72]\n"
         "other: [10, 11, 13, 15, 16, 18, 20, 30, 31, 32, 49, 50, 51, 52, 70, 71, 80, 81, 99, 252, 253, 254, "
         "255, "
         "256, 257, 258, 259]\nnone: [0, 1]\n";
  }
  auto r = test::runTread("terrain3d train --semantickitti " + kitti() + " --terrain-labels " +
                          shellQuote(labels) + " --out " + shellQuote(dir / "forest.trf"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("street 12950 grass 0 dirt 148 other 5905"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("gives no label id for that class"), std::string::npos) << r.out;
  // A map without an id the labels hold is exit 2 naming the label file and the id; so is a bad map, and a
  // map of another data set with --levels-out (the derived levels read SemanticKITTI's classes).
  {
    std::ofstream f(labels, std::ios::trunc);
    f << "dataset: semantickitti\nstreet: [40, 44, 48, 60]\ngrass: [72]\nnone: [0, 1]\n";
  }
  r = test::runTread("terrain3d train --semantickitti " + kitti() + " --terrain-labels " +
                     shellQuote(labels) + " --out " + shellQuote(dir / "f2.trf"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("000000.label: point"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "f2.trf"));
  {
    std::ofstream f(labels, std::ios::trunc);
    f << "dataset: rellis\nstreet: [1]\n";
  }
  r = test::runTread("terrain3d train --semantickitti " + kitti() + " --terrain-labels " +
                     shellQuote(labels) + " --out " + shellQuote(dir / "f3.trf") + " --levels-out " +
                     shellQuote(dir / "l3.trf"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("dataset 'rellis'"), std::string::npos) << r.err;
  r = test::runTread("terrain3d train --semantickitti " + kitti() + " --terrain-labels " +
                     shellQuote(dir / "absent.yaml") + " --out " + shellQuote(dir / "f4.trf"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("absent.yaml"), std::string::npos) << r.err;
}

TEST(Terrain3dCommand, ABadModelFileIsExitTwoNamingIt) {
  TREAD_REQUIRE_SHARED_DATA("semantickitti-00");
  test::TempDir dir;
  const auto model = dir / "forest.trf";
  // A small forest of two separable classes, saved as `terrain3d train` saves one: the damage is the test,
  // not the training (which TrainClassifyAndEvalOnSemanticKitti runs on the folder).
  std::vector<ForestSample> samples;
  for (int i = 0; i < 40; ++i) {
    const float u = 0.001f * static_cast<float>(i);
    samples.push_back({{0.3f + u, 0.2f, 0.05f, 1e-4f, 0.05f + u}, TerrainClass::Street});
    samples.push_back({{0.6f + u, 0.4f, 0.15f, 4e-3f, 0.3f + u}, TerrainClass::Grass});
  }
  auto forest = TerrainForest::train(samples);
  ASSERT_TRUE(forest) << forest.status().message();
  ASSERT_TRUE(forest->save(model.string()));
  const std::string bytes = test::readBytes(model);
  const auto bad = dir / "bad.trf";
  std::string v9 = bytes;
  v9.replace(v9.find("format_version 1"), 16, "format_version 9");
  for (const auto& [content, why] :
       std::vector<std::pair<std::string, std::string>>{{bytes.substr(0, bytes.size() / 3), "truncated"},
                                                        {v9, "format version 9"},
                                                        {"hello\n", "not a terrain"}}) {
    test::writeBytes(bad, content);
    auto r = test::runTread("terrain3d classify --semantickitti " + kitti() + " --model " + shellQuote(bad) +
                            " --out " + shellQuote(dir / "p.tbt"));
    EXPECT_EQ(r.exit_code, 2) << why;
    EXPECT_NE(r.err.find(bad.string()), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(why), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "p.tbt"));
  }
}

TEST(Terrain3dCommand, TheLevelForestTrainsClassifiesAndScores) {
  TREAD_REQUIRE_SHARED_DATA("semantickitti-00");
  test::TempDir dir;
  const auto model = dir / "forest.trf", levels = dir / "levels.trf", pred = dir / "p.tbt";
  auto r = test::runTread("terrain3d train --semantickitti " + kitti() + " --out " + shellQuote(model) +
                          " --levels-out " + shellQuote(levels) + " --level-samples 20000");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("trained on 20000"), std::string::npos) << r.out;
  r = test::runTread("terrain3d classify --semantickitti " + kitti() + " --model " + shellQuote(model) +
                     " --levels " + shellQuote(levels) + " --out " + shellQuote(pred));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("levels: safe"), std::string::npos) << r.out;
  r = test::runTread("terrain3d score --pred " + shellQuote(pred) + " --semantickitti " + kitti());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::printf("%s", r.out.c_str());
  EXPECT_NE(r.out.find("1 labelled frames"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("kerb band: 3862 points"), std::string::npos) << r.out;
  // In-sample here (the forest saw scan 0): the levels must at least be learnt. The obstacle row reads
  // "obstacle <safe> <risky> <obstacle> (n)".
  const size_t row = r.out.find("\nobstacle ");
  ASSERT_NE(row, std::string::npos);
  std::istringstream fields(r.out.substr(row + 1, r.out.find('\n', row + 1) - row - 1));
  std::string name;
  double safe = -1, risky = -1, obstacle = -1;
  fields >> name >> safe >> risky >> obstacle;
  EXPECT_GT(obstacle, 0.9) << r.out;
  EXPECT_NEAR(safe + risky + obstacle, 1.0, 0.002) << r.out;
  // Another folder whose labelled scan holds other points: exit 2 naming the predictions.
  const fs::path other = dir / "other";
  fs::copy(test::kittiDir(), other, fs::copy_options::recursive);
  const fs::path scan0 = other / "velodyne" / "000000.bin";
  fs::resize_file(scan0, fs::file_size(scan0) - 16);  // one point fewer, and its label
  const fs::path label0 = other / "labels" / "000000.label";
  fs::resize_file(label0, fs::file_size(label0) - 4);
  r = test::runTread("terrain3d score --pred " + shellQuote(pred) + " --semantickitti " + shellQuote(other));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(pred.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("another folder"), std::string::npos) << r.err;
  r = test::runTread("terrain3d train --semantickitti " + kitti() + " --out " + shellQuote(dir / "f2.trf") +
                     " --level-samples 2000");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--levels-out"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "f2.trf"));
  // --levels needs the terrain model; a terrain forest is not a level forest; basic predictions have no
  // level.
  r = test::runTread("terrain3d classify --semantickitti " + kitti() + " --levels " + shellQuote(levels) +
                     " --out " + shellQuote(dir / "q.tbt"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--levels needs --model"), std::string::npos) << r.err;
  r = test::runTread("terrain3d classify --semantickitti " + kitti() + " --model " + shellQuote(model) +
                     " --levels " + shellQuote(model) + " --out " + shellQuote(dir / "q.tbt"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(model.string()), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "q.tbt"));
  ASSERT_EQ(
      test::runTread("terrain3d classify --semantickitti " + kitti() + " --out " + shellQuote(dir / "b.tbt"))
          .exit_code,
      0);
  r = test::runTread("terrain3d score --pred " + shellQuote(dir / "b.tbt") + " --semantickitti " + kitti());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("`level` column"), std::string::npos) << r.err;
}

/// A camera channel for every frame of the shared folder: two classes (ground, obstacle), 0.9 for the
/// labelled class of a labelled frame's point, 0.5 / 0.5 elsewhere: an "oracle camera".
void writeOracleCamera(const fs::path& dir) {
  fs::create_directories(dir);
  for (const auto& bin : test::kittiScans()) {
    auto frame = readKittiScan(bin.string());
    ASSERT_TRUE(frame);
    const fs::path label = test::kittiDir() / "labels" / (bin.stem().string() + ".label");
    if (fs::exists(label)) {
      ASSERT_TRUE(readSemanticKittiLabels(label.string(), *frame));
    }
    std::vector<float> p(2 * frame->points.size(), 0.5f);
    for (size_t i = 0; i < frame->labels.size(); ++i) {
      const int truth = test::obstacleTruth(frame->labels[i]);
      if (truth < 0) continue;
      p[2 * i] = truth ? 0.1f : 0.9f;
      p[2 * i + 1] = truth ? 0.9f : 0.1f;
    }
    test::writeBytes(dir / (bin.stem().string() + ".prob"),
                     std::string(reinterpret_cast<const char*>(p.data()), p.size() * sizeof(float)));
  }
}

TEST(Terrain3dCommand, TheLevelForestTakesTheCameraChannel) {
  TREAD_REQUIRE_SHARED_DATA("semantickitti-00");
  test::TempDir dir;
  writeOracleCamera(dir / "camera");
  if (HasFatalFailure()) return;
  const auto model = dir / "forest.trf", levels = dir / "levels.trf", pred = dir / "p.tbt";
  const std::string camera = " --semantic " + shellQuote(dir / "camera");
  auto r = test::runTread("terrain3d train --semantickitti " + kitti() + " --out " + shellQuote(model) +
                          " --levels-out " + shellQuote(levels) + " --level-samples 10000" + camera);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto forest = TraversabilityForest::load(levels.string());
  ASSERT_TRUE(forest) << forest.status().message();
  EXPECT_EQ(forest->semanticClasses(), 2);
  const std::string classify = "terrain3d classify --semantickitti " + kitti() + " --model " +
                               shellQuote(model) + " --levels " + shellQuote(levels);
  r = test::runTread(classify + camera + " --out " + shellQuote(pred));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = test::runTread("terrain3d score --pred " + shellQuote(pred) + " --semantickitti " + kitti());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The forest uses the channel: with the oracle camera (in-sample) the obstacles are all found; without it,
  // 0.98 of them (the test above).
  const size_t row = r.out.find("\nobstacle ");
  ASSERT_NE(row, std::string::npos) << r.out;
  std::istringstream fields(r.out.substr(row + 1, r.out.find('\n', row + 1) - row - 1));
  std::string name;
  double safe = -1, risky = -1, obstacle = -1;
  fields >> name >> safe >> risky >> obstacle;
  EXPECT_GT(obstacle, 0.995) << r.out;
  // A forest with the channel needs it; a file of another class count, a value that is no probability and a
  // missing frame are exit 2 naming the file, and nothing is written.
  r = test::runTread(classify + " --out " + shellQuote(dir / "q.tbt"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--semantic"), std::string::npos) << r.err;
  const fs::path first = dir / "camera" / "000000.prob";
  const std::string good = test::readBytes(first);
  const auto expectRefused = [&](const std::string& content, const std::string& why) {
    test::writeBytes(first, content);
    auto bad = test::runTread(classify + camera + " --out " + shellQuote(dir / "q.tbt"));
    EXPECT_EQ(bad.exit_code, 2) << why;
    EXPECT_NE(bad.err.find(first.string()), std::string::npos) << bad.err;
    EXPECT_NE(bad.err.find(why), std::string::npos) << bad.err;
    EXPECT_FALSE(fs::exists(dir / "q.tbt"));
  };
  expectRefused(good + good.substr(0, good.size() / 2), "3 semantic classes per point, expected 2");
  std::string big = good;
  const float three = 3.0f;
  std::memcpy(big.data() + 8 * 10, &three, 4);
  expectRefused(big, "point 10: probability");
  expectRefused(good.substr(0, 6), "not a whole number of float32");
  expectRefused(good.substr(0, 8 * 1000), "probabilities for");
  fs::remove(first);
  r = test::runTread(classify + camera + " --out " + shellQuote(dir / "q.tbt"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("000000.prob"), std::string::npos) << r.err;
}

TEST(Terrain3dCommand, InputsAndOutputsAreCheckedFirst) {
  test::TempDir dir;
  // An output that is a folder, a missing dataset, a model that is a folder.
  auto r = test::runTread("terrain3d classify --semantickitti " + shellQuote(dir.path()) + " --out " +
                          shellQuote(dir.path()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  r = test::runTread("terrain3d train --semantickitti " + shellQuote(dir / "absent") + " --out " +
                     shellQuote(dir / "m.trf"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find((dir / "absent").string()), std::string::npos) << r.err;
  r = test::runTread("terrain3d classify --semantickitti " + shellQuote(dir.path()) + " --model " +
                     shellQuote(dir.path()) + " --out " + shellQuote(dir / "p.tbt"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--model"), std::string::npos) << r.err;
  // A folder without scans.
  r = test::runTread("terrain3d classify --semantickitti " + shellQuote(dir.path()) + " --out " +
                     shellQuote(dir / "p.tbt"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "p.tbt"));
}

}  // namespace
}  // namespace tread
