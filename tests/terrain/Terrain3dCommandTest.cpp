// `tread terrain3d train | classify` (apps/src/cmd_terrain3d.cpp) and `tread eval` on its per-point
// predictions: the round trip on the shared SemanticKITTI folder, the model file checks (exit 2 naming the
// file) and the output checks.
#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>

#include "TerrainTestData.hpp"
#include "TestData.hpp"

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
  EXPECT_NE(r.out.find("unlabelled scans (not scored) 10"), std::string::npos) << r.out;
  std::printf("%s", r.out.substr(0, r.out.find("specificity by obstacle type")).c_str());
  // Per-point predictions need a label map.
  r = test::runTread("eval --pred " + shellQuote(basic) + " --truth " + kitti());
  EXPECT_EQ(r.exit_code, 2);
}

TEST(Terrain3dCommand, ABadModelFileIsExitTwoNamingIt) {
  TREAD_REQUIRE_SHARED_DATA("semantickitti-00");
  test::TempDir dir;
  const auto model = dir / "forest.trf";
  ASSERT_EQ(
      test::runTread("terrain3d train --semantickitti " + kitti() + " --out " + shellQuote(model)).exit_code,
      0);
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
  // --levels needs the terrain model; a terrain forest is not a level forest; basic predictions have no level.
  r = test::runTread("terrain3d classify --semantickitti " + kitti() + " --levels " + shellQuote(levels) +
                     " --out " + shellQuote(dir / "q.tbt"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--levels needs --model"), std::string::npos) << r.err;
  r = test::runTread("terrain3d classify --semantickitti " + kitti() + " --model " + shellQuote(model) +
                     " --levels " + shellQuote(model) + " --out " + shellQuote(dir / "q.tbt"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(model.string()), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "q.tbt"));
  ASSERT_EQ(test::runTread("terrain3d classify --semantickitti " + kitti() + " --out " + shellQuote(dir / "b.tbt"))
                .exit_code,
            0);
  r = test::runTread("terrain3d score --pred " + shellQuote(dir / "b.tbt") + " --semantickitti " + kitti());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("`level` column"), std::string::npos) << r.err;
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
