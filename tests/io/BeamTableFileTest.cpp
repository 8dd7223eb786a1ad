#include "tread/io/BeamTableFile.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>

#include "TestData.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

bool sameBits(float a, float b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

/// Three columns (u8, f32, f32), five bins, `scans` records with every kind of float value.
BeamTable sampleTable(int scans) {
  BeamTable t;
  t.header.kind = "truth";
  t.header.beam_count = 5;
  t.header.columns = {
      {"class", BeamColumnType::U8}, {"h", BeamColumnType::F32}, {"score", BeamColumnType::F32}};
  t.header.meta = {{"scene", "hall"}, {"seed", "42"}, {"note", "a: b, [c] #d"}, {"empty", ""}};
  const float specials[] = {0.0f,
                            -0.0f,
                            1.0f / 3.0f,
                            -123456.789f,
                            std::numeric_limits<float>::quiet_NaN(),
                            std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity(),
                            std::numeric_limits<float>::denorm_min(),
                            std::numeric_limits<float>::max(),
                            1e-30f};
  for (int k = 0; k < scans; ++k) {
    BeamTableRecord r;
    r.stamp_ns = 1'700'000'000'000'000'000LL + 100'000'000LL * k + 7;
    r.columns.resize(3);
    for (int i = 0; i < 5; ++i) {
      r.columns[0].push_back(static_cast<float>((k * 5 + i) % 256));  // every u8 value from 0 to 255
      r.columns[1].push_back(specials[(k + i) % 10]);
      r.columns[2].push_back(0.001f * static_cast<float>(k) - 0.5f * static_cast<float>(i));
    }
    t.records.push_back(r);
  }
  return t;
}

TEST(BeamTableFile, RoundTripOfEveryColumnTypeMetaAndManyScans) {
  test::TempDir tmp;
  const auto path = (tmp / "t.tbt").string();
  const BeamTable t = sampleTable(300);
  ASSERT_TRUE(writeBeamTable(path, t).isOk());
  auto r = readBeamTable(path);
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_EQ(r->header.kind, "truth");
  EXPECT_EQ(r->header.beam_count, 5);
  ASSERT_EQ(r->header.columns.size(), 3u);
  EXPECT_EQ(r->header.columns[0].name, "class");
  EXPECT_EQ(r->header.columns[0].type, BeamColumnType::U8);
  EXPECT_EQ(r->header.columns[1].name, "h");
  EXPECT_EQ(r->header.columns[1].type, BeamColumnType::F32);
  EXPECT_EQ(r->header.columnIndex("score"), 2);
  EXPECT_EQ(r->header.columnIndex("nope"), -1);
  EXPECT_EQ(r->header.meta, t.header.meta);
  ASSERT_EQ(r->records.size(), 300u);
  int u8_values_seen = 0;
  for (size_t k = 0; k < 300; ++k) {
    const auto& a = t.records[k];
    const auto& b = r->records[k];
    ASSERT_EQ(b.stamp_ns, a.stamp_ns);
    ASSERT_EQ(b.columns.size(), 3u);
    for (int c = 0; c < 3; ++c)
      for (int i = 0; i < 5; ++i)
        ASSERT_TRUE(sameBits(a.columns[c][i], b.columns[c][i]))
            << "scan " << k << " column " << c << " bin " << i << ": " << a.columns[c][i] << " vs "
            << b.columns[c][i];
    u8_values_seen += 5;
    EXPECT_EQ(r->find(a.stamp_ns), static_cast<int>(k));
  }
  EXPECT_GE(u8_values_seen, 256);
  EXPECT_EQ(r->find(7), -1);
  EXPECT_EQ(r->by_stamp.size(), 300u);
  // Fixed-size records: 8 magic + 4 length + header, then per scan 8 + 5 * (1 + 4 + 4) bytes.
  const std::string bytes = test::readBytes(path);
  uint32_t header_len = 0;
  std::memcpy(&header_len, bytes.data() + 8, 4);
  EXPECT_EQ(bytes.substr(0, 8), "TRDBEAM1");
  EXPECT_EQ(bytes.size(), 12u + header_len + 300u * 53u);
  EXPECT_EQ(test::strayEntries(tmp.path(), {"t.tbt"}), std::vector<std::string>{});
}

TEST(BeamTableFile, AnEmptyTableKeepsItsHeader) {
  test::TempDir tmp;
  const auto path = (tmp / "e.tbt").string();
  BeamTable t = sampleTable(0);
  ASSERT_TRUE(writeBeamTable(path, t).isOk());
  auto r = readBeamTable(path);
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_TRUE(r->records.empty());
  EXPECT_EQ(r->header.columns.size(), 3u);
  EXPECT_EQ(r->header.meta.at("note"), "a: b, [c] #d");
}

// Found by fuzz/fuzz_bag_metadata: yaml-cpp writes a plain scalar holding a carriage return as it is and
// reads that byte back as part of a line break. A bag path with one must survive the header.
TEST(BeamTableFile, HeaderTextWithControlCharactersReadsBackEqual) {
  test::TempDir tmp;
  const auto path = (tmp / "c.tbt").string();
  BeamTable t = sampleTable(1);
  t.header.meta["source"] = "drive\r\r";
  t.header.meta["tab\tkey"] = "x\ty\n";
  t.header.columns[1].name = "h\r";
  ASSERT_TRUE(writeBeamTable(path, t).isOk());
  auto r = readBeamTable(path);
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_EQ(r->header.meta, t.header.meta);
  EXPECT_EQ(r->header.columns[1].name, "h\r");
}

// Found by fuzz/fuzz_beam_table (fuzz/regressions/beam_table/): a table of 0 beams with an f32 column made
// the reader (and the writer) pass a null pointer to memcpy, undefined behaviour (caught by UBSan).
TEST(BeamTableFile, ATableOfZeroBeamsRoundTrips) {
  test::TempDir tmp;
  const auto path = (tmp / "z.tbt").string();
  BeamTable t;
  t.header.kind = "predictions";
  t.header.beam_count = 0;
  t.header.columns = {{"label", BeamColumnType::U8}, {"score", BeamColumnType::F32}};
  t.records = {{1000, {{}, {}}}, {2000, {{}, {}}}};
  ASSERT_TRUE(writeBeamTable(path, t).isOk());
  auto r = readBeamTable(path);
  ASSERT_TRUE(r) << r.status().message();
  ASSERT_EQ(r->records.size(), 2u);
  EXPECT_EQ(r->records[1].stamp_ns, 2000);
  EXPECT_TRUE(r->records[1].columns[1].empty());
}

TEST(BeamTableFile, TheStreamingWriterShowsNothingUntilClose) {
  test::TempDir tmp;
  const auto path = tmp / "s.tbt";
  const BeamTable t = sampleTable(3);
  {
    auto w = BeamTableWriter::create(path.string(), t.header);
    ASSERT_TRUE(w) << w.status().message();
    for (const auto& rec : t.records) ASSERT_TRUE(w->append(rec).isOk());
    EXPECT_FALSE(fs::exists(path));
    // The temporary is an unnamed O_TMPFILE file (or, without it, one named entry beside the target).
    EXPECT_LE(test::strayEntries(tmp.path(), {}).size(), 1u);
    ASSERT_TRUE(w->close().isOk());
    EXPECT_TRUE(w->close().isOk());  // a second close does nothing
    EXPECT_EQ(w->append(t.records[0]).code(), StatusCode::Internal);
  }
  auto r = readBeamTable(path.string());
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_EQ(r->records.size(), 3u);
  EXPECT_EQ(test::strayEntries(tmp.path(), {"s.tbt"}), std::vector<std::string>{});

  // Abandoned without close(): nothing at the path, the old file untouched, no temporary left.
  const std::string before = test::readBytes(path);
  {
    auto w = BeamTableWriter::create(path.string(), t.header);
    ASSERT_TRUE(w);
    ASSERT_TRUE(w->append(t.records[0]).isOk());
  }
  EXPECT_EQ(test::readBytes(path), before);
  EXPECT_EQ(test::strayEntries(tmp.path(), {"s.tbt"}), std::vector<std::string>{});
}

TEST(BeamTableFile, AMovedOverWriterDropsItsTemporary) {
  test::TempDir tmp;
  const BeamTable t = sampleTable(1);
  auto first = BeamTableWriter::create((tmp / "a.tbt").string(), t.header);
  auto second = BeamTableWriter::create((tmp / "b.tbt").string(), t.header);
  ASSERT_TRUE(first && second);
  *first = std::move(*second);  // the writer for a.tbt is abandoned: its temporary must go
  ASSERT_TRUE(first->append(t.records[0]).isOk());
  ASSERT_TRUE(first->close().isOk());
  EXPECT_EQ(test::strayEntries(tmp.path(), {"b.tbt"}), std::vector<std::string>{});
}

TEST(BeamTableFile, AppendRefusesARecordOfTheWrongShape) {
  test::TempDir tmp;
  const auto path = (tmp / "w.tbt").string();
  const BeamTable t = sampleTable(1);
  auto w = BeamTableWriter::create(path, t.header);
  ASSERT_TRUE(w);
  BeamTableRecord bad = t.records[0];
  bad.columns.pop_back();
  Status s = w->append(bad);
  EXPECT_EQ(s.code(), StatusCode::BadInput);
  EXPECT_NE(s.message().find(path), std::string::npos) << s.message();
  bad = t.records[0];
  bad.columns[1].push_back(1.0f);
  s = w->append(bad);
  EXPECT_EQ(s.code(), StatusCode::BadInput);
  EXPECT_NE(s.message().find("6 bins"), std::string::npos) << s.message();
  // Refused records write nothing: the file holds only the good one.
  ASSERT_TRUE(w->append(t.records[0]).isOk());
  ASSERT_TRUE(w->close().isOk());
  auto r = readBeamTable(path);
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_EQ(r->records.size(), 1u);
}

TEST(BeamTableFile, AMissingFolderOrATakenPathIsBadInput) {
  test::TempDir tmp;
  const BeamTable t = sampleTable(2);
  const auto missing = (tmp / "nope" / "t.tbt").string();
  auto w = BeamTableWriter::create(missing, t.header);
  ASSERT_FALSE(w);
  EXPECT_EQ(w.status().code(), StatusCode::BadInput);
  EXPECT_NE(w.status().message().find(missing), std::string::npos);
  // A non-empty folder at the target: close() cannot rename into place and must not leave the temporary.
  fs::create_directories(tmp / "taken" / "inside");
  const Status s = writeBeamTable((tmp / "taken").string(), t);
  EXPECT_EQ(s.code(), StatusCode::BadInput);
  EXPECT_NE(s.message().find((tmp / "taken").string()), std::string::npos) << s.message();
  EXPECT_EQ(test::strayEntries(tmp.path(), {"taken"}), std::vector<std::string>{});
}

TEST(BeamTableFile, AFailedAppendMakesCloseFailAndLeavesNothing) {
  test::TempDir tmp;
  const auto path = tmp / "big.tbt";
  BeamTableHeader h;
  h.kind = "truth";
  h.beam_count = 4096;  // 16 KiB per record: larger than stdio's buffer, written straight through
  h.columns = {{"v", BeamColumnType::F32}};
  BeamTableRecord rec;
  rec.columns = {std::vector<float>(4096, 1.0f)};
  Status append, close;
  {
    // Files of this process may grow to 24 KiB only; restored (and SIGXFSZ reset) before the checks.
    rlimit old{};
    getrlimit(RLIMIT_FSIZE, &old);
    auto handler = std::signal(SIGXFSZ, SIG_IGN);
    rlimit lim = old;
    lim.rlim_cur = 24 * 1024;
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &lim), 0);
    auto w = BeamTableWriter::create(path.string(), h);
    if (w) {
      for (int k = 0; k < 4 && append.isOk(); ++k) {
        rec.stamp_ns = k;
        append = w->append(rec);
      }
      close = w->close();
    }
    setrlimit(RLIMIT_FSIZE, &old);
    std::signal(SIGXFSZ, handler);
    ASSERT_TRUE(w) << w.status().message();
  }
  // A file-size limit is the user's to fix, like a full disk: exit 2 with the reason (EFBIG's text).
  EXPECT_EQ(append.code(), StatusCode::BadInput) << append.message();
  EXPECT_NE(append.message().find(std::strerror(EFBIG)), std::string::npos) << append.message();
  // The records that were written are incomplete: close() must not rename a truncated table into place.
  EXPECT_FALSE(close.isOk());
  EXPECT_EQ(close.message(), append.message());
  EXPECT_FALSE(fs::exists(path));
  EXPECT_EQ(test::strayEntries(tmp.path(), {}), std::vector<std::string>{});
}

