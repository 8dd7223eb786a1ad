// loadCarmenLog: FLASER records of gzip CARMEN logs.
#include "tread/io/CarmenLog.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <fstream>

#include "TestData.hpp"

namespace tread {
namespace {

void writeGz(const std::string& path, const std::string& text) {
  gzFile f = gzopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  gzwrite(f, text.data(), static_cast<unsigned>(text.size()));
  gzclose(f);
}

TEST(CarmenLogTest, RadishLogsHaveTheReadmeCounts) {
  TREAD_REQUIRE_SHARED_DATA("carmen-radish");
  const std::vector<std::tuple<std::string, size_t, size_t>> want = {
      {"intel", 910, 180},         {"aces", 440, 180},    {"csail", 406, 361},
      {"freiburg-079", 4791, 360}, {"seattle", 241, 361}, {"fhw", 488, 180}};
  for (const auto& [name, scans, beams] : want) {
    auto log =
        loadCarmenLog((test::sharedDataDir() / "carmen-radish" / (name + "-corrected.log.gz")).string());
    ASSERT_TRUE(log) << log.status().message();
    EXPECT_EQ(log->scans.size(), scans) << name;
    for (const auto& s : log->scans) ASSERT_EQ(s.scan.ranges.size(), beams) << name << " line " << s.line;
    EXPECT_GT(log->other_records, 0) << name;
    EXPECT_GT(log->max_range_sentinel, 0.0) << name;
  }
}

TEST(CarmenLogTest, ParsesFieldsAndToleratesAMissingHostname) {
  test::TempDir tmp;
  const std::string p = (tmp / "x.log.gz").string();
  writeGz(p,
          "# comment\n"
          "PARAM robot_use_laser on nohost 0\n"
          "FLASER 3 1.0 2.0 81.91 0.5 0.25 0.1 0.6 0.3 0.2 12.5 pippo 12.6\n"
          "ODOM 0 0 0 0 0 0 12.7 pippo 12.7\n"
          "FLASER 3 1.5 2.5 3.5 0 0 0 0 0 0 11.0 11.1\n");  // no hostname, time going backwards
  auto log = loadCarmenLog(p);
  ASSERT_TRUE(log) << log.status().message();
  ASSERT_EQ(log->scans.size(), 2u);
  EXPECT_EQ(log->other_records, 3);
  const auto& a = log->scans[0];
  EXPECT_EQ(a.scan.ranges, (std::vector<float>{1.0f, 2.0f, 81.91f}));
  EXPECT_DOUBLE_EQ(a.pose[1], 0.25);
  EXPECT_DOUBLE_EQ(a.odom_pose[2], 0.2);
  EXPECT_EQ(a.hostname, "pippo");
  EXPECT_DOUBLE_EQ(a.logger_timestamp, 12.6);
  EXPECT_EQ(a.line, 3);
  EXPECT_EQ(a.scan.stamp_ns, 12'500'000'000LL);
  EXPECT_GT(81.91f, a.scan.range_max);  // the sentinel reading counts as invalid
  EXPECT_LT(3.5f, a.scan.range_max);
  EXPECT_NEAR(a.scan.angle_min, -M_PI / 2, 1e-6);
  EXPECT_NEAR(a.scan.angle_max, M_PI / 2, 1e-5);  // 3 beams include both ends
  const auto& b = log->scans[1];
  EXPECT_TRUE(b.hostname.empty());
  EXPECT_DOUBLE_EQ(b.logger_timestamp, 11.1);
  EXPECT_DOUBLE_EQ(b.ipc_timestamp, 11.0);
}

TEST(CarmenLogTest, ShortFlaserLineIsBadInputNamingFileAndLine) {
  test::TempDir tmp;
  const std::string p = (tmp / "bad.log.gz").string();
  writeGz(p, "ODOM 0 0 0 0 0 0 1 h 1\nFLASER 180 1.0 2.0 3.0\n");
  auto log = loadCarmenLog(p);
  ASSERT_FALSE(log);
  EXPECT_EQ(log.status().code(), StatusCode::BadInput);
  EXPECT_NE(log.status().message().find(p + ":2"), std::string::npos) << log.status().message();
}

TEST(CarmenLogTest, NonNumericRangeIsBadInput) {
  test::TempDir tmp;
  const std::string p = (tmp / "bad.log.gz").string();
  writeGz(p, "FLASER 2 1.0 abc 0 0 0 0 0 0 1.0 host 1.0\n");
  auto log = loadCarmenLog(p);
  ASSERT_FALSE(log);
  EXPECT_EQ(log.status().code(), StatusCode::BadInput);
  EXPECT_NE(log.status().message().find(":1"), std::string::npos);
}

TEST(CarmenLogTest, TruncatedGzipIsBadInput) {
  TREAD_REQUIRE_SHARED_DATA("carmen-radish");
  std::ifstream in(test::sharedDataDir() / "carmen-radish" / "aces-corrected.log.gz", std::ios::binary);
  std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  test::TempDir tmp;
  const std::string p = (tmp / "cut.log.gz").string();
  // Cut anywhere, the trailer (CRC and length) included: never read as a shorter log.
  for (const size_t keep :
       {bytes.size() / 2, size_t{20000}, size_t{1000}, bytes.size() - 4, bytes.size() - 1}) {
    SCOPED_TRACE(keep);
    std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes.substr(0, keep);
    auto log = loadCarmenLog(p);
    ASSERT_FALSE(log);
    EXPECT_EQ(log.status().code(), StatusCode::BadInput);
    EXPECT_NE(log.status().message().find(p + ": the gzip data ends early"), std::string::npos)
        << log.status().message();
  }
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
  EXPECT_TRUE(loadCarmenLog(p)) << "the whole file still reads";
}

TEST(CarmenLogTest, APlainTextLogReadsAsItsGzipDoes) {
  test::TempDir tmp;
  const std::string text =
      "FLASER 3 1.0 2.0 3.0 0 0 0 0 0 0 12.5 host 12.6\nODOM 0 0 0 0 0 0 12.7 host 12.7\n";
  std::ofstream(tmp / "plain.clf") << text;
  writeGz((tmp / "packed.clf.gz").string(), text);
  auto plain = loadCarmenLog((tmp / "plain.clf").string());
  auto packed = loadCarmenLog((tmp / "packed.clf.gz").string());
  ASSERT_TRUE(plain) << plain.status().message();
  ASSERT_TRUE(packed) << packed.status().message();
  ASSERT_EQ(plain->scans.size(), 1u);
  EXPECT_EQ(plain->scans[0].scan.ranges, packed->scans[0].scan.ranges);
  EXPECT_EQ(plain->other_records, 1);
  EXPECT_FALSE(plain->gzip);
  EXPECT_TRUE(packed->gzip);
}

TEST(CarmenLogTest, ABeamCountThatDoesNotMatchTheRangesOrATimeThatIsNoTimeIsBadInput) {
  test::TempDir tmp;
  const std::string p = (tmp / "bad.log").string();
  const std::string good = "FLASER 3 1.0 2.0 3.0 0.1 0.2 0.3 0.4 0.5 0.6 12.5 host 12.6\n";
  std::ofstream(p) << good;
  ASSERT_TRUE(loadCarmenLog(p));
  // One beam too few: the last range would become x, the pose would shift into the timestamps.
  for (const std::string& line :
       {std::string("FLASER 2 1.0 2.0 3.0 0.1 0.2 0.3 0.4 0.5 0.6 12.5 host 12.6\n"),
        std::string("FLASER 3 1.0 2.0 3.0 0.1 0.2 0.3 0.4 0.5 0.6 nan host 12.6\n"),
        std::string("FLASER 3 1.0 2.0 3.0 0.1 0.2 0.3 0.4 0.5 0.6 1e300 host 12.6\n"),
        std::string("FLASER 3 1.0 2.0 3.0 0.1 0.2 0.3 0.4 0.5 0.6 12.5 host inf\n")}) {
    SCOPED_TRACE(line);
    std::ofstream(p, std::ios::trunc) << good << line;
    auto log = loadCarmenLog(p);
    ASSERT_FALSE(log);
    EXPECT_EQ(log.status().code(), StatusCode::BadInput);
    EXPECT_NE(log.status().message().find(p + ":2: FLASER"), std::string::npos) << log.status().message();
  }
}

TEST(CarmenLogTest, AFileThatIsNoCarmenTextLogIsBadInput) {
  test::TempDir tmp;
  const auto refused = [](const std::string& path, const std::string& why) {
    auto log = loadCarmenLog(path);
    ASSERT_FALSE(log) << path;
    EXPECT_EQ(log.status().code(), StatusCode::BadInput);
    EXPECT_NE(log.status().message().find(path + why), std::string::npos) << log.status().message();
  };
  // Binary bytes and no FLASER record (random data, plain or inside gzip) are no text log: named with the
  // first line they are on.
  std::string bytes = "ODOM 0 0 0 0 0 0 1 h 1\n";
  bytes += std::string("\x01\x9c\x00\xff", 4) + "\n";
  const std::string plain = (tmp / "binary.log").string();
  std::ofstream(plain, std::ios::binary) << bytes;
  refused(plain, ":2: holds the byte 0x01, and the file holds no FLASER record");
  const std::string zipped = (tmp / "binary.log.gz").string();
  writeGz(zipped, bytes);
  refused(zipped, ":2: holds the byte 0x01, and the file holds no FLASER record");
  // A control byte inside a FLASER record: that record is corrupt.
  const std::string flaser = (tmp / "flaser.log").string();
  std::ofstream(flaser, std::ios::binary) << "FLASER 3 1.0 2\x01.0 3.0 0 0 0 0 0 0 1 h 1\n";
  refused(flaser, ":1: holds the byte 0x01 in its FLASER record");
  // Outside the records (NUL padding, a DOS end-of-file mark) a log with scans still reads.
  const std::string padded = (tmp / "padded.log").string();
  std::ofstream(padded, std::ios::binary) << "FLASER 3 1.0 2.0 3.0 0 0 0 0 0 0 1 h 1\n"
                                          << std::string("\0\0\0\x1a", 4);
  auto read_padded = loadCarmenLog(padded);
  ASSERT_TRUE(read_padded) << read_padded.status().message();
  EXPECT_EQ(read_padded->scans.size(), 1u);
  // A gzip name on plain text, and an empty file, plain or gzip.
  const std::string misnamed = (tmp / "text.log.gz").string();
  std::ofstream(misnamed) << "ODOM 0 0 0 0 0 0 1 h 1\n";
  refused(misnamed, ": named .gz but holds no gzip data");
  const std::string empty = (tmp / "empty.log").string();
  std::ofstream{empty};
  refused(empty, ": is empty");
  const std::string empty_gz = (tmp / "empty.clf.gz").string();
  writeGz(empty_gz, "");
  refused(empty_gz, ": is empty");
  // Tabs, carriage returns and non-ASCII comment text are text.
  const std::string crlf = (tmp / "crlf.log").string();
  std::ofstream(crlf, std::ios::binary) << "# r\xc3\xa9sum\xc3\xa9\tcomment\r\nODOM 0 0 0 0 0 0 1 h 1\r\n";
  auto ok = loadCarmenLog(crlf);
  EXPECT_TRUE(ok) << ok.status().message();
}

TEST(CarmenLogTest, MissingFileIsNotFound) {
  auto log = loadCarmenLog("/nonexistent.log.gz");
  ASSERT_FALSE(log);
  EXPECT_EQ(log.status().code(), StatusCode::NotFound);
}

}  // namespace
}  // namespace tread
