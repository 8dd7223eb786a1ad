#include "tread/core/Utf8.hpp"

#include <string>

#include <gtest/gtest.h>

namespace tread {
namespace {

TEST(Utf8, AcceptsAsciiAndEachSequenceLength) {
  EXPECT_TRUE(isValidUtf8(""));
  EXPECT_TRUE(isValidUtf8("sensor_msgs/msg/LaserScan"));
  EXPECT_TRUE(isValidUtf8("\xC3\xA9"));          // U+00E9
  EXPECT_TRUE(isValidUtf8("\xE2\x82\xAC"));      // U+20AC
  EXPECT_TRUE(isValidUtf8("\xF0\x9F\x99\x82"));  // U+1F642
  EXPECT_TRUE(isValidUtf8("\xF4\x8F\xBF\xBF"));  // U+10FFFF, the last code point
  EXPECT_TRUE(isValidUtf8("\xED\x9F\xBF"));      // U+D7FF, just below the surrogates
}

TEST(Utf8, RefusesStrayTruncatedOverlongSurrogateAndTooLarge) {
  EXPECT_FALSE(isValidUtf8("sensor_\xEDmsgs"));   // a lead byte followed by ASCII (the fuzzer's input)
  EXPECT_FALSE(isValidUtf8("\x80"));              // a continuation byte without a lead
  EXPECT_FALSE(isValidUtf8("\xE2\x82"));          // cut short at the end
  EXPECT_FALSE(isValidUtf8("\xC0\xAF"));          // overlong '/'
  EXPECT_FALSE(isValidUtf8("\xE0\x80\xAF"));      // overlong '/', three bytes
  EXPECT_FALSE(isValidUtf8("\xF0\x80\x80\xAF"));  // overlong '/', four bytes
  EXPECT_FALSE(isValidUtf8("\xED\xA0\x80"));      // U+D800, a surrogate
  EXPECT_FALSE(isValidUtf8("\xF4\x90\x80\x80"));  // U+110000
  EXPECT_FALSE(isValidUtf8("\xFF"));
}

TEST(Utf8, SequenceLengthAtEachByte) {
  const std::string_view s = "a\xc3\xa9\xe2\x82\xac\xf0\x9f\x98\x80\xff";
  EXPECT_EQ(utf8SequenceLength(s, 0), 1u);
  EXPECT_EQ(utf8SequenceLength(s, 1), 2u);
  EXPECT_EQ(utf8SequenceLength(s, 2), 0u) << "a continuation byte starts nothing";
  EXPECT_EQ(utf8SequenceLength(s, 3), 3u);
  EXPECT_EQ(utf8SequenceLength(s, 6), 4u);
  EXPECT_EQ(utf8SequenceLength(s, 10), 0u);
  EXPECT_EQ(utf8SequenceLength(s, 11), 0u) << "past the end";
  EXPECT_EQ(utf8SequenceLength("\xe2\x82", 0), 0u) << "cut short";
}

}  // namespace
}  // namespace tread