TEST(BeamTableFile, ATruncatedFileIsBadInputNamingTheFile) {
  test::TempDir tmp;
  const auto good = tmp / "good.tbt";
  ASSERT_TRUE(writeBeamTable(good.string(), sampleTable(4)).isOk());
  const std::string bytes = test::readBytes(good);
  const auto cut = tmp / "cut.tbt";
  // One byte short of four whole records.
  test::writeBytes(cut, bytes.substr(0, bytes.size() - 1));
  auto r = readBeamTable(cut.string());
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::BadInput);
  EXPECT_NE(r.status().message().find(cut.string()), std::string::npos) << r.status().message();
  EXPECT_NE(r.status().message().find("52 bytes after the last whole scan"), std::string::npos)
      << r.status().message();
  // Cut inside the header.
  test::writeBytes(cut, bytes.substr(0, 20));
  r = readBeamTable(cut.string());
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::BadInput);
  EXPECT_NE(r.status().message().find(cut.string()), std::string::npos);
  EXPECT_NE(r.status().message().find("header"), std::string::npos) << r.status().message();
  // Cut inside the magic, and an empty file.
  for (size_t n : {5u, 0u}) {
    test::writeBytes(cut, bytes.substr(0, n));
    r = readBeamTable(cut.string());
    ASSERT_FALSE(r);
    EXPECT_EQ(r.status().code(), StatusCode::BadInput);
    EXPECT_NE(r.status().message().find(cut.string()), std::string::npos);
  }
}

