#include "tread/io/FeaturesFile.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include <gtest/gtest.h>

#include "TestData.hpp"
#include "tread/io/BeamTableFile.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

const char* const kFloatNames[] = {"d", "r", "residual", "height", "x", "y", "z", "step", "score"};
const char* const kFlagNames[] = {"valid", "d_valid", "ground", "reason"};

std::vector<float>& floatColumn(FeatureScanRecord& r, int c) {
  std::vector<float>* cols[] = {&r.d, &r.r, &r.residual, &r.height, &r.x, &r.y, &r.z, &r.step, &r.score};
  return *cols[c];
}
std::vector<uint8_t>& flagColumn(FeatureScanRecord& r, int c) {
  std::vector<uint8_t>* cols[] = {&r.valid, &r.d_valid, &r.ground, &r.reason};
  return *cols[c];
}

/// A scan whose every value tells its column, bin and scan apart.
FeatureScanRecord sampleFeatureScan(int64_t stamp, int beams, int k) {
  FeatureScanRecord r;
  r.stamp_ns = stamp;
  for (int c = 0; c < 9; ++c)
    for (int i = 0; i < beams; ++i) floatColumn(r, c).push_back(0.001f * k + 10.0f * c + 0.125f * i - 3.0f);
  for (int c = 0; c < 4; ++c)
    for (int i = 0; i < beams; ++i)
      flagColumn(r, c).push_back(static_cast<uint8_t>((k + c + i) % (c == 3 ? 4 : 2)));
  return r;
}

const std::map<std::string, std::string> kMeta = {
    {"bag", "/data/hall.mcap"},
    {"sensor", "urg04lx"},
    {"gp", "fast"},
    {"reason_codes", "0 ok, 1 invalid_range, 2 no_ground, 3 window_cold"}};

TEST(FeaturesFile, RoundTripOfEveryColumnAndTheMeta) {
  test::TempDir tmp;
  const auto path = (tmp / "f.tbt").string();
  auto w = FeaturesFileWriter::create(path, 6, kMeta);
  ASSERT_TRUE(w) << w.status().message();
  std::vector<FeatureScanRecord> scans;
  for (int k = 0; k < 50; ++k) scans.push_back(sampleFeatureScan(1'000'000'000LL + 25'000'000LL * k, 6, k));
  scans[3].d[2] = NAN;
  scans[3].score[5] = -0.0f;
  for (const auto& s : scans) ASSERT_TRUE(w->append(s).isOk());
  EXPECT_FALSE(fs::exists(path));  // streamed to a temporary until close()
  ASSERT_TRUE(w->close().isOk());
  EXPECT_EQ(test::strayEntries(tmp.path(), {"f.tbt"}), std::vector<std::string>{});

  auto t = readFeaturesFile(path);
  ASSERT_TRUE(t) << t.status().message();
  EXPECT_EQ(t->beam_count, 6);
  EXPECT_EQ(t->meta, kMeta);
  ASSERT_EQ(t->scans.size(), 50u);
  for (size_t k = 0; k < 50; ++k) {
    auto& got = t->scans[k];
    auto& want = scans[k];
    EXPECT_EQ(got.stamp_ns, want.stamp_ns);
    EXPECT_EQ(t->find(want.stamp_ns), static_cast<int>(k));
    for (int c = 0; c < 9; ++c) {
      ASSERT_EQ(floatColumn(got, c).size(), 6u);
      EXPECT_EQ(std::memcmp(floatColumn(got, c).data(), floatColumn(want, c).data(), 6 * sizeof(float)), 0)
          << "scan " << k << " column " << kFloatNames[c];
    }
    for (int c = 0; c < 4; ++c) EXPECT_EQ(flagColumn(got, c), flagColumn(want, c)) << kFlagNames[c];
  }
  EXPECT_EQ(t->find(5), -1);
  EXPECT_TRUE(std::isnan(t->scans[3].d[2]));
  EXPECT_TRUE(std::signbit(t->scans[3].score[5]));
}

TEST(FeaturesFile, TheFileIsTheBeamTableTreadFeaturesHasAlwaysWritten) {
  // Kind, column names, types and order as apps/src/cmd_features.cpp wrote them before this writer existed,
  // so older files stay readable and readBeamTable() users see the same table.
  test::TempDir tmp;
  const auto path = (tmp / "f.tbt").string();
  auto w = FeaturesFileWriter::create(path, 3, kMeta);
  ASSERT_TRUE(w);
  const FeatureScanRecord s = sampleFeatureScan(42, 3, 1);
  ASSERT_TRUE(w->append(s).isOk());
  ASSERT_TRUE(w->close().isOk());
  auto table = readBeamTable(path);
  ASSERT_TRUE(table) << table.status().message();
  EXPECT_EQ(table->header.kind, "features");
  EXPECT_EQ(table->header.beam_count, 3);
  EXPECT_EQ(table->header.meta, kMeta);
  ASSERT_EQ(table->header.columns.size(), 13u);
  for (int c = 0; c < 9; ++c) {
    EXPECT_EQ(table->header.columns[c].name, kFloatNames[c]);
    EXPECT_EQ(table->header.columns[c].type, BeamColumnType::F32);
  }
  for (int c = 0; c < 4; ++c) {
    EXPECT_EQ(table->header.columns[9 + c].name, kFlagNames[c]);
    EXPECT_EQ(table->header.columns[9 + c].type, BeamColumnType::U8);
  }
  ASSERT_EQ(table->records.size(), 1u);
  EXPECT_EQ(table->records[0].stamp_ns, 42);
  FeatureScanRecord copy = s;
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(table->records[0].columns[6][i], copy.z[i]);
    EXPECT_EQ(table->records[0].columns[12][i], static_cast<float>(copy.reason[i]));
  }
  // Byte for byte the table the old code built by hand.
  BeamTable by_hand;
  by_hand.header.kind = "features";
  by_hand.header.beam_count = 3;
  for (const char* n : kFloatNames) by_hand.header.columns.push_back({n, BeamColumnType::F32});
  for (const char* n : kFlagNames) by_hand.header.columns.push_back({n, BeamColumnType::U8});
  by_hand.header.meta = kMeta;
  by_hand.records = table->records;
  const auto old_path = (tmp / "old.tbt").string();
  ASSERT_TRUE(writeBeamTable(old_path, by_hand).isOk());
  std::ifstream a(path, std::ios::binary), b(old_path, std::ios::binary);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(a), {}),
            std::string(std::istreambuf_iterator<char>(b), {}));
}

