// `tread classify` end to end on a small simulated bag, and its bad-input paths.
#include <algorithm>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "TestData.hpp"
#include "tread/io/PredictionsFile.hpp"
#include "tread/sim/Scene.hpp"
#include "tread/sim/Simulator.hpp"

namespace tread {
namespace {

// A static URG-04LX in front of a 4 cm box for `seconds`.
void writeBoxBag(const std::string& bag, double seconds) {
  Scene scene = flatFloorScene("urg04lx", 0.6, 1.2217305, seconds, 11);
  scene.robot.wheel_radius = 0.075;
  scene.robot.max_step_up = 0.01;
  scene.robot.max_step_down = 0.01;
  SceneObstacle box;
  box.type = "box";
  box.x = 0.42;
  box.length = 0.3;
  box.width = 0.1;
  box.height = 0.04;
  box.material = "floor";
  scene.obstacles.push_back(box);
  ASSERT_TRUE(writeSimulation(scene, 1, bag, BagStorage::Sqlite3).isOk());
}

class ClassifyCli : public ::testing::Test {
 protected:
  test::TempDir tmp;
  const std::string robot = test::shellQuote(test::sourceDir() / "data/robots/tetra_ds.yaml");
  const std::string sensor = test::shellQuote(test::sourceDir() / "data/sensors/urg04lx.yaml");
};

TEST_F(ClassifyCli, BagToPredictionsKeyedByStamp) {
  const auto bag = tmp / "bag";
  writeBoxBag(bag.string(), 0.5);
  const auto out = tmp / "pred.tbt";
  auto r = test::runTread("classify --method baseline --bag " + test::shellQuote(bag) + " --robot " + robot +
                          " --sensor " + sensor + " --out " + test::shellQuote(out) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"scans\":5"), std::string::npos) << r.out;
  auto p = readPredictions(out.string());
  ASSERT_TRUE(p) << p.status().message();
  EXPECT_EQ(p->meta.at("method"), "baseline");
  EXPECT_EQ(p->beam_count, 682);
  ASSERT_EQ(p->scans.size(), 5u);
  int obstacles = 0;
  for (uint8_t l : p->scans[2].label) obstacles += l == 1;
  EXPECT_GT(obstacles, 10) << "the box is seen";
  // The shipped configuration file holds exactly the built-in defaults.
  const auto out2 = tmp / "pred2.tbt";
  r = test::runTread("classify --method baseline --bag " + test::shellQuote(bag) + " --robot " + robot +
                     " --sensor " + sensor + " --config " +
                     test::shellQuote(test::sourceDir() / "baseline/config/baseline.yaml") + " --out " +
                     test::shellQuote(out2));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto p2 = readPredictions(out2.string());
  ASSERT_TRUE(p2);
  for (size_t k = 0; k < p->scans.size(); ++k) EXPECT_EQ(p->scans[k].label, p2->scans[k].label) << k;
}

TEST_F(ClassifyCli, UnknownMethodIsBadInput) {
  auto r = test::runTread("classify --method svm --bag x --robot " + robot + " --sensor " + sensor +
                          " --out " + test::shellQuote(tmp / "p.tbt"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown method 'svm'"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(tmp / "p.tbt"));
}

TEST_F(ClassifyCli, BadInputsExitTwoWithOneLine) {
  // Missing bag.
  auto r =
      test::runTread("classify --method baseline --bag " + test::shellQuote(tmp / "nobag") + " --robot " +
                     robot + " --sensor " + sensor + " --out " + test::shellQuote(tmp / "p.tbt"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("nobag"), std::string::npos) << r.err;
  // Two inputs.
  r = test::runTread("classify --method baseline --bag a --casia b --robot " + robot + " --out " +
                     test::shellQuote(tmp / "p.tbt"));
  EXPECT_EQ(r.exit_code, 2);
  // A configuration with an unknown key names the file and the key.
  const auto cfg = tmp / "cfg.yaml";
  std::ofstream(cfg) << "k: 2\nkk: 3\n";
  r = test::runTread("classify --method baseline --bag a --robot " + robot + " --sensor " + sensor +
                     " --config " + test::shellQuote(cfg) + " --out " + test::shellQuote(tmp / "p.tbt"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cfg.yaml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("kk"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  // Negative k.
  r = test::runTread("classify --method baseline --bag a --robot " + robot + " --sensor " + sensor +
                     " --k -1 --out " + test::shellQuote(tmp / "p.tbt"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(tmp / "p.tbt"));
  // Options that would be ignored or looked up as a path: refused, each on one line naming the option (the
  // grid rate by the session that would publish at it, so on a real bag).
  writeBoxBag((tmp / "bag").string(), 0.3);
  const std::string base = "classify --method baseline --bag a --robot " + robot + " --sensor " + sensor +
                           " --out " + test::shellQuote(tmp / "p.tbt");
  const std::string store = test::shellQuote(tmp / "store");
  for (const auto& [args, why] : std::vector<std::pair<std::string, std::string>>{
           {base + " --grid-rate 2", "--grid-rate and --grid-rate-only apply to --map-out only"},
           {base + " --grid-rate-only", "--grid-rate and --grid-rate-only apply to --map-out only"},
           {"classify --method baseline --bag " + test::shellQuote(tmp / "bag") + " --robot " + robot +
                " --sensor " + sensor + " --out " + test::shellQuote(tmp / "p.tbt") + " --map-out " +
                test::shellQuote(tmp / "m") + " --grid-rate nan",
            "--grid-rate nan: grid rate: must lie in (0, 100] Hz"},
           {"classify --method svdd --bag a --robot " + robot + " --store " + store +
                " --terrain ../pvc --out " + test::shellQuote(tmp / "p.tbt"),
            "--terrain: terrain key '../pvc' cannot name a boundary folder"}}) {
    r = test::runTread(args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_NE(r.err.find(why), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(tmp / "p.tbt"));
  EXPECT_FALSE(std::filesystem::exists(tmp / "m"));
}

TEST_F(ClassifyCli, CasiaFramesAsScanLines) {
  TREAD_REQUIRE_SHARED_DATA("casia-curb-vlp16");
  const auto out = tmp / "casia.tbt";
  auto r = test::runTread("classify --method baseline --casia " +
                          test::shellQuote(test::sharedDataDir() / "casia-curb-vlp16") + " --robot " +
                          test::shellQuote(test::sourceDir() / "data/robots/isr_m1.yaml") + " --sensor " +
                          test::shellQuote(test::sourceDir() / "baseline/config/casia-vlp16.yaml") +
                          " --out " + test::shellQuote(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto p = readPredictions(out.string());
  ASSERT_TRUE(p);
  EXPECT_EQ(p->scans.size(), 73u * 7u) << "73 frames, rings 0-6";
  EXPECT_EQ(p->beam_count, 3600);
}

TEST_F(ClassifyCli, KittiScansTakeADescriptionOfTheFoldersTable) {
  TREAD_REQUIRE_SHARED_DATA("semantickitti-00");
  const auto kitti = test::shellQuote(test::sharedDataDir() / "semantickitti-00");
  const auto robot = test::shellQuote(test::sourceDir() / "data/robots/kitti_car.yaml");
  const auto out = tmp / "kitti.tbt";
  auto r =
      test::runTread("classify --method baseline --semantickitti " + kitti + " --robot " + robot +
                     " --sensor " + test::shellQuote(test::sourceDir() / "data/sensors/kitti_hdl64e.yaml") +
                     " --out " + test::shellQuote(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto p = readPredictions(out.string());
  ASSERT_TRUE(p);
  EXPECT_EQ(p->beam_count, 2083);
  EXPECT_EQ(p->scans.size() % 64, 0u) << "64 rings per scan";
  // A description of another sensor's table: one line naming the folder and both tables, nothing written.
  const auto refused = tmp / "refused.tbt";
  r = test::runTread("classify --method baseline --semantickitti " + kitti + " --robot " + robot +
                     " --sensor " + test::shellQuote(test::sourceDir() / "data/sensors/lms111.yaml") +
                     " --out " + test::shellQuote(refused));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("semantickitti-00: a semantickitti folder is binned onto 2083 bins"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("describes 541 bins of 0.5 deg"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(refused));
}

}  // namespace
}  // namespace tread
