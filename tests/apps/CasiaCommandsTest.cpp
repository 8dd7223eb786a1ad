// The runtime issue's four CASIA commands, as it writes them (doc/svdd.md, "Development figures on CASIA"):
// collect from the unlabelled frames, train, classify WITHOUT --terrain (the store's one boundary of the car
// decides), eval with every labelled point scored. They will be run on labelled frames nobody here has; a
// faulty frame inside such a folder must not stop them.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "TestData.hpp"
#include "tread/io/PredictionsFile.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;
using test::q;

double figure(const std::string& out, const std::string& row) {
  std::smatch m;
  const std::regex re(row + R"( +([0-9.]+) )");
  return std::regex_search(out, m, re) ? std::stod(m[1]) : -1.0;
}

TEST(CasiaCommands, TheIssuesFourCommandsRunAsWritten) {
  TREAD_REQUIRE_SHARED_DATA("casia-curb-vlp16");
  test::TempDir dir;
  const fs::path casia = test::sharedDataDir() / "casia-curb-vlp16";
  const std::string robot = q(test::sourceDir() / "data/robots/casia_vehicle.yaml");
  auto r = test::runTread("collect --casia " + q(casia) + " --corridor " +
                          q(test::sourceDir() / "data/casia/corridor.yaml") + " --robot " + robot +
                          " --terrain road --out " + q(dir / "samples.smp"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = test::runTread("train --samples " + q(dir / "samples.smp") + " --robot " + robot +
                     " --terrain road --store " + q(dir / "store"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = test::runTread("classify --method svdd --casia " + q(casia) + " --robot " + robot + " --store " +
                     q(dir / "store") + " --out " + q(dir / "pred.tbt"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("'road', which decides every beam"), std::string::npos) << r.err;
  r = test::runTread("eval --pred " + q(dir / "pred.tbt") + " --truth " + q(casia) + " --label-map " +
                     q(test::sourceDir() / "data/label_maps/casia.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Every labelled point of the README (2,336 road, 381 kerb) is scored; the development figures are recall
  // 0.958, specificity 0.898, AUC 0.971 (doc/svdd.md: 0.953-0.958 / 0.895-0.906 / 0.966-0.971 over six
  // training draws, scripts/eval-casia), so the floors below leave room for another draw's data.
  EXPECT_NE(r.out.find("/2336)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("/381)"), std::string::npos) << r.out;
  EXPECT_GT(figure(r.out, R"(recall TP/\(TP\+FN\+lost\))"), 0.95) << r.out;
  EXPECT_GE(figure(r.out, R"(specificity TN/\(TN\+FP\+lost\))"), 0.88)
      << "the goal's kerb specificity: " << r.out;
  EXPECT_GT(figure(r.out, R"(AUC \(beams with a score\))"), 0.965) << r.out;
  // A store of two terrains of the car leaves the choice to the user, naming both.
  const fs::path road = dir / "store" / "casia-vehicle" / "casia-vlp16" / "road";
  ASSERT_TRUE(fs::is_directory(road));
  fs::copy(road, road.parent_path() / "cobbles",
           fs::copy_options::recursive | fs::copy_options::copy_symlinks);
  r = test::runTread("classify --method svdd --casia " + q(casia) + " --robot " + robot + " --store " +
                     q(dir / "store") + " --out " + q(dir / "pred2.tbt"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("(cobbles, road)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "pred2.tbt"));
}

/// The labelled points of a CASIA label file that the label map scores (0 road, 1 kerb) among every
/// `stride`-th point.
int scoredEvery(const fs::path& label_file, size_t stride) {
  std::ifstream in(label_file, std::ios::binary);
  const std::string labels((std::istreambuf_iterator<char>(in)), {});
  int n = 0;
  for (size_t i = 0; i < labels.size(); i += stride) n += labels[i] == 0 || labels[i] == 1;
  return n;
}

// Faulty frames inside a good folder: a frame file of 0 bytes and a frame whose ring field is garbage for
// some points are counted in one warning each; the run goes on, and eval scores the faulty labelled points
// as lost.
TEST(CasiaCommands, FaultyFramesInsideAGoodFolderAreWarnedOfAndScoredNotFatal) {
  TREAD_REQUIRE_SHARED_DATA("casia-curb-vlp16");
  test::TempDir dir;
  const fs::path casia = test::sharedDataDir() / "casia-curb-vlp16";
  const fs::path folder = dir / "casia";
  fs::create_directories(folder / "frames");
  fs::create_directories(folder / "labels");
  const std::string stem = "1526096352654186";  // a labelled frame of the shared folder
  std::ifstream in(casia / "frames" / (stem + ".bin"), std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  constexpr size_t kStride = 50;
  // A label on ring 7 or above, which is no scan line (the README says those rings carry none): counted.
  std::string labels = test::readBytes(casia / "labels" / (stem + ".label"));
  for (size_t i = 1; 20 * i + 20 <= bytes.size(); ++i) {
    float ring = 0.0f;
    std::memcpy(&ring, bytes.data() + 20 * i + 16, sizeof ring);
    if (ring >= 6.5f && i % kStride != 0 && labels[i] == -1) {
      labels[i] = 0;
      break;
    }
  }
  test::writeBytes(folder / "labels" / (stem + ".label"), labels);
  const float nan = NAN;
  size_t faulty = 0;
  for (size_t i = 0; 20 * i + 20 <= bytes.size(); i += kStride, ++faulty)
    std::memcpy(bytes.data() + 20 * i + 16, &nan, sizeof nan);  // the ring field of every 50th point
  std::ofstream(folder / "frames" / (stem + ".bin"), std::ios::binary) << bytes;
  std::ofstream(folder / "frames" / "1526096352754000.bin") << "";  // unlabelled, stopped short
  const std::string robot = q(test::sourceDir() / "data/robots/casia_vehicle.yaml");
  auto r = test::runTread("classify --method baseline --casia " + q(folder) + " --robot " + robot +
                          " --sensor " + q(test::sourceDir() / "baseline/config/casia-vlp16.yaml") +
                          " --out " + q(dir / "pred.tbt"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find(std::to_string(faulty) + " points in 1 of 2 frames have a ring field"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("1 of 2 frames put no point on the scan lines"), std::string::npos) << r.err;
  // --json carries the same counts.
  r = test::runTread("classify --method baseline --casia " + q(folder) + " --robot " + robot + " --sensor " +
                     q(test::sourceDir() / "baseline/config/casia-vlp16.yaml") + " --out " +
                     q(dir / "pred-j.tbt") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"dataset_faults\":{\"frames_without_points\":1,\"points_without_ring\":" +
                       std::to_string(faulty)),
            std::string::npos)
      << r.out;
  const auto lostPoints = [&](const fs::path& pred, const fs::path& truth, std::string& out) {
    const test::RunResult e =
        test::runTread("eval --pred " + q(pred) + " --truth " + q(truth) + " --label-map " +
                       q(test::sourceDir() / "data/label_maps/casia.yaml"));
    EXPECT_EQ(e.exit_code, 0) << e.err;
    out = e.out;
    std::smatch m;
    if (!std::regex_search(
            e.out, m, std::regex(R"(labelled points lost \(errors\) +([0-9]+) trav\. / ([0-9]+) obst\.)")))
      return -1;
    return std::stoi(m[1]) + std::stoi(m[2]);
  };
  std::string out;
  const int lost = lostPoints(dir / "pred.tbt", folder, out);
  EXPECT_NE(out.find("labelled points on rings that are no scan line (not scored)  1 "), std::string::npos)
      << out;
  // The same frame unharmed loses a few points to binning: the faulty ones come on top, nearly all of them
  // (a faulty point that shared a bin was lost before, and its bin may now carry a neighbour).
  const fs::path clean = dir / "clean";
  fs::create_directories(clean / "frames");
  fs::create_directories(clean / "labels");
  fs::copy_file(casia / "frames" / (stem + ".bin"), clean / "frames" / (stem + ".bin"));
  fs::copy_file(casia / "labels" / (stem + ".label"), clean / "labels" / (stem + ".label"));
  // Classified from the temporary folder by relative paths: the predictions name their input absolutely, so
  // that eval run from anywhere else compares the truth with the folder classified.
  const test::RunResult relative =
      test::runCommand("cd " + q(dir.path()) + " && " + q(test::treadExecutable()) +
                       " classify --method baseline --casia clean --robot " + robot + " --sensor " +
                       q(test::sourceDir() / "baseline/config/casia-vlp16.yaml") + " --out clean.tbt");
  ASSERT_EQ(relative.exit_code, 0) << relative.err;
  auto clean_pred = readPredictions((dir / "clean.tbt").string());
  ASSERT_TRUE(clean_pred) << clean_pred.status().message();
  const fs::path input = clean_pred->meta["input"];
  EXPECT_TRUE(input.is_absolute()) << input;
  EXPECT_TRUE(fs::equivalent(input, clean)) << input;
  const int lost_clean = lostPoints(dir / "clean.tbt", clean, out);
  ASSERT_GE(lost_clean, 0) << out;
  const int faulty_labelled = scoredEvery(folder / "labels" / (stem + ".label"), kStride);
  ASSERT_GT(faulty_labelled, 10);
  EXPECT_GE(lost - lost_clean, faulty_labelled * 8 / 10)
      << lost << " lost against " << lost_clean << ": every labelled point with a faulty ring is an error";
}

}  // namespace
}  // namespace tread
