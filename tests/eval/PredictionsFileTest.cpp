#include "tread/io/PredictionsFile.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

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

TEST(PredictionsFile, SigmaHColumnIsOptionalAndRoundTrips) {
  test::TempDir tmp;
  const auto path = (tmp / "p.tbt").string();
  Predictions p = test::smallPredictions(2, {0, 1, 2, 0}, {0.5f, -0.25f, NAN, 2.0f}, "svdd");
  ASSERT_TRUE(writePredictions(path, p).isOk());
  auto without = readPredictions(path);
  ASSERT_TRUE(without);
  EXPECT_FALSE(without->has_sigma_h);
  EXPECT_TRUE(without->scans[0].sigma_h.empty());
  p.has_sigma_h = true;
  for (auto& s : p.scans) s.sigma_h = {0.01f, 0.002f, NAN, 0.0094f};
  ASSERT_TRUE(writePredictions(path, p).isOk());
  auto with = readPredictions(path);
  ASSERT_TRUE(with) << with.status().message();
  EXPECT_TRUE(with->has_sigma_h);
  EXPECT_FLOAT_EQ(with->scans[1].sigma_h[1], 0.002f);
  EXPECT_TRUE(std::isnan(with->scans[1].sigma_h[2]));
  p.scans[1].sigma_h.pop_back();
  const Status bad = writePredictions((tmp / "q.tbt").string(), p);
  EXPECT_EQ(bad.code(), StatusCode::BadInput);
  EXPECT_NE(bad.message().find("sigma_h"), std::string::npos) << bad.message();
  EXPECT_FALSE(std::filesystem::exists(tmp / "q.tbt"));
  // A negative or infinite sigma_h (a damaged file) would drop its beams from the sigma_h bins unseen.
  for (const float sigma : {-0.001f, INFINITY}) {
    p.scans[1].sigma_h = {0.01f, sigma, NAN, 0.0094f};
    ASSERT_TRUE(writePredictions(path, p).isOk());
    auto damaged = readPredictions(path);
    ASSERT_FALSE(damaged) << sigma;
    EXPECT_NE(damaged.status().message().find(path + ": scan 1 beam 1: sigma_h"), std::string::npos)
        << damaged.status().message();
  }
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

TEST(PredictionsFile, TheStreamingWriterAppearsOnlyOnCloseWithTheSameBytes) {
  // tread classify writes scan by scan: the file is the predictions beam table of the same scans (written
  // here by the generic beam-table writer), it is not at its path before close(), and a writer dropped
  // without close() (a failed run) leaves nothing.
  test::TempDir tmp;
  Predictions p = test::smallPredictions(3, {0, 1, 2, 0}, {0.5f, -0.25f, NAN, 2.0f}, "svdd");
  p.has_sigma_h = p.has_level = true;
  for (auto& sc : p.scans) {
    sc.sigma_h = {0.01f, 0.002f, NAN, 0.0094f};
    sc.level = {0, 1, 3, 2};
  }
  // The expected file is the plain beam table of doc/eval.md, written by the generic writer, not by the code
  // under test.
  BeamTable table;
  table.header.kind = "predictions";
  table.header.beam_count = 4;
  table.header.columns = {{"label", BeamColumnType::U8},
                          {"score", BeamColumnType::F32},
                          {"sigma_h", BeamColumnType::F32},
                          {"level", BeamColumnType::U8}};
  table.header.meta = p.meta;
  for (const auto& sc : p.scans) {
    BeamTableRecord r;
    r.stamp_ns = sc.stamp_ns;
    r.columns = {std::vector<float>(sc.label.begin(), sc.label.end()), sc.score, sc.sigma_h,
                 std::vector<float>(sc.level.begin(), sc.level.end())};
    table.records.push_back(r);
  }
  const auto whole = (tmp / "whole.tbt").string(), streamed = (tmp / "streamed.tbt").string();
  ASSERT_TRUE(writeBeamTable(whole, table).isOk());
  {
    auto w = PredictionsFileWriter::create(streamed, 4, p.meta, true, true);
    ASSERT_TRUE(w) << w.status().message();
    for (const auto& sc : p.scans) ASSERT_TRUE(w->append(sc).isOk());
    EXPECT_EQ(w->scans(), 3);
    EXPECT_FALSE(std::filesystem::exists(streamed));
    ASSERT_TRUE(w->close().isOk());
  }
  std::ifstream a(whole, std::ios::binary), b(streamed, std::ios::binary);
  const std::string ta((std::istreambuf_iterator<char>(a)), {}), tb((std::istreambuf_iterator<char>(b)), {});
  EXPECT_EQ(ta, tb);
  const auto dropped = (tmp / "dropped.tbt").string();
  {
    auto w = PredictionsFileWriter::create(dropped, 4, p.meta, true, true);
    ASSERT_TRUE(w);
    ASSERT_TRUE(w->append(p.scans[0]).isOk());
    const Status again = w->append(p.scans[0]);
    EXPECT_EQ(again.code(), StatusCode::BadInput);
    EXPECT_NE(again.message().find("duplicate"), std::string::npos) << again.message();
  }
  EXPECT_FALSE(std::filesystem::exists(dropped));
  // No temporary left behind either: the folder holds the two finished files only.
  EXPECT_EQ(
      std::distance(std::filesystem::directory_iterator(tmp.path()), std::filesystem::directory_iterator{}),
      2);
  EXPECT_EQ(PredictionsFileWriter::create((tmp / "z.tbt").string(), 0, {}, false, false).status().code(),
            StatusCode::BadInput);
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
