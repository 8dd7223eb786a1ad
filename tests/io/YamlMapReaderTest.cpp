// YamlMapReader, the strict reader over yaml-cpp behind every YAML file tread reads: the integer readers, and
// loadYamlFile on a file that is not text.
#include "tread/yaml/YamlMapReader.hpp"

#include <cstdint>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "TestData.hpp"

namespace tread {
namespace {

TEST(YamlMapReader, SixtyFourBitIntegersAreReadExactlyAndOutOfRangeValuesAreRefusedByKey) {
  // 2^53 + 1 does not survive a double; a size or a count must.
  YamlMapReader r(YAML::Load("big: 9007199254740993\nneg: -5\nfrac: 2.5\n"), "m.yaml");
  EXPECT_EQ(r.getInt64("big", 0, 0, INT64_MAX), int64_t{9007199254740993});
  EXPECT_TRUE(r.status().isOk());
  EXPECT_EQ(r.getInt64("absent", 7, 0, 10), 7);
  EXPECT_EQ(r.getInt64("neg", 3, 0, 10), 3) << "the fallback on error";
  ASSERT_FALSE(r.status().isOk());
  EXPECT_NE(r.status().message().find("neg"), std::string::npos) << r.status().message();
  EXPECT_NE(r.status().message().find("m.yaml"), std::string::npos) << r.status().message();
  YamlMapReader fraction(YAML::Load("frac: 2.5\n"), "m.yaml");
  fraction.getInt64("frac", 0, 0, 10);
  EXPECT_NE(fraction.status().message().find("frac"), std::string::npos) << fraction.status().message();
}

TEST(YamlMapReader, ARequiredIntegerIsReadAndItsAbsenceNamed) {
  YamlMapReader r(YAML::Load("bytes: 4294967296\n"), "boundary.yaml");
  EXPECT_EQ(r.requireInt64("bytes", 0, INT64_MAX), int64_t{4294967296});
  EXPECT_TRUE(r.status().isOk());
  EXPECT_EQ(r.requireInt64("crc32", 0, UINT32_MAX), 0);
  ASSERT_FALSE(r.status().isOk());
  EXPECT_NE(r.status().message().find("crc32"), std::string::npos) << r.status().message();
  EXPECT_NE(r.status().message().find("missing"), std::string::npos) << r.status().message();
}

TEST(YamlMapReader, AKeyGivenTwiceIsRefusedAtItsSecondLine) {
  // yaml-cpp keeps both and answers with the first; the second, the one a user's edit added, would be lost.
  YamlMapReader r(YAML::Load("name: a\nsize: 2\nname: b\n"), "robot.yaml");
  (void)r.getString("name", "");
  (void)r.getInt("size", 0);
  const Status s = r.finish();
  EXPECT_EQ(s.code(), StatusCode::BadInput);
  EXPECT_NE(s.message().find("robot.yaml"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("line 3"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("key 'name' appears twice"), std::string::npos) << s.message();
  YamlMapReader nested(YAML::Load("mount: {x: 1, x: 2}\n"), "s.yaml");
  YamlMapReader mount = nested.childReader("mount");
  (void)mount.getDouble("x", 0.0);
  EXPECT_NE(mount.finish().message().find("key 'mount.x' appears twice"), std::string::npos)
      << mount.finish().message();
}

// yaml-cpp marks an empty value at the next token, the next key's line; the message names the key's line.
TEST(YamlMapReader, AnEmptyValueIsNamedAtItsKeysLine) {
  YamlMapReader r(YAML::Load("name: a\nmax_speed:\nsize: 2\n"), "robot.yaml");
  (void)r.getDouble("max_speed", 0.0);
  EXPECT_NE(r.status().message().find("robot.yaml: line 2: key 'max_speed' must be a number"),
            std::string::npos)
      << r.status().message();
  YamlMapReader text(YAML::Load("name:\n\n\nsize: 2\n"), "robot.yaml");
  (void)text.requireInt64("size", 0, 10);
  (void)text.getInt("name", 0);
  EXPECT_NE(text.status().message().find("line 1: key 'name'"), std::string::npos) << text.status().message();
}

TEST(YamlMapReader, UnsignedIntegersTakeTheWholeRangeAndRefuseASign) {
  YamlMapReader r(YAML::Load("seed: 18446744073709551615\n"), "m.yaml");
  EXPECT_EQ(r.getUint64("seed", 1), UINT64_MAX);
  EXPECT_TRUE(r.finish().isOk());
  YamlMapReader negative(YAML::Load("seed: -1\n"), "m.yaml");
  EXPECT_EQ(negative.getUint64("seed", 1), 1u) << "not wrapped to 2^64 - 1";
  EXPECT_NE(negative.status().message().find("seed"), std::string::npos) << negative.status().message();
}

TEST(YamlMapReader, ABinaryFileIsNotYamlTextAndItsMessageHoldsNoNulByte) {
  test::TempDir dir;
  const std::string bytes("TBT1\0\0\x05key: \"\\0\"\n", 17);
  test::writeBytes(dir / "table.tbt", bytes);
  auto node = loadYamlFile((dir / "table.tbt").string());
  ASSERT_FALSE(node);
  EXPECT_EQ(node.status().code(), StatusCode::BadInput);
  const std::string m = node.status().message();
  EXPECT_NE(m.find("table.tbt: not a YAML text file (a NUL byte at offset 4)"), std::string::npos) << m;
  EXPECT_EQ(m.find('\0'), std::string::npos);
}

}  // namespace
}  // namespace tread
