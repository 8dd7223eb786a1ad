// BagReader on real bags written by `ros2 bag` (both storages) and on damaged copies.
#include "tread/io/Bag.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <tuple>

#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include "BagRecords.hpp"
#include "SqliteNomemMutant.hpp"
#include "TestData.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;
using Record = test::BagRecord;

const char* kTestBags = "rosbag2-test-bags";
const char* kTurboslam = "turboslam-tilted-rplidar";

std::string bagPath(const std::string& sub) {
  return (test::sharedDataDir() / sub).string();
}

std::vector<Record> readAll(const std::string& path) {
  return test::readAllRecords(path);
}

int64_t countOf(const BagReader& bag, const std::string& topic) {
  for (const auto& t : bag.topics())
    if (t.name == topic) return t.message_count;
  return -1;
}

std::vector<uint8_t> slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void spit(const fs::path& p, const std::vector<uint8_t>& b) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}
std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

/// A bag of `n` std_msgs/Int32-typed messages on /n at log times 1000, 1001, ..., each `payload` bytes of
/// 0x11 (the tests below damage or extend it).
void writeSmallBag(const fs::path& bag, BagStorage storage, int n, size_t payload) {
  auto w = BagWriter::create(bag.string(), storage, "none");
  ASSERT_TRUE(w) << w.status().message();
  BagTopic topic;
  topic.name = "/n";
  topic.type = "std_msgs/msg/Int32";
  ASSERT_TRUE((*w)->addTopic(topic));
  for (int i = 0; i < n; ++i) ASSERT_TRUE((*w)->write({"/n", 1000 + i, std::vector<uint8_t>(payload, 0x11)}));
  ASSERT_TRUE((*w)->close());
}

TEST(BagReaderTest, TurboslamScanCountsMatchTheReadme) {
  TREAD_REQUIRE_SHARED_DATA(kTurboslam);
  const std::vector<std::pair<std::string, int64_t>> want = {{"lidar_imu_servo_ultrasonic", 194},
                                                             {"lidar_servoAngle_2.5hz_5hz", 179},
                                                             {"lidar_servoAngle_imu_3hz_8hz_8hz", 204},
                                                             {"lidar_scan", 420},
                                                             {"lidar_scan_microros", 353}};
  for (const auto& [name, scans] : want) {
    auto bag = BagReader::open(bagPath(std::string(kTurboslam) + "/" + name));
    ASSERT_TRUE(bag) << bag.status().message();
    EXPECT_EQ((*bag)->storage(), BagStorage::Sqlite3);
    EXPECT_EQ(countOf(**bag, "/scan"), scans) << name;
  }
}

struct TestBag {
  std::string name;
  int version;
  size_t files;
  size_t topics;
  int64_t messages;
};

TEST(BagReaderTest, Rosbag2TestBagsMatchTheReadmeInBothStorages) {
  TREAD_REQUIRE_SHARED_DATA(kTestBags);
  const std::vector<TestBag> bags = {{"talker", 4, 1, 3, 20},
                                     {"wbag", 4, 5, 8, 6074},
                                     {"cdr_test", 7, 1, 2, 7},
                                     {"bag_with_topics_and_service_events", 8, 1, 5, 10},
                                     {"convert_a", 5, 1, 2, 150},
                                     {"convert_b", 5, 1, 2, 75},
                                     {"multiple_files_no_metadata", 0, 3, 1, 1324 + 1324 + 529}};
  for (const std::string storage : {"sqlite3", "mcap"}) {
    for (const auto& b : bags) {
      SCOPED_TRACE(storage + "/" + b.name);
      auto bag = BagReader::open(bagPath(std::string(kTestBags) + "/" + storage + "/" + b.name));
      ASSERT_TRUE(bag) << bag.status().message();
      EXPECT_EQ((*bag)->storage(), storage == "mcap" ? BagStorage::Mcap : BagStorage::Sqlite3);
      EXPECT_EQ((*bag)->metadataVersion(), b.version);
      EXPECT_EQ((*bag)->reindexed(), b.version == 0);
      EXPECT_EQ((*bag)->files().size(), b.files);
      EXPECT_EQ((*bag)->topics().size(), b.topics);
      int64_t total = 0;
      for (const auto& t : (*bag)->topics()) total += t.message_count;
      EXPECT_EQ(total, b.messages);
      EXPECT_TRUE((*bag)->notes().empty()) << (*bag)->notes().front();
      EXPECT_EQ(static_cast<int64_t>(
                    readAll(bagPath(std::string(kTestBags) + "/" + storage + "/" + b.name)).size()),
                b.messages);
    }
  }
}

