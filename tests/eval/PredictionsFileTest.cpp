#include "tread/io/PredictionsFile.hpp"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "EvalFixtures.hpp"
#include "TestData.hpp"
#include "tread/io/BeamTableFile.hpp"

namespace tread {
namespace {

TEST(PredictionsFile, RoundTripKeyedByStamp) {
  test::TempDir tmp;
  const auto path = (tmp / "p.tbt").string();
  Predictions p = test::smallPredictions(3, {0, 1, 2, 0}, {0.5f, -0.25f, NAN, 2.0f}, "baseline");
  p.meta["k"] = "2";
  ASSERT_TRUE(writePredictions(path, p).isOk());
  auto r = readPredictions(path);
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_EQ(r->beam_count, 4);
  EXPECT_EQ(r->meta.at("method"), "baseline");
  ASSERT_EQ(r->scans.size(), 3u);
  EXPECT_EQ(r->find(1200), 2);
  EXPECT_EQ(r->find(1201), -1);
  EXPECT_EQ(r->scans[1].label, (std::vector<uint8_t>{0, 1, 2, 0}));
  EXPECT_FLOAT_EQ(r->scans[1].score[1], -0.25f);
  EXPECT_TRUE(std::isnan(r->scans[1].score[2]));
}

TEST(PredictionsFile, RejectsBadShapesAndLeavesNothing) {
  test::TempDir tmp;
  const auto path = (tmp / "p.tbt").string();
  Predictions p = test::smallPredictions(2, {0, 1, 2, 0}, {0, 0, 0, 0}, "b");
  p.scans[1].label.pop_back();
  EXPECT_EQ(writePredictions(path, p).code(), StatusCode::BadInput);
  EXPECT_FALSE(std::filesystem::exists(path));
  p = test::smallPredictions(2, {0, 1, 3, 0}, {0, 0, 0, 0}, "b");
  EXPECT_NE(writePredictions(path, p).message().find("beam 2"), std::string::npos);
  p = test::smallPredictions(2, {0, 1, 2, 0}, {0, 0, 0, 0}, "b");
  p.scans[1].stamp_ns = p.scans[0].stamp_ns;
  EXPECT_NE(writePredictions(path, p).message().find("duplicate"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(PredictionsFile, ReadRejectsOtherTables) {
  test::TempDir tmp;
  const auto path = (tmp / "t.tbt").string();
  BeamTable t;
  t.header.kind = "truth";
  t.header.beam_count = 2;
  t.header.columns = {{"class", BeamColumnType::U8}};
  ASSERT_TRUE(writeBeamTable(path, t).isOk());
  auto r = readPredictions(path);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::BadInput);
  EXPECT_NE(r.status().message().find("t.tbt"), std::string::npos);
  t.header.kind = "predictions";
  t.header.columns = {{"label", BeamColumnType::U8}};
  ASSERT_TRUE(writeBeamTable(path, t).isOk());
  EXPECT_NE(readPredictions(path).status().message().find("score"), std::string::npos);
}

}  // namespace
}  // namespace tread
