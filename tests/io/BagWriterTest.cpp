// BagWriter: db3 <-> MCAP round trips byte for byte, atomic folder creation, MCAP summary records.
#include "tread/io/Bag.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <tuple>

#include "BagRecords.hpp"
#include "TestData.hpp"
#include "tread/io/RosMessages.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;
using Record = test::BagRecord;
using TopicKey = std::tuple<std::string, std::string, std::string, std::string, std::string>;

std::vector<Record> readRecords(const std::string& path) {
  return test::readAllRecords(path);
}

std::map<std::string, TopicKey> topicsOf(const std::string& path) {
  auto bag = BagReader::open(path);
  EXPECT_TRUE(bag) << bag.status().message();
  std::map<std::string, TopicKey> out;
  if (!bag) return out;
  for (const auto& t : (*bag)->topics())
    out[t.name] = {t.type, t.serialization_format, t.offered_qos_profiles, t.type_description_hash,
                   std::to_string(t.message_count)};
  return out;
}

Status copyBag(const std::string& in, const std::string& out, BagStorage storage,
               const std::string& compression) {
  auto r = BagReader::open(in);
  if (!r) return r.status();
  auto w = BagWriter::create(out, storage, compression);
  if (!w) return w.status();
  for (const auto& t : (*r)->topics())
    if (Status s = (*w)->addTopic(t); !s) return s;
  BagMessage m;
  while (true) {
    auto got = (*r)->next(m);
    if (!got) return got.status();
    if (!*got) break;
    if (Status s = (*w)->write(m); !s) return s;
  }
  return (*w)->close();
}

BagTopic topic(const std::string& name, const std::string& type) {
  BagTopic t;
  t.name = name;
  t.type = type;
  t.offered_qos_profiles = "- history: 3\n  depth: 0";
  return t;
}

TEST(BagWriterTest, Db3ToMcapToDb3IsByteExactForEveryCompression) {
  TREAD_REQUIRE_SHARED_DATA("turboslam-tilted-rplidar");
  TREAD_REQUIRE_SHARED_DATA("rosbag2-test-bags");
#ifdef TREAD_SANITIZE_BUILD
  const std::vector<std::string> sources = {"rosbag2-test-bags/sqlite3/talker"};
#else
  const std::vector<std::string> sources = {"turboslam-tilted-rplidar/lidar_imu_servo_ultrasonic",
                                            "rosbag2-test-bags/sqlite3/talker",
                                            "rosbag2-test-bags/sqlite3/wbag"};
#endif
  for (const auto& src_rel : sources) {
    const std::string src = (test::sharedDataDir() / src_rel).string();
    const auto want = readRecords(src);
    const auto want_topics = topicsOf(src);
    ASSERT_FALSE(want.empty());
    for (const std::string compression : {"none", "lz4", "zstd"}) {
      SCOPED_TRACE(src_rel + " " + compression);
      test::TempDir tmp;
      ASSERT_TRUE(copyBag(src, (tmp / "m").string(), BagStorage::Mcap, compression));
      ASSERT_TRUE(copyBag((tmp / "m").string(), (tmp / "d").string(), BagStorage::Sqlite3, ""));
      EXPECT_EQ(readRecords((tmp / "m").string()), want);
      EXPECT_EQ(readRecords((tmp / "d").string()), want);
      EXPECT_EQ(topicsOf((tmp / "m").string()), want_topics);
      EXPECT_EQ(topicsOf((tmp / "d").string()), want_topics);
    }
  }
}

TEST(BagWriterTest, MessageDefinitionsSurviveConversion) {
  TREAD_REQUIRE_SHARED_DATA("rosbag2-test-bags");
  const std::string src = (test::sharedDataDir() / "rosbag2-test-bags/mcap/cdr_test").string();
  test::TempDir tmp;
  ASSERT_TRUE(copyBag(src, (tmp / "d").string(), BagStorage::Sqlite3, ""));
  ASSERT_TRUE(copyBag((tmp / "d").string(), (tmp / "m").string(), BagStorage::Mcap, "zstd"));
  auto a = BagReader::open(src);
  auto b = BagReader::open((tmp / "m").string());
  ASSERT_TRUE(a && b);
  ASSERT_EQ((*a)->topics().size(), (*b)->topics().size());
  for (size_t i = 0; i < (*a)->topics().size(); ++i) {
    EXPECT_FALSE((*a)->topics()[i].message_definition.empty());
    EXPECT_EQ((*a)->topics()[i].message_definition, (*b)->topics()[i].message_definition);
    EXPECT_EQ((*a)->topics()[i].definition_encoding, (*b)->topics()[i].definition_encoding);
  }
}