TEST(BagReaderTest, TalkerListsATopicWithoutMessagesAndUnknownTypes) {
  TREAD_REQUIRE_SHARED_DATA(kTestBags);
  for (const std::string storage : {"sqlite3", "mcap"}) {
    auto bag = BagReader::open(bagPath(std::string(kTestBags) + "/" + storage + "/talker"));
    ASSERT_TRUE(bag) << bag.status().message();
    EXPECT_EQ(countOf(**bag, "/parameter_events"), 0) << storage;
    EXPECT_EQ(countOf(**bag, "/rosout"), 10) << storage;
    EXPECT_EQ(countOf(**bag, "/topic"), 10) << storage;
    for (const auto& t : (*bag)->topics()) {
      if (t.name == "/rosout") {
        EXPECT_EQ(t.type, "rcl_interfaces/msg/Log");
      }
    }
  }
}

TEST(BagReaderTest, SplitSqliteFilesWithoutMetadataHaveTheReadmeCounts) {
  TREAD_REQUIRE_SHARED_DATA(kTestBags);
  const std::string dir = bagPath(std::string(kTestBags) + "/sqlite3/multiple_files_no_metadata");
  const int64_t want[] = {1324, 1324, 529};
  for (int i = 0; i < 3; ++i) {
    auto bag = BagReader::open(dir + "/multiple_files_" + std::to_string(i) + ".db3");
    ASSERT_TRUE(bag) << bag.status().message();
    int64_t total = 0;
    for (const auto& t : (*bag)->topics()) total += t.message_count;
    EXPECT_EQ(total, want[i]) << i;
  }
}

TEST(BagReaderTest, SqliteAndMcapCopiesHoldTheSameMessagesByteForByte) {
  TREAD_REQUIRE_SHARED_DATA(kTestBags);
  for (const std::string name : {"talker", "wbag", "cdr_test", "convert_a", "convert_b"}) {
    const auto a = readAll(bagPath(std::string(kTestBags) + "/sqlite3/" + name));
    const auto b = readAll(bagPath(std::string(kTestBags) + "/mcap/" + name));
    ASSERT_FALSE(a.empty()) << name;
    EXPECT_EQ(a, b) << name;
  }
}

TEST(BagReaderTest, SplitBagMessagesComeOutInLogTimeOrder) {
  TREAD_REQUIRE_SHARED_DATA(kTestBags);
  for (const std::string storage : {"sqlite3", "mcap"}) {
    const auto all = readAll(bagPath(std::string(kTestBags) + "/" + storage + "/wbag"));
    ASSERT_EQ(all.size(), 6074u);
    for (size_t i = 1; i < all.size(); ++i)
      ASSERT_LE(std::get<1>(all[i - 1]), std::get<1>(all[i])) << storage << " message " << i;
  }
}

TEST(BagReaderTest, RewindRestartsFromTheFirstMessage) {
  TREAD_REQUIRE_SHARED_DATA(kTestBags);
  auto bag = BagReader::open(bagPath(std::string(kTestBags) + "/mcap/convert_a"));
  ASSERT_TRUE(bag);
  BagMessage first, m;
  ASSERT_TRUE(*(*bag)->next(first));
  while (*(*bag)->next(m)) {
  }
  ASSERT_TRUE((*bag)->rewind());
  ASSERT_TRUE(*(*bag)->next(m));
  EXPECT_EQ(m.data, first.data);
  EXPECT_EQ(m.log_time_ns, first.log_time_ns);
}