TEST(BeamTableFile, AWrongMagicOrHeaderIsBadInputNamingTheFile) {
  test::TempDir tmp;
  const auto good = tmp / "good.tbt";
  ASSERT_TRUE(writeBeamTable(good.string(), sampleTable(2)).isOk());
  const std::string bytes = test::readBytes(good);
  const auto bad = tmp / "bad.tbt";
  std::string b = bytes;
  b[7] = '2';  // TRDBEAM2
  test::writeBytes(bad, b);
  auto r = readBeamTable(bad.string());
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::BadInput);
  EXPECT_NE(r.status().message().find(bad.string()), std::string::npos);
  EXPECT_NE(r.status().message().find("magic"), std::string::npos) << r.status().message();

  // A hand-made header with an unknown column type, a negative beam count, unparsable YAML.
  const auto withHeader = [&](const std::string& yaml) {
    std::string f = "TRDBEAM1";
    const auto len = static_cast<uint32_t>(yaml.size());
    f.append(reinterpret_cast<const char*>(&len), 4);
    f += yaml;
    test::writeBytes(bad, f);
    return readBeamTable(bad.string());
  };
  for (const char* yaml : {"{kind: truth, beam_count: 2, columns: [{name: a, type: f64}]}",
                           "{kind: truth, beam_count: -2, columns: []}", "{kind: truth, beam_count: [",
                           "{beam_count: 2, columns: []}"}) {
    r = withHeader(yaml);
    ASSERT_FALSE(r) << yaml;
    EXPECT_EQ(r.status().code(), StatusCode::BadInput) << yaml;
    EXPECT_NE(r.status().message().find(bad.string()), std::string::npos) << r.status().message();
  }
  r = withHeader("{kind: truth, beam_count: 2, columns: [{name: a, type: f64}]}");
  EXPECT_NE(r.status().message().find("f64"), std::string::npos) << r.status().message();
  // A hand-made header of another kind reads: the kind is checked by the reader of each kind.
  r = withHeader("{kind: other, beam_count: 3, columns: [{name: a, type: u8}], meta: {}}");
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_EQ(r->header.kind, "other");
  EXPECT_EQ(r->header.beam_count, 3);
}