TEST(BagWriterTest, WrittenBagHasRosbag2LayoutAndMetadata) {
  test::TempDir tmp;
  for (const auto storage : {BagStorage::Sqlite3, BagStorage::Mcap}) {
    const std::string name = storage == BagStorage::Mcap ? "m" : "d";
    auto w = BagWriter::create((tmp / name).string(), storage, "zstd");
    ASSERT_TRUE(w) << w.status().message();
    ASSERT_TRUE((*w)->addTopic(topic("/servo", ros_types::kInt32)));
    ASSERT_TRUE((*w)->addTopic(topic("/unused", ros_types::kImu)));
    for (int i = 0; i < 5; ++i)
      ASSERT_TRUE((*w)->write({"/servo", 2'000'000'000LL + i * 1000, encodeInt32(70 + i)}));
    (*w)->setCustomData({{"tread.input", "/bags/drive 1"}, {"tread.method", "svdd"}});
    ASSERT_TRUE((*w)->close());
    EXPECT_TRUE(fs::exists(tmp / name / "metadata.yaml"));
    EXPECT_TRUE(fs::exists(tmp / name / (name + (storage == BagStorage::Mcap ? "_0.mcap" : "_0.db3"))));
    auto r = BagReader::open((tmp / name).string());
    ASSERT_TRUE(r) << r.status().message();
    EXPECT_EQ((*r)->metadataVersion(), 8);
    EXPECT_FALSE((*r)->reindexed());
    ASSERT_EQ((*r)->topics().size(), 2u);
    EXPECT_EQ((*r)->topics()[0].message_count, 5);
    EXPECT_EQ((*r)->topics()[1].message_count, 0);
    EXPECT_EQ((*r)->customData(),
              (BagCustomData{{"tread.input", "/bags/drive 1"}, {"tread.method", "svdd"}}));
    BagMessage m;
    ASSERT_TRUE(*(*r)->next(m));
    EXPECT_EQ(*decodeInt32(m.data), 70);
    EXPECT_EQ(m.log_time_ns, 2'000'000'000LL);
  }
}

TEST(BagWriterTest, RefusesAnExistingPath) {
  test::TempDir tmp;
  fs::create_directory(tmp / "bag");
  auto w = BagWriter::create((tmp / "bag").string(), BagStorage::Sqlite3);
  ASSERT_FALSE(w);
  EXPECT_EQ(w.status().code(), StatusCode::BadInput);
  EXPECT_NE(w.status().message().find("already exists"), std::string::npos);
}

TEST(BagWriterTest, RefusesAFolderNameThatIsNotUtf8) {
  // metadata.yaml names the storage file after the folder; a Latin-1 name would make a bag nothing opens.
  test::TempDir tmp;
  auto w = BagWriter::create((tmp / "caf\xe9").string(), BagStorage::Mcap);
  ASSERT_FALSE(w);
  EXPECT_EQ(w.status().code(), StatusCode::BadInput);
  EXPECT_NE(w.status().message().find("must be UTF-8"), std::string::npos) << w.status().message();
  EXPECT_TRUE(fs::is_empty(tmp.path()));
  // A UTF-8 name is a name like any other.
  auto ok = BagWriter::create((tmp / "caf\xc3\xa9").string(), BagStorage::Mcap);
  ASSERT_TRUE(ok) << ok.status().message();
  EXPECT_TRUE((*ok)->close());
  EXPECT_TRUE(BagReader::open((tmp / "caf\xc3\xa9").string()));
}

// metadata.yaml is UTF-8 text; custom data that is not would make a bag the readers refuse.
TEST(BagWriterTest, CustomDataThatIsNotUtf8IsRefusedOnCloseAndNothingIsLeft) {
  test::TempDir tmp;
  auto w = BagWriter::create((tmp / "bag").string(), BagStorage::Mcap);
  ASSERT_TRUE(w);
  (*w)->setCustomData({{"tread.input", "/bags/caf\xe9"}});
  const Status s = (*w)->close();
  EXPECT_EQ(s.code(), StatusCode::BadInput);
  EXPECT_NE(s.message().find("custom_data 'tread.input' is not valid UTF-8"), std::string::npos)
      << s.message();
  w->reset();
  EXPECT_TRUE(fs::is_empty(tmp.path()));
}

TEST(BagWriterTest, UnclosedWriterLeavesNothingBehind) {
  test::TempDir tmp;
  for (const auto storage : {BagStorage::Sqlite3, BagStorage::Mcap}) {
    {
      auto w = BagWriter::create((tmp / "bag").string(), storage);
      ASSERT_TRUE(w);
      ASSERT_TRUE((*w)->addTopic(topic("/servo", ros_types::kInt32)));
      ASSERT_TRUE((*w)->write({"/servo", 1, encodeInt32(1)}));
      EXPECT_FALSE(fs::exists(tmp / "bag"));  // nothing at the target until close()
    }
    EXPECT_TRUE(fs::is_empty(tmp.path())) << "temporary folder left behind";
  }
}

TEST(BagWriterTest, WriteToUndeclaredTopicIsBadInput) {
  test::TempDir tmp;
  auto w = BagWriter::create((tmp / "bag").string(), BagStorage::Mcap, "lz4");
  ASSERT_TRUE(w);
  const Status s = (*w)->write({"/nope", 1, encodeInt32(1)});
  EXPECT_EQ(s.code(), StatusCode::BadInput);
}

TEST(BagWriterTest, UnknownCompressionIsRejected) {
  test::TempDir tmp;
  auto w = BagWriter::create((tmp / "bag").string(), BagStorage::Mcap, "brotli");
  ASSERT_FALSE(w);
  EXPECT_EQ(w.status().code(), StatusCode::Unsupported);
  EXPECT_TRUE(fs::is_empty(tmp.path()));
}

template <typename T>
T le(const std::vector<uint8_t>& b, size_t at) {
  T v;
  std::memcpy(&v, b.data() + at, sizeof(T));
  return v;
}

TEST(BagWriterTest, McapHasChunksMessageIndexesAndASummaryWithStatistics) {
  test::TempDir tmp;
  auto w = BagWriter::create((tmp / "bag").string(), BagStorage::Mcap, "lz4");
  ASSERT_TRUE(w);
  ASSERT_TRUE((*w)->addTopic(topic("/a", ros_types::kInt32)));
  ASSERT_TRUE((*w)->addTopic(topic("/b", ros_types::kInt32)));
  // Enough data for several chunks.
  std::vector<uint8_t> big(100'000, 7);
  for (int i = 0; i < 20; ++i) ASSERT_TRUE((*w)->write({i % 2 ? "/a" : "/b", 100 + i, big}));
  ASSERT_TRUE((*w)->close());
  std::ifstream in(tmp / "bag" / "bag_0.mcap", std::ios::binary);
  const std::vector<uint8_t> f{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  ASSERT_GT(f.size(), 100u);
  // Walk the records linearly and count them by opcode.
  std::map<int, int> ops;
  size_t pos = 8;
  uint64_t stats_messages = 0;
  uint32_t stats_chunks = 0;
  while (pos + 9 <= f.size() - 8) {
    const uint8_t op = f[pos];
    const auto len = le<uint64_t>(f, pos + 1);
    ops[op]++;
    if (op == 0x0B) {
      stats_messages = le<uint64_t>(f, pos + 9);
      stats_chunks = le<uint32_t>(f, pos + 9 + 8 + 2 + 4 + 4 + 4);
    }
    pos += 9 + len;
    if (op == 0x02) break;
  }
  EXPECT_EQ(pos, f.size() - 8);
  EXPECT_EQ(ops[0x01], 1);          // Header
  EXPECT_GE(ops[0x06], 2);          // Chunks
  EXPECT_EQ(ops[0x08], ops[0x06]);  // a Chunk Index per chunk
  EXPECT_GE(ops[0x07], ops[0x06]);  // Message Indexes after each chunk
  EXPECT_EQ(ops[0x0F], 1);          // DataEnd
  EXPECT_EQ(ops[0x03], 1);          // Schema in the summary (the data-section copy is inside a chunk)
  EXPECT_EQ(ops[0x04], 2);          // Channels in the summary
  EXPECT_EQ(ops[0x0B], 1);          // Statistics
  EXPECT_EQ(ops[0x0E], 4);          // Summary Offsets: schema, channel, statistics, chunk index groups
  EXPECT_EQ(ops[0x02], 1);          // Footer
  EXPECT_EQ(stats_messages, 20u);
  EXPECT_EQ(static_cast<int>(stats_chunks), ops[0x06]);
  EXPECT_EQ(readRecords((tmp / "bag").string()).size(), 20u);
}

}  // namespace
}  // namespace tread