TEST(FeaturesFile, ColumnsAreFoundByName) {
  // Reordered columns with an extra one in the middle: still read, each value from its own column.
  test::TempDir tmp;
  const auto path = (tmp / "f.tbt").string();
  BeamTable t;
  t.header.kind = "features";
  t.header.beam_count = 2;
  for (int c = 3; c >= 0; --c) t.header.columns.push_back({kFlagNames[c], BeamColumnType::U8});
  t.header.columns.push_back({"extra", BeamColumnType::F32});
  for (int c = 8; c >= 0; --c) t.header.columns.push_back({kFloatNames[c], BeamColumnType::F32});
  BeamTableRecord r;
  r.stamp_ns = 7;
  for (const auto& col : t.header.columns) {
    std::vector<float> v;
    for (int i = 0; i < 2; ++i) {
      // The value encodes the column name's position in the canonical lists and the bin.
      float code = 99.0f;
      for (int c = 0; c < 9; ++c)
        if (col.name == kFloatNames[c]) code = static_cast<float>(c) + 0.5f * i;
      for (int c = 0; c < 4; ++c)
        if (col.name == kFlagNames[c]) code = static_cast<float>(10 * c + i);
      v.push_back(code);
    }
    r.columns.push_back(v);
  }
  t.records.push_back(r);
  ASSERT_TRUE(writeBeamTable(path, t).isOk());
  auto f = readFeaturesFile(path);
  ASSERT_TRUE(f) << f.status().message();
  ASSERT_EQ(f->scans.size(), 1u);
  auto& s = f->scans[0];
  for (int c = 0; c < 9; ++c)
    for (int i = 0; i < 2; ++i) EXPECT_EQ(floatColumn(s, c)[i], c + 0.5f * i) << kFloatNames[c];
  for (int c = 0; c < 4; ++c)
    for (int i = 0; i < 2; ++i) EXPECT_EQ(flagColumn(s, c)[i], 10 * c + i) << kFlagNames[c];
}

