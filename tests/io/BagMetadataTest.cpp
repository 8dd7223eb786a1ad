// metadata.yaml's reader and writer (io/src/BagMetadata.hpp, private to io): what bag convert writes reads
// back to the same values, and text YAML cannot carry is refused by name.
#include "BagMetadata.hpp"

#include <gtest/gtest.h>

#include <string>

#include "TestData.hpp"

namespace tread {
namespace {

BagMetadata scanBagMetadata() {
  BagMetadata m;
  m.version = 8;
  m.storage_identifier = "sqlite3";
  m.relative_file_paths = {"bag_0.db3"};
  m.message_count = 3;
  BagTopic scan;
  scan.name = "/scan";
  scan.type = "sensor_msgs/msg/LaserScan";
  scan.message_count = 3;
  m.topics.push_back(scan);
  return m;
}

Expected<BagMetadata> readBack(const test::TempDir& tmp, const std::string& text) {
  const std::string path = (tmp / "metadata.yaml").string();
  test::writeBytes(path, text);
  return readBagMetadata(path);
}

TEST(BagMetadataTest, RendersPlainTextAsRosbag2WritesIt) {
  const std::string text = renderBagMetadata(scanBagMetadata());
  EXPECT_NE(text.find("type: sensor_msgs/msg/LaserScan\n"), std::string::npos) << text;
  EXPECT_NE(text.find("name: /scan\n"), std::string::npos) << text;
  EXPECT_NE(text.find("storage_identifier: sqlite3\n"), std::string::npos) << text;
}

// A fuzzer's find: yaml-cpp wrote "cdr\r" as a plain scalar, and its reader took the \r for a line break.
TEST(BagMetadataTest, TextWithControlCharactersReadsBackEqual) {
  test::TempDir tmp;
  BagMetadata m = scanBagMetadata();
  m.topics[0].serialization_format = "cdr\r\r";
  m.topics[0].name = "/scan\tleft";
  m.topics[0].type = "sensor_msgs/msg/LaserScan\r";
  m.relative_file_paths = {"bag\r_0.db3"};
  const std::string text = renderBagMetadata(m);
  auto back = readBack(tmp, text);
  ASSERT_TRUE(back) << back.status().message();
  ASSERT_EQ(back->topics.size(), 1u);
  EXPECT_EQ(back->topics[0].serialization_format, "cdr\r\r");
  EXPECT_EQ(back->topics[0].name, "/scan\tleft");
  EXPECT_EQ(back->topics[0].type, "sensor_msgs/msg/LaserScan\r");
  EXPECT_EQ(back->relative_file_paths, std::vector<std::string>{"bag\r_0.db3"});
  EXPECT_EQ(renderBagMetadata(*back), text);
}

// Another: a byte that is not UTF-8 read as it is, then written by yaml-cpp's emitter as U+FFFD.
TEST(BagMetadataTest, AStringThatIsNotUtf8IsBadInputNamingTheFileAndKey) {
  test::TempDir tmp;
  std::string text = renderBagMetadata(scanBagMetadata());
  text.replace(text.find("sensor_msgs"), 7, "sensor_\xED");
  auto m = readBack(tmp, text);
  ASSERT_FALSE(m);
  EXPECT_EQ(m.status().code(), StatusCode::BadInput);
  const std::string msg = m.status().message();
  EXPECT_NE(msg.find((tmp / "metadata.yaml").string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("'type' is not valid UTF-8"), std::string::npos) << msg;

  text = renderBagMetadata(scanBagMetadata());
  text.replace(text.find("bag_0.db3"), 3, "b\xC0\xAF");  // an overlong '/': a path that would change
  m = readBack(tmp, text);
  ASSERT_FALSE(m);
  EXPECT_NE(m.status().message().find("'relative_file_paths' is not valid UTF-8"), std::string::npos)
      << m.status().message();
}

// custom_data (rosbag2 metadata version >= 6, a map of strings): empty is `~`, as rosbag2 writes it; pairs
// read back equal, whatever their text.
TEST(BagMetadataTest, CustomDataReadsBackEqualAndEmptyIsNull) {
  test::TempDir tmp;
  const std::string plain = renderBagMetadata(scanBagMetadata());
  EXPECT_NE(plain.find("custom_data: ~\n"), std::string::npos) << plain;
  auto none = readBack(tmp, plain);
  ASSERT_TRUE(none) << none.status().message();
  EXPECT_TRUE(none->custom_data.empty());

  BagMetadata m = scanBagMetadata();
  m.custom_data = {{"tread.input", "/data/bags/drive 1"}, {"tread.method", "svdd"}, {"note", "a: b\tc"}};
  const std::string text = renderBagMetadata(m);
  auto back = readBack(tmp, text);
  ASSERT_TRUE(back) << back.status().message();
  EXPECT_EQ(back->custom_data, m.custom_data);
  EXPECT_EQ(renderBagMetadata(*back), text);
}

// As rosbag2 reads it (rosbag2_storage's yaml.hpp): an empty value is "", the first of a key given twice
// counts, a scalar is no data, and before version 6 the key is not read at all; a sequence or a nested entry
// is refused, naming the file.
TEST(BagMetadataTest, CustomDataIsReadAsRosbag2ReadsIt) {
  test::TempDir tmp;
  const std::string plain = renderBagMetadata(scanBagMetadata());
  const auto with = [&](const std::string& value, const std::string& version = "8") {
    std::string text = plain;
    text.replace(text.find("custom_data: ~"), 14, "custom_data: " + value);
    text.replace(text.find("version: 8"), 10, "version: " + version);
    return readBack(tmp, text);
  };
  auto m = with("{a: ~, b: 1, b: 2}");
  ASSERT_TRUE(m) << m.status().message();
  EXPECT_EQ(m->custom_data, (BagCustomData{{"a", ""}, {"b", "1"}}));
  m = with("just text");
  ASSERT_TRUE(m) << m.status().message();
  EXPECT_TRUE(m->custom_data.empty());
  m = with("{a: b}", "5");
  ASSERT_TRUE(m) << m.status().message();
  EXPECT_TRUE(m->custom_data.empty());
  for (const auto& [value, says] :
       {std::pair{"[a, b]", "'custom_data' is not a map"},
        std::pair{"{a: [1, 2]}", "custom_data holds an entry that is not a string pair"}}) {
    auto bad = with(value);
    ASSERT_FALSE(bad) << value;
    EXPECT_EQ(bad.status().code(), StatusCode::BadInput);
    EXPECT_NE(bad.status().message().find((tmp / "metadata.yaml").string()), std::string::npos);
    EXPECT_NE(bad.status().message().find(says), std::string::npos) << bad.status().message();
  }
}

}  // namespace
}  // namespace tread