TEST(BeamTableFile, ARepeatedStampIsBadInput) {
  test::TempDir tmp;
  const auto path = (tmp / "d.tbt").string();
  BeamTable t = sampleTable(3);
  t.records[2].stamp_ns = t.records[0].stamp_ns;
  ASSERT_TRUE(writeBeamTable(path, t).isOk());  // the writer streams; the reader keys scans by stamp
  auto r = readBeamTable(path);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::BadInput);
  EXPECT_NE(r.status().message().find("scan 2"), std::string::npos) << r.status().message();
  EXPECT_NE(r.status().message().find("duplicate stamp " + std::to_string(t.records[0].stamp_ns)),
            std::string::npos)
      << r.status().message();
}

TEST(BeamTableFile, CsvExportHasOneRowPerScanAndBinWithExactValues) {
  test::TempDir tmp;
  const BeamTable t = sampleTable(7);
  const auto csv = tmp / "t.csv";
  ASSERT_TRUE(writeBeamTableCsv(csv.string(), t).isOk());
  std::istringstream in(test::readBytes(csv));
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "stamp_ns,bin,class,h,score");
  int rows = 0;
  while (std::getline(in, line)) {
    const int k = rows / 5, i = rows % 5;
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 5u) << line;
    EXPECT_EQ(cells[0], std::to_string(t.records[static_cast<size_t>(k)].stamp_ns));
    EXPECT_EQ(cells[1], std::to_string(i));
    for (int c = 0; c < 3; ++c) {
      const float want =
          t.records[static_cast<size_t>(k)].columns[static_cast<size_t>(c)][static_cast<size_t>(i)];
      const float got = std::strtof(cells[static_cast<size_t>(c) + 2].c_str(), nullptr);
      // Every float reads back to the same value (NaN as NaN): the export loses no precision.
      if (std::isnan(want))
        EXPECT_TRUE(std::isnan(got)) << line;
      else
        EXPECT_EQ(got, want) << "scan " << k << " bin " << i << " column " << c << ": '"
                             << cells[static_cast<size_t>(c) + 2] << "'";
    }
    ++rows;
  }
  EXPECT_EQ(rows, 7 * 5);
  // u8 values are printed as integers.
  EXPECT_NE(test::readBytes(csv).find(std::to_string(t.records[1].stamp_ns) + ",0,5,"), std::string::npos);
}

}  // namespace
}  // namespace tread
