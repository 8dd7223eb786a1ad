// `tread eval` on the command line: side by side, JSON, ROC, mismatches and bad input.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "EvalFixtures.hpp"
#include "TestData.hpp"
#include "tread/io/BeamTableFile.hpp"

namespace tread {
namespace {

// Writes smallTruth(scans) as a simulator truth folder.
void writeTruthFolder(const std::filesystem::path& dir, int scans) {
  std::filesystem::create_directories(dir / "truth");
  const TruthSet t = test::smallTruth(scans);
  BeamTable table;
  table.header.kind = "truth";
  table.header.beam_count = 4;
  table.header.columns = {{"class", BeamColumnType::U8},
                          {"obstacle_type", BeamColumnType::U8},
                          {"material", BeamColumnType::U8},
                          {"height", BeamColumnType::F32},
                          {"obstacle_height", BeamColumnType::F32}};
  for (const auto& s : t.scans) {
    BeamTableRecord r;
    r.stamp_ns = s.stamp_ns;
    r.columns = {std::vector<float>(s.cls.begin(), s.cls.end()),
                 std::vector<float>(s.type.begin(), s.type.end()),
                 {0, 1, 1, 0},
                 s.height,
                 s.height};
    table.records.push_back(r);
  }
  ASSERT_TRUE(writeBeamTable((dir / "truth/labels.tbt").string(), table).isOk());
  std::ofstream(dir / "truth/classes.yaml")
      << "obstacle_types: [none, box, stairs_down]\nmaterials: [pvc, cardboard]\n";
}

class EvalCli : public ::testing::Test {
 protected:
  void SetUp() override {
    writeTruthFolder(tmp / "bag", 3);
    ASSERT_TRUE(writePredictions((tmp / "a.tbt").string(),
                                 test::smallPredictions(3, {0, 1, 0, 2}, {1, -1, 0.5f, NAN}, "baseline"))
                    .isOk());
    ASSERT_TRUE(writePredictions((tmp / "b.tbt").string(),
                                 test::smallPredictions(3, {0, 1, 1, 2}, {1, -1, -1, NAN}, "svdd"))
                    .isOk());
  }
  test::TempDir tmp;
};

TEST_F(EvalCli, SideBySideWithJsonAndRoc) {
  auto r = test::runTread("eval --pred " + test::shellQuote(tmp / "a.tbt") + " --pred " +
                          test::shellQuote(tmp / "b.tbt") + " --truth " + test::shellQuote(tmp / "bag") +
                          " --json-out " + test::shellQuote(tmp / "e.json") + " --roc " +
                          test::shellQuote(tmp / "roc.png"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto spec = r.out.substr(r.out.find("specificity TN/(TN+FP)"));
  const auto line = spec.substr(0, spec.find('\n'));
  EXPECT_NE(line.find("0.5000 (3/6)"), std::string::npos) << line;
  EXPECT_NE(line.find("1.0000 (6/6)"), std::string::npos) << line;
  EXPECT_NE(r.out.find("stairs_down"), std::string::npos);
  EXPECT_NE(r.out.find("cardboard"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(tmp / "e.json"));
  EXPECT_GT(std::filesystem::file_size(tmp / "roc.png"), 1000u);
}

TEST_F(EvalCli, MismatchedScanCountNamesBothFiles) {
  writeTruthFolder(tmp / "other", 2);
  auto r = test::runTread("eval --pred " + test::shellQuote(tmp / "a.tbt") + " --truth " +
                          test::shellQuote(tmp / "other"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("a.tbt"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("other"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("scan count"), std::string::npos) << r.err;
}

TEST_F(EvalCli, PredictionsOfAnotherBagAreRefusedThoughTheirStampsLineUp) {
  // Every simulation starts at the same epoch, so another drive's scans have the same stamps: the
  // predictions' input names the bag they came from.
  writeTruthFolder(tmp / "other", 3);
  Predictions p = test::smallPredictions(3, {0, 1, 0, 2}, {1, -1, 0.5f, NAN}, "baseline");
  p.meta["input"] = (tmp / "other").string();
  ASSERT_TRUE(writePredictions((tmp / "o.tbt").string(), p).isOk());
  auto r = test::runTread("eval --pred " + test::shellQuote(tmp / "o.tbt") + " --truth " +
                          test::shellQuote(tmp / "bag"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("o.tbt: predictions of " + (tmp / "other").string() + ", not of the truth's bag " +
                       (tmp / "bag").string()),
            std::string::npos)
      << r.err;
  // Of the truth's own bag, named as the bag or as its truth folder: scored.
  for (const char* truth : {"bag", "bag/truth", "bag/truth/"}) {
    p.meta["input"] = (tmp / "bag").string();
    ASSERT_TRUE(writePredictions((tmp / "o.tbt").string(), p).isOk());
    r = test::runTread("eval --pred " + test::shellQuote(tmp / "o.tbt") + " --truth " +
                       test::shellQuote(tmp.path().string() + "/" + truth));
    EXPECT_EQ(r.exit_code, 0) << truth << ": " << r.err;
  }
  // ... and as a path relative to where eval runs: the truth folder itself, ".".
  r = test::runCommand("cd " + test::shellQuote(tmp / "bag" / "truth") + " && " +
                       test::shellQuote(test::treadExecutable()) + " eval --pred " +
                       test::shellQuote(tmp / "o.tbt") + " --truth .");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST_F(EvalCli, BadInputs) {
  auto r = test::runTread("eval --pred " + test::shellQuote(tmp / "missing.tbt") + " --truth " +
                          test::shellQuote(tmp / "bag"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing.tbt"), std::string::npos);
  r = test::runTread("eval --pred " + test::shellQuote(tmp / "a.tbt") + " --truth " +
                     test::shellQuote(tmp.path()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--label-map"), std::string::npos) << r.err;
  // Predictions without scores: no ROC to draw.
  ASSERT_TRUE(writePredictions((tmp / "c.tbt").string(),
                               test::smallPredictions(3, {0, 1, 1, 2}, {NAN, NAN, NAN, NAN}, "x"))
                  .isOk());
  r = test::runTread("eval --pred " + test::shellQuote(tmp / "c.tbt") + " --truth " +
                     test::shellQuote(tmp / "bag") + " --roc " + test::shellQuote(tmp / "r.png"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(tmp / "r.png"));
  // A corrupt predictions file.
  std::ofstream(tmp / "bad.tbt") << "garbage";
  r = test::runTread("eval --pred " + test::shellQuote(tmp / "bad.tbt") + " --truth " +
                     test::shellQuote(tmp / "bag"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.tbt"), std::string::npos);
}

TEST_F(EvalCli, CasiaTruthWithLabelMap) {
  TREAD_REQUIRE_SHARED_DATA("casia-curb-vlp16");
  const auto casia = test::sharedDataDir() / "casia-curb-vlp16";
  // Predictions of the wrong beam count against the CASIA truth: exit 2 naming both.
  auto r = test::runTread("eval --pred " + test::shellQuote(tmp / "a.tbt") + " --truth " +
                          test::shellQuote(casia) + " --label-map " +
                          test::shellQuote(test::sourceDir() / "data/label_maps/casia.yaml"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("beam count"), std::string::npos) << r.err;
  // A label map that forgets the curb class is an error, not a silent skip.
  std::ofstream(tmp / "map.yaml") << "dataset: casia\ntraversable: [0]\nignored: [-1, 2]\n";
  r = test::runTread("eval --pred " + test::shellQuote(tmp / "a.tbt") + " --truth " +
                     test::shellQuote(casia) + " --label-map " + test::shellQuote(tmp / "map.yaml"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("class 1"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace tread
