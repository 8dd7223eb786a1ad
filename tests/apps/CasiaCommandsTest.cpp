// The runtime issue's four CASIA commands, as it writes them (doc/svdd.md, "Development figures on CASIA"):
// collect from the unlabelled frames, train, classify WITHOUT --terrain (the store's one boundary of the car
// decides), eval with every labelled point scored. They will be run on labelled frames nobody here has.
#include <filesystem>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "TestData.hpp"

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
  // 0.945, specificity 0.892, AUC 0.975 (doc/svdd.md; a 2,000-sample subsample gives 0.74 and 0.937).
  EXPECT_NE(r.out.find("/2336)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("/381)"), std::string::npos) << r.out;
  EXPECT_GT(figure(r.out, R"(recall TP/\(TP\+FN\+lost\))"), 0.92) << r.out;
  EXPECT_GT(figure(r.out, R"(specificity TN/\(TN\+FP\+lost\))"), 0.85) << r.out;
  EXPECT_GT(figure(r.out, R"(AUC \(beams with a score\))"), 0.96) << r.out;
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

}  // namespace
}  // namespace tread
