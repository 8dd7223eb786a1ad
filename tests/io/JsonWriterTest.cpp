#include "tread/io/JsonWriter.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

namespace tread {
namespace {

TEST(JsonWriter, NestsObjectsAndArraysWithCommas) {
  JsonWriter j;
  j.beginObject().field("a", 1).key("b").beginArray().value(true).value("x").null().endArray();
  j.key("c").beginObject().field("d", 0.5).endObject().endObject();
  EXPECT_EQ(j.str(), R"({"a":1,"b":[true,"x",null],"c":{"d":0.5}})");
}

TEST(JsonWriter, EscapesQuotesBackslashesAndControlCharacters) {
  EXPECT_EQ(JsonWriter::quote("q\"dir/p.tbt"), R"("q\"dir/p.tbt")");
  EXPECT_EQ(JsonWriter::quote("a\\b"), R"("a\\b")");
  EXPECT_EQ(JsonWriter::quote("l1\nl2\t\x01"), R"("l1\nl2\t\u0001")");
  EXPECT_EQ(JsonWriter::quote("\xc3\xa9"), "\"\xc3\xa9\"");  // UTF-8 passes through
}

TEST(JsonWriter, BytesThatAreNotUtf8BecomeTheReplacementCharacter) {
  // A path in Latin-1 ("caf\xe9"), a lone continuation byte, a truncated sequence; well-formed UTF-8 (e
  // acute, a euro sign) passes through as it is.
  EXPECT_EQ(JsonWriter::quote("caf\xe9/x"), "\"caf\\ufffd/x\"");
  EXPECT_EQ(JsonWriter::quote("\x80"
                              "a\xe2\x82"),
            "\"\\ufffda\\ufffd\\ufffd\"");
  EXPECT_EQ(JsonWriter::quote("caf\xc3\xa9 \xe2\x82\xac"), "\"caf\xc3\xa9 \xe2\x82\xac\"");
}

TEST(JsonWriter, NonFiniteNumbersAreNull) {
  JsonWriter j;
  j.beginArray()
      .value(std::numeric_limits<double>::quiet_NaN())
      .value(std::numeric_limits<double>::infinity())
      .value(1e-300)
      .value(int64_t{-7})
      .endArray();
  EXPECT_EQ(j.str(), "[null,null,1e-300,-7]");
}

TEST(JsonWriter, UnsignedValuesKeepAllSixtyFourBits) {
  JsonWriter j;
  j.beginArray().value(std::numeric_limits<size_t>::max()).value(size_t{3}).endArray();
  EXPECT_EQ(j.str(), "[18446744073709551615,3]");
}

TEST(JsonWriter, MisuseIsALogicError) {
  JsonWriter a;
  EXPECT_THROW(a.key("x"), std::logic_error);
  JsonWriter b;
  b.beginObject();
  EXPECT_THROW(b.value(1), std::logic_error);  // a value without a key
  EXPECT_THROW((void)b.str(), std::logic_error);
  JsonWriter c;
  c.beginArray();
  EXPECT_THROW(c.endObject(), std::logic_error);
}

}  // namespace
}  // namespace tread