TEST(FeaturesFile, AMissingOrMistypedColumnOrAnotherKindIsBadInputNamingTheFile) {
  test::TempDir tmp;
  const auto path = (tmp / "f.tbt").string();
  const BeamTableHeader full = featuresTableHeader(2, {});
  for (const auto& dropped : full.columns) {
    BeamTable t;
    t.header = full;
    t.header.columns.erase(t.header.columns.begin() + t.header.columnIndex(dropped.name));
    ASSERT_TRUE(writeBeamTable(path, t).isOk());
    auto f = readFeaturesFile(path);
    ASSERT_FALSE(f) << dropped.name;
    EXPECT_EQ(f.status().code(), StatusCode::BadInput);
    EXPECT_NE(f.status().message().find(path), std::string::npos) << f.status().message();
    EXPECT_NE(f.status().message().find("'" + dropped.name + "'"), std::string::npos) << f.status().message();
  }
  BeamTable t;
  t.header = full;
  t.header.columns[static_cast<size_t>(t.header.columnIndex("ground"))].type = BeamColumnType::F32;
  ASSERT_TRUE(writeBeamTable(path, t).isOk());
  auto f = readFeaturesFile(path);
  ASSERT_FALSE(f);
  EXPECT_EQ(f.status().code(), StatusCode::BadInput);
  EXPECT_NE(f.status().message().find("'ground' is not u8"), std::string::npos) << f.status().message();

  t.header = full;
  t.header.kind = "predictions";
  ASSERT_TRUE(writeBeamTable(path, t).isOk());
  f = readFeaturesFile(path);
  ASSERT_FALSE(f);
  EXPECT_EQ(f.status().code(), StatusCode::BadInput);
  EXPECT_NE(f.status().message().find(path), std::string::npos);
  EXPECT_NE(f.status().message().find("'predictions'"), std::string::npos) << f.status().message();

  // A file that is not a beam table, and one that does not exist.
  std::ofstream(path, std::ios::binary | std::ios::trunc) << "not a table at all";
  f = readFeaturesFile(path);
  ASSERT_FALSE(f);
  EXPECT_EQ(f.status().code(), StatusCode::BadInput);
  EXPECT_NE(f.status().message().find(path), std::string::npos);
  f = readFeaturesFile((tmp / "none.tbt").string());
  ASSERT_FALSE(f);
  EXPECT_EQ(f.status().code(), StatusCode::NotFound);
}

TEST(FeaturesFile, TheWriterRefusesWrongShapesAndRepeatedStamps) {
  test::TempDir tmp;
  const auto path = (tmp / "f.tbt").string();
  EXPECT_EQ(FeaturesFileWriter::create(path, 0, kMeta).status().code(), StatusCode::BadInput);
  auto w = FeaturesFileWriter::create(path, 4, kMeta);
  ASSERT_TRUE(w);
  ASSERT_TRUE(w->append(sampleFeatureScan(10, 4, 0)).isOk());
  for (int c = 0; c < 13; ++c) {
    FeatureScanRecord bad = sampleFeatureScan(20, 4, 1);
    if (c < 9)
      floatColumn(bad, c).pop_back();
    else
      flagColumn(bad, c - 9).push_back(1);
    const Status s = w->append(bad);
    const std::string name = c < 9 ? kFloatNames[c] : kFlagNames[c - 9];
    EXPECT_EQ(s.code(), StatusCode::BadInput) << name;
    EXPECT_NE(s.message().find(path), std::string::npos) << s.message();
    EXPECT_NE(s.message().find("stamp 20"), std::string::npos) << s.message();
    EXPECT_NE(s.message().find("'" + name + "' has " + (c < 9 ? "3" : "5") + " values, expected 4"),
              std::string::npos)
        << s.message();
  }
  const Status dup = w->append(sampleFeatureScan(10, 4, 2));
  EXPECT_EQ(dup.code(), StatusCode::BadInput);
  EXPECT_NE(dup.message().find("stamp 10 appended twice"), std::string::npos) << dup.message();
  // Refused scans wrote nothing: the file holds the two good ones and reads back.
  ASSERT_TRUE(w->append(sampleFeatureScan(30, 4, 3)).isOk());
  ASSERT_TRUE(w->close().isOk());
  auto f = readFeaturesFile(path);
  ASSERT_TRUE(f) << f.status().message();
  ASSERT_EQ(f->scans.size(), 2u);
  EXPECT_EQ(f->scans[0].stamp_ns, 10);
  EXPECT_EQ(f->scans[1].stamp_ns, 30);
  EXPECT_EQ(f->scans[1].reason, sampleFeatureScan(30, 4, 3).reason);
}

TEST(FeaturesFile, NothingAppearsWithoutCloseOrInAMissingFolder) {
  test::TempDir tmp;
  const auto path = (tmp / "f.tbt").string();
  {
    auto w = FeaturesFileWriter::create(path, 2, kMeta);
    ASSERT_TRUE(w);
    ASSERT_TRUE(w->append(sampleFeatureScan(1, 2, 0)).isOk());
  }  // dropped without close()
  EXPECT_FALSE(fs::exists(path));
  EXPECT_EQ(test::strayEntries(tmp.path(), {}), std::vector<std::string>{});
  const auto missing = (tmp / "nope" / "f.tbt").string();
  auto w = FeaturesFileWriter::create(missing, 2, kMeta);
  ASSERT_FALSE(w);
  EXPECT_EQ(w.status().code(), StatusCode::BadInput);
  EXPECT_NE(w.status().message().find(missing), std::string::npos);
  // An empty table (no scans) is a valid file.
  auto e = FeaturesFileWriter::create(path, 2, {});
  ASSERT_TRUE(e);
  ASSERT_TRUE(e->close().isOk());
  auto f = readFeaturesFile(path);
  ASSERT_TRUE(f) << f.status().message();
  EXPECT_EQ(f->beam_count, 2);
  EXPECT_TRUE(f->scans.empty());
}

}  // namespace
}  // namespace tread
