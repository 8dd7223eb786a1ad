// `tread bag info` / `tread bag convert` through the command line: output, exit codes, one-line errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "TestData.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

std::string quoted(const fs::path& p) {
  return std::string("'").append(p.string()).append("'");
}
int lines(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

TEST(BagCommandTest, InfoJsonReportsTurboslamScanCount) {
  TREAD_REQUIRE_SHARED_DATA("turboslam-tilted-rplidar");
  const auto r = test::runTread("bag info --json " +
                                quoted(test::sharedDataDir() / "turboslam-tilted-rplidar/lidar_scan"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"storage\": \"sqlite3\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"message_count\": 420"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"inf\": 51513"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"ranges\": 302400"), std::string::npos) << r.out;
}

TEST(BagCommandTest, InfoOnCarmenLog) {
  TREAD_REQUIRE_SHARED_DATA("carmen-radish");
  const auto r =
      test::runTread("bag info " + quoted(test::sharedDataDir() / "carmen-radish/csail-corrected.log.gz"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("FLASER scans: 406"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("361/361/361"), std::string::npos) << r.out;
}

TEST(BagCommandTest, InfoSaysWhenTheIndexWasRebuilt) {
  TREAD_REQUIRE_SHARED_DATA("rosbag2-test-bags");
  const auto r = test::runTread(
      "bag info " + quoted(test::sharedDataDir() / "rosbag2-test-bags/mcap/multiple_files_no_metadata"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("no metadata.yaml"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("compression: none"), std::string::npos) << r.out;
  // rosbag2 compressed nothing; MCAP's own chunks are zstd, and said apart.
  EXPECT_NE(r.out.find("mcap chunks: 3 zstd\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("messages: 3177"), std::string::npos) << r.out;
}

TEST(BagCommandTest, ConvertKeepsEveryMessage) {
  TREAD_REQUIRE_SHARED_DATA("rosbag2-test-bags");
  test::TempDir tmp;
  const auto src = test::sharedDataDir() / "rosbag2-test-bags/sqlite3/convert_a";
  auto r = test::runTread("bag convert " + quoted(src) + " " + quoted(tmp / "m") +
                          " --storage mcap --compression lz4");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = test::runTread("bag info --json " + quoted(tmp / "m"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"storage\": \"mcap\""), std::string::npos);
  EXPECT_NE(r.out.find("\"message_count\": 150"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"mcap_chunks\": {\"lz4\": "), std::string::npos) << r.out;
  // A second convert to the same place is refused, and the first bag is untouched.
  r = test::runTread("bag convert " + quoted(src) + " " + quoted(tmp / "m"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("already exists"), std::string::npos) << r.err;
  // Compression asked of a db3 bag (which rosbag2 writes uncompressed here) is refused, not dropped.
  r = test::runTread("bag convert " + quoted(tmp / "m") + " " + quoted(tmp / "d") + " --compression zstd");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("--compression"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp / "d"));
}

// rosbag2 metadata's custom_data (what a recorder or tread classify noted about the bag) is shown by info and
// kept by convert.
TEST(BagCommandTest, InfoShowsTheCustomDataAndConvertKeepsIt) {
  TREAD_REQUIRE_SHARED_DATA("rosbag2-test-bags");
  test::TempDir tmp;
  const auto src = test::sharedDataDir() / "rosbag2-test-bags/sqlite3/convert_a";
  fs::create_directories(tmp / "a");
  fs::copy_file(src / "rewriter_a_0.db3", tmp / "a/rewriter_a_0.db3");
  std::ifstream in(src / "metadata.yaml");
  std::string meta((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // rosbag2 reads custom_data from metadata version 6 on: this version 5 file is made a version 8 one.
  meta.replace(meta.find("version: 5"), 10, "version: 8");
  std::ofstream(tmp / "a/metadata.yaml")
      << meta << "  custom_data:\n    site: lab 2\n    operator: \"r. k\"\n    forged: \"x\\nnote: y\"\n";
  auto r = test::runTread("bag info " + quoted(tmp / "a"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // A line break in a value is shown as an escape: it cannot print a line that reads like bag info's own.
  EXPECT_NE(r.out.find("custom data:\n  forged: x\\x0anote: y\n  operator: r. k\n  site: lab 2\n"),
            std::string::npos)
      << r.out;
  r = test::runTread("bag convert " + quoted(tmp / "a") + " " + quoted(tmp / "m"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = test::runTread("bag info --json " + quoted(tmp / "m"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"operator\": \"r. k\", \"site\": \"lab 2\"}"), std::string::npos) << r.out;
}

TEST(BagCommandTest, BadInputsExitTwoWithOneLineNamingTheFile) {
  test::TempDir tmp;
  fs::create_directory(tmp / "nometa");
  std::ofstream(tmp / "junk.mcap") << "not an mcap file at all, just text that is long enough";
  std::ofstream(tmp / "junk.db3") << std::string(5000, 'x');
  {
    std::ofstream gz(tmp / "bad.log");
    gz << "FLASER 5 1 2\n";
  }
  for (const auto& p :
       {tmp / "nometa", tmp / "junk.mcap", tmp / "junk.db3", tmp / "bad.log", tmp / "missing"}) {
    const auto r = test::runTread("bag info " + quoted(p));
    EXPECT_EQ(r.exit_code, 2) << p << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(p.string()), std::string::npos) << r.err;
  }
}

TEST(BagCommandTest, HelpWorks) {
  const auto r = test::runTread("bag info --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--json"), std::string::npos);
}

}  // namespace
}  // namespace tread