TEST(BagReaderTest, EmptyBagHasTopicsAndNoMessages) {
  TREAD_REQUIRE_SHARED_DATA(kTestBags);
  auto bag = BagReader::open(bagPath(std::string(kTestBags) + "/sqlite3/empty_bag"));
  ASSERT_TRUE(bag) << bag.status().message();
  EXPECT_EQ((*bag)->topics().size(), 2u);
  BagMessage m;
  auto got = (*bag)->next(m);
  ASSERT_TRUE(got);
  EXPECT_FALSE(*got);
}

TEST(BagReaderTest, WalModeFileIsReadWithoutCreatingFilesBesideIt) {
  TREAD_REQUIRE_SHARED_DATA(kTestBags);
  const fs::path shared = test::sharedDataDir() / kTestBags / "sqlite3" / "empty_bag";
  const auto db = slurp(shared / "empty_bag_0.db3");
  ASSERT_GT(db.size(), 20u);
  ASSERT_EQ(db[18], 2) << "the shared file should ask for WAL mode";
  const auto before = listing(shared);
  ASSERT_TRUE(BagReader::open(shared.string()));
  EXPECT_EQ(listing(shared), before);
  // The same in a writable folder, where a read-write open would create -shm/-wal files.
  test::TempDir tmp;
  fs::copy(shared, tmp / "empty_bag");
  const auto copy_before = listing(tmp / "empty_bag");
  {
    auto bag = BagReader::open((tmp / "empty_bag").string());
    ASSERT_TRUE(bag) << bag.status().message();
    BagMessage m;
    EXPECT_FALSE(*(*bag)->next(m));
    EXPECT_EQ(listing(tmp / "empty_bag"), copy_before);
  }
  EXPECT_EQ(listing(tmp / "empty_bag"), copy_before);
}

// A recorder killed before it closed its .db3 leaves the last messages in the -wal log beside it (a WAL-mode
// file): they are read, from a private copy, and nothing appears beside the bag.
TEST(BagReaderTest, MessagesStillInTheWriteAheadLogOfAnUnclosedFileAreRead) {
  test::TempDir tmp;
  writeSmallBag(tmp / "bag", BagStorage::Sqlite3, 10, 8);
  fs::path db;
  for (const auto& e : fs::directory_iterator(tmp / "bag"))
    if (e.path().extension() == ".db3") db = e.path();
  ASSERT_FALSE(db.empty());
  fs::create_directory(tmp / "crashed");
  const fs::path crashed = tmp / "crashed" / db.filename();
  {
    // 15 more messages written in WAL mode and never checkpointed; the files are copied while the writer
    // still has them open, as a killed recorder leaves them.
    sqlite3* conn = nullptr;
    ASSERT_EQ(sqlite3_open(db.string().c_str(), &conn), SQLITE_OK);
    const char* sql =
        "PRAGMA journal_mode=WAL; PRAGMA wal_autocheckpoint=0; "
        "WITH RECURSIVE k(i) AS (SELECT 1 UNION ALL SELECT i + 1 FROM k WHERE i < 15) "
        "INSERT INTO messages (topic_id, timestamp, data) SELECT 1, 2000 + i, x'0011223344556677' FROM k;";
    ASSERT_EQ(sqlite3_exec(conn, sql, nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(conn);
    ASSERT_GT(fs::file_size(db.string() + "-wal"), 0u);
    fs::copy_file(db, crashed);
    fs::copy_file(db.string() + "-wal", crashed.string() + "-wal");
    sqlite3_close(conn);
  }
  const auto before = listing(tmp / "crashed");
  const auto privateCopies = [] {
    int n = 0;
    for (const auto& e : fs::directory_iterator(fs::temp_directory_path()))
      n += e.path().filename().string().rfind("tread-wal-", 0) == 0;
    return n;
  };
  // The copy a killed reader left (its process gone) is removed by the next one; a live process's stays.
  const pid_t gone = ::fork();
  if (gone == 0) ::_exit(0);
  ASSERT_GT(gone, 0);
  ::waitpid(gone, nullptr, 0);
  const fs::path orphan = fs::temp_directory_path() / ("tread-wal-" + std::to_string(gone) + "-test");
  const fs::path alive = fs::temp_directory_path() / ("tread-wal-" + std::to_string(::getpid()) + "-test");
  fs::create_directory(orphan);
  fs::create_directory(alive);
  const int copies_before = privateCopies() - 2;  // without the two just made
  {
    auto bag = BagReader::open((tmp / "crashed").string());
    ASSERT_TRUE(bag) << bag.status().message();
    EXPECT_EQ(countOf(**bag, "/n"), 25);
    BagMessage m;
    int n = 0;
    int64_t last = 0;
    while (*(*bag)->next(m)) {
      ++n;
      last = m.log_time_ns;
    }
    EXPECT_EQ(n, 25) << "10 merged into the file, 15 only in its log";
    EXPECT_EQ(last, 2015);
    EXPECT_EQ(listing(tmp / "crashed"), before) << "no -shm beside the user's file";
  }
  EXPECT_EQ(listing(tmp / "crashed"), before);
  EXPECT_FALSE(fs::exists(orphan)) << "a dead reader's copy";
  EXPECT_TRUE(fs::exists(alive));
  fs::remove(alive);
  EXPECT_EQ(privateCopies(), copies_before) << "the private copy goes with the reader";
}

// What the metadata says and the folder holds may disagree; the bag is read as rosbag2 reads it, and the
// disagreements are notes for a command to show.
TEST(BagReaderTest, AnUnlistedFileANewerVersionAndStaleCountsAreNotedAndReadPast) {
  test::TempDir tmp;
  const fs::path bag = tmp / "bag";
  writeSmallBag(bag, BagStorage::Sqlite3, 4, 4);
  {
    auto clean = BagReader::open(bag.string());
    ASSERT_TRUE(clean) << clean.status().message();
    EXPECT_TRUE((*clean)->notes().empty());
  }
  fs::copy_file(bag / "bag_0.db3", bag / "stray_7.db3");
  std::string meta = test::readBytes(bag / "metadata.yaml");
  // The version, and the topic's count (the first message_count after topics_with_message_count).
  const auto replace = [&](const std::string& from, const std::string& to, size_t after) {
    const size_t at = meta.find(from, after);
    ASSERT_NE(at, std::string::npos) << from;
    meta.replace(at, from.size(), to);
  };
  replace("version: 8", "version: 12", 0);
  replace("message_count: 4", "message_count: 9", meta.find("topics_with_message_count"));
  test::writeBytes(bag / "metadata.yaml", meta);
  auto noted = BagReader::open(bag.string());
  ASSERT_TRUE(noted) << noted.status().message();
  EXPECT_EQ(countOf(**noted, "/n"), 4) << "the listed file only, counted from the data";
  const std::vector<std::string>& notes = (*noted)->notes();
  const auto has = [&](const std::string& text) {
    return std::any_of(notes.begin(), notes.end(),
                       [&](const std::string& n) { return n.find(text) != std::string::npos; });
  };
  EXPECT_TRUE(has("metadata version 12 is newer than the newest tread knows (9)"));
  EXPECT_TRUE(has("stray_7.db3: not in metadata.yaml's files, so not read"));
  EXPECT_TRUE(has("metadata.yaml declares 9 messages on /n, the files hold 4"));
}

TEST(BagReaderTest, FolderWithoutMetadataOrFilesIsBadInput) {
  test::TempDir tmp;
  fs::create_directory(tmp / "bag");
  auto bag = BagReader::open((tmp / "bag").string());
  ASSERT_FALSE(bag);
  EXPECT_EQ(bag.status().code(), StatusCode::BadInput);
  EXPECT_NE(bag.status().message().find("no metadata.yaml"), std::string::npos) << bag.status().message();
}

TEST(BagReaderTest, MissingBagIsNotFound) {
  auto bag = BagReader::open("/nonexistent/bag");
  ASSERT_FALSE(bag);
  EXPECT_EQ(bag.status().code(), StatusCode::NotFound);
}

TEST(BagReaderTest, MetadataListingAMissingFileIsBadInput) {
  TREAD_REQUIRE_SHARED_DATA(kTestBags);
  test::TempDir tmp;
  fs::create_directory(tmp / "bag");
  fs::copy(test::sharedDataDir() / kTestBags / "sqlite3" / "wbag" / "metadata.yaml",
           tmp / "bag" / "metadata.yaml");
  auto bag = BagReader::open((tmp / "bag").string());
  ASSERT_FALSE(bag);
  EXPECT_EQ(bag.status().code(), StatusCode::BadInput);
  EXPECT_NE(bag.status().message().find("wbag_0.db3"), std::string::npos) << bag.status().message();
}

TEST(BagReaderTest, TheBagAPathNamesIsItsFolderOrTheLoneFile) {
  test::TempDir tmp;
  fs::create_directories(tmp / "bag");
  test::writeBytes(tmp / "bag" / "metadata.yaml", "m");
  test::writeBytes(tmp / "bag" / "bag_0.db3", "d");
  test::writeBytes(tmp / "lone.mcap", "m");
  fs::create_symlink(tmp / "bag" / "bag_0.db3", tmp / "link.db3");
  const fs::path folder = fs::canonical(tmp / "bag");
  EXPECT_EQ(bagPathOf((tmp / "bag").string()), folder);
  EXPECT_EQ(bagPathOf((tmp / "bag" / "bag_0.db3").string()), folder) << "a storage file is its bag folder";
  EXPECT_EQ(bagPathOf((tmp / "link.db3").string()), folder) << "through a link, the target's folder";
  EXPECT_EQ(bagPathOf((tmp / "lone.mcap").string()), fs::canonical(tmp / "lone.mcap"));
  EXPECT_TRUE(bagPathOf("relative/none").is_absolute());
}

TEST(BagReaderTest, MetadataListingAFileOutsideTheBagFolderIsBadInput) {
  TREAD_REQUIRE_SHARED_DATA(kTestBags);
  test::TempDir tmp;
  const fs::path shared = test::sharedDataDir() / kTestBags / "sqlite3" / "wbag";
  fs::create_directories(tmp / "bag");
  fs::create_directories(tmp / "other");
  fs::copy_file(shared / "wbag_0.db3", tmp / "other" / "wbag_0.db3");
  std::string meta = test::readBytes(shared / "metadata.yaml");
  for (const std::string& outside :
       {std::string("../other/wbag_0.db3"), (tmp / "other" / "wbag_0.db3").string()}) {
    std::string m = meta;
    for (size_t at = m.find("wbag_0.db3"); at != std::string::npos;
         at = m.find("wbag_0.db3", at + outside.size()))
      m.replace(at, 10, outside);
    test::writeBytes(tmp / "bag" / "metadata.yaml", m);
    auto bag = BagReader::open((tmp / "bag").string());
    ASSERT_FALSE(bag) << outside;
    EXPECT_EQ(bag.status().code(), StatusCode::BadInput);
    EXPECT_NE(bag.status().message().find("lists " + outside + ", which lies outside the bag folder"),
              std::string::npos)
        << bag.status().message();
  }
  // rosbag2 before metadata version 4 put the path given to -o in front: when the folder holds a file of that
  // name, that file is the one meant (a moved bag, or one recorded with an absolute or ".." output path).
  for (const char* f : {"wbag_0.db3", "wbag_1.db3", "wbag_2.db3", "wbag_3.db3", "wbag_4.db3"})
    fs::copy_file(shared / f, tmp / "bag" / f);
  for (const std::string& legacy : {std::string("/recorded/elsewhere/wbag_0.db3"),
                                    std::string("../bag/wbag_0.db3"), std::string("../other/wbag_0.db3")}) {
    std::string m = meta;
    m.replace(m.find("wbag_0.db3"), 10, legacy);
    test::writeBytes(tmp / "bag" / "metadata.yaml", m);
    auto bag = BagReader::open((tmp / "bag").string());
    EXPECT_TRUE(bag) << legacy << ": " << bag.status().message();
  }
}

TEST(BagReaderTest, MetadataListingAFileTwiceIsBadInput) {
  TREAD_REQUIRE_SHARED_DATA(kTestBags);
  test::TempDir tmp;
  const fs::path shared = test::sharedDataDir() / kTestBags / "sqlite3" / "wbag";
  fs::create_directories(tmp / "bag");
  for (const char* f : {"wbag_0.db3", "wbag_1.db3", "wbag_2.db3"}) fs::copy_file(shared / f, tmp / "bag" / f);
  std::string meta = test::readBytes(shared / "metadata.yaml");
  const std::string entry = "    - wbag_0.db3\n";
  const size_t at = meta.find(entry);
  ASSERT_NE(at, std::string::npos) << meta;
  meta.insert(at, entry);
  test::writeBytes(tmp / "bag" / "metadata.yaml", meta);
  auto bag = BagReader::open((tmp / "bag").string());
  ASSERT_FALSE(bag);
  EXPECT_EQ(bag.status().code(), StatusCode::BadInput);
  EXPECT_NE(bag.status().message().find("lists wbag_0.db3 twice"), std::string::npos)
      << bag.status().message();
}

TEST(BagReaderTest, MalformedMetadataIsBadInputNamingTheLine) {
  test::TempDir tmp;
  fs::create_directory(tmp / "bag");
  std::ofstream(tmp / "bag" / "metadata.yaml") << "rosbag2_bagfile_information:\n  version: [4\n";
  auto bag = BagReader::open((tmp / "bag").string());
  ASSERT_FALSE(bag);
  EXPECT_EQ(bag.status().code(), StatusCode::BadInput);
  EXPECT_NE(bag.status().message().find("metadata.yaml:"), std::string::npos) << bag.status().message();
}

/// Opens and reads a damaged bag to the end: the only acceptable failure is a BadInput status.
Status openAndDrain(const std::string& path) {
  auto bag = BagReader::open(path);
  if (!bag) return bag.status();
  BagMessage m;
  while (true) {
    auto got = (*bag)->next(m);
    if (!got) return got.status();
    if (!*got) return Status::ok();
  }
}

TEST(BagReaderTest, TruncatedSqliteFileIsBadInput) {
  TREAD_REQUIRE_SHARED_DATA(kTestBags);
  test::TempDir tmp;
  const auto full = slurp(test::sharedDataDir() / kTestBags / "sqlite3" / "wbag" / "wbag_0.db3");
  for (size_t cut : {size_t{0}, size_t{50}, size_t{4096}, full.size() / 2, full.size() - 4096}) {
    const fs::path p = tmp / ("cut" + std::to_string(cut) + ".db3");
    spit(p, std::vector<uint8_t>(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(cut)));
    const Status s = openAndDrain(p.string());
    ASSERT_FALSE(s) << "cut at " << cut;
    EXPECT_EQ(s.code(), StatusCode::BadInput) << s.message();
    EXPECT_NE(s.message().find(p.string()), std::string::npos) << s.message();
  }
}

TEST(BagReaderTest, GarbageDb3IsBadInput) {
  test::TempDir tmp;
  spit(tmp / "x.db3", std::vector<uint8_t>(8192, 0xAB));
  const Status s = openAndDrain((tmp / "x.db3").string());
  ASSERT_FALSE(s);
  EXPECT_EQ(s.code(), StatusCode::BadInput);
}

TEST(BagReaderTest, TruncatedMcapIsBadInputAtEveryCut) {
  TREAD_REQUIRE_SHARED_DATA(kTestBags);
  test::TempDir tmp;
  for (const std::string name : {"talker/talker.mcap", "cdr_test/cdr_test_0.mcap"}) {
    const auto full = slurp(test::sharedDataDir() / kTestBags / "mcap" / name);
    ASSERT_GT(full.size(), 100u);
    const size_t step = std::max<size_t>(1, full.size() / 97);
    for (size_t cut = 0; cut < full.size(); cut += step) {
      const fs::path p = tmp / "cut.mcap";
      spit(p, std::vector<uint8_t>(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(cut)));
      const Status s = openAndDrain(p.string());
      ASSERT_FALSE(s) << name << " cut at " << cut;
      EXPECT_EQ(s.code(), StatusCode::BadInput) << s.message();
    }
  }
}

TEST(BagReaderTest, CorruptMcapBytesAreDetected) {
  TREAD_REQUIRE_SHARED_DATA(kTestBags);
  test::TempDir tmp;
  // cdr_test was written without chunk CRCs but with a summary CRC: damage the summary.
  const auto bytes = slurp(test::sharedDataDir() / kTestBags / "mcap" / "cdr_test" / "cdr_test_0.mcap");
  uint64_t summary_start = 0;
  std::memcpy(&summary_start, bytes.data() + bytes.size() - 8 - 20, sizeof(summary_start));
  ASSERT_GT(summary_start, 0u);
  ASSERT_LT(summary_start + 12, bytes.size());
  auto flipped = bytes;
  flipped[summary_start + 12] ^= 0x5A;
  spit(tmp / "flip.mcap", flipped);
  Status s = openAndDrain((tmp / "flip.mcap").string());
  ASSERT_FALSE(s);
  EXPECT_EQ(s.code(), StatusCode::BadInput);
  EXPECT_NE(s.message().find("summary CRC"), std::string::npos) << s.message();
  // A record length far beyond the file.
  auto longlen = bytes;
  uint64_t header_len = 0;
  std::memcpy(&header_len, longlen.data() + 9, sizeof(header_len));
  const size_t chunk_len_at = 8 + 9 + header_len + 1;  // after magic and Header: the first record's length
  for (int i = 0; i < 8; ++i) longlen[chunk_len_at + i] = 0x7F;
  spit(tmp / "len.mcap", longlen);
  s = openAndDrain((tmp / "len.mcap").string());
  ASSERT_FALSE(s);
  EXPECT_EQ(s.code(), StatusCode::BadInput);
  EXPECT_NE(s.message().find("more than the file holds"), std::string::npos) << s.message();
  // talker's chunks are zstd with CRCs: damage the compressed bytes.
  auto z = slurp(test::sharedDataDir() / kTestBags / "mcap" / "talker" / "talker.mcap");
  for (size_t i = 150; i < 170; ++i) z[i] ^= 0xFF;
  spit(tmp / "z.mcap", z);
  s = openAndDrain((tmp / "z.mcap").string());
  ASSERT_FALSE(s);
  EXPECT_EQ(s.code(), StatusCode::BadInput);
}

TEST(BagReaderTest, FlippedPayloadByteInAnUncompressedChunkFailsItsCrc) {
  test::TempDir tmp;
  writeSmallBag(tmp / "bag", BagStorage::Mcap, 10, 64);
  auto bytes = slurp(tmp / "bag" / "bag_0.mcap");
  const std::vector<uint8_t> payload(64, 0x11);
  auto it = std::search(bytes.begin(), bytes.end(), payload.begin(), payload.end());
  ASSERT_NE(it, bytes.end());
  *(it + 10) = 0x12;
  spit(tmp / "bag" / "bag_0.mcap", bytes);
  const Status s = openAndDrain((tmp / "bag").string());
  ASSERT_FALSE(s);
  EXPECT_EQ(s.code(), StatusCode::BadInput);
  EXPECT_NE(s.message().find("CRC"), std::string::npos) << s.message();
}

// Found by fuzz/fuzz_bag_mcap (fuzz/regressions/bag_mcap/): a 7 KB file whose zstd chunk claimed 1.6 GB made
// the reader allocate and clear 1.6 GB before decompressing. A declared size the compressed bytes cannot
// produce is now bad input before anything is allocated.
TEST(BagReaderTest, ChunkClaimingMoreThanItsBytesCanHoldIsBadInputBeforeAllocating) {
  test::TempDir tmp;
  for (const std::string compression : {"zstd", "lz4"}) {
    const fs::path bag = tmp / compression;
    {
      auto w = BagWriter::create(bag.string(), BagStorage::Mcap, compression);
      ASSERT_TRUE(w) << w.status().message();
      BagTopic topic;
      topic.name = "/n";
      topic.type = "std_msgs/msg/Int32";
      ASSERT_TRUE((*w)->addTopic(topic));
      ASSERT_TRUE((*w)->write({"/n", 1000, std::vector<uint8_t>(64, 0x11)}));
      ASSERT_TRUE((*w)->close());
    }
    const fs::path file = bag / (compression + "_0.mcap");
    auto bytes = slurp(file);
    size_t pos = 8;  // after the magic: records of opcode, uint64 length, content
    bool patched = false;
    while (pos + 9 <= bytes.size() && !patched) {
      uint64_t len = 0;
      std::memcpy(&len, bytes.data() + pos + 1, sizeof(len));
      if (bytes[pos] == 0x06) {  // Chunk: start time, end time, then uncompressed_size
        const uint64_t claimed = 3'000'000'000ULL;
        std::memcpy(bytes.data() + pos + 9 + 16, &claimed, sizeof(claimed));
        patched = true;
      }
      pos += 9 + len;
    }
    ASSERT_TRUE(patched) << compression;
    spit(file, bytes);
    const Status s = openAndDrain(bag.string());
    ASSERT_FALSE(s) << compression;
    EXPECT_EQ(s.code(), StatusCode::BadInput) << s.message();
    const char* why = compression == "zstd" ? "decompresses to at most" : "cannot decompress to the";
    EXPECT_NE(s.message().find(why), std::string::npos) << s.message();
  }
}

// Found by fuzz/fuzz_bag_db3: sqlite reports a corrupt file as "out of memory" while counting its messages,
// which the reader took for an I/O error (exit 1). It is bad input naming the file (exit 2). The mutant came
// from rosbag2's multiple_files_2.db3 (one /chatter std_msgs/msg/String topic, 529 messages "test"); the test
// writes such a bag and applies the same corruption (fuzz_make_seeds makes the same file for scripts/test
// --fuzz).
TEST(BagReaderTest, CorruptDb3ThatSqliteReportsAsOutOfMemoryIsBadInput) {
  test::TempDir tmp;
  const fs::path bag = tmp / "chatter";
  ASSERT_TRUE(fuzz::writeNomemSourceBag(bag.string()));
  const fs::path file = bag / "chatter_0.db3";
  ASSERT_TRUE(openAndDrain(file.string())) << "the bag as written reads";
  auto bytes = slurp(file);
  ASSERT_TRUE(fuzz::corruptLikeTheSqliteNomemMutant(bytes));
  spit(file, bytes);
  const Status s = openAndDrain(file.string());
  ASSERT_FALSE(s);
  EXPECT_EQ(s.code(), StatusCode::BadInput) << s.message();
  EXPECT_NE(s.message().find(file.string()), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("out of memory"), std::string::npos)
      << "the corruption must still reach sqlite's SQLITE_NOMEM path: " << s.message();
}

TEST(BagReaderTest, FileThatIsNeitherStorageIsBadInput) {
  test::TempDir tmp;
  std::ofstream(tmp / "notes.txt") << "hello";
  auto bag = BagReader::open((tmp / "notes.txt").string());
  ASSERT_FALSE(bag);
  EXPECT_EQ(bag.status().code(), StatusCode::BadInput);
}

}  // namespace
}  // namespace tread
