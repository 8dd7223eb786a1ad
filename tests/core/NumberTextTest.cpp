#include "tread/core/NumberText.hpp"

#include <cstdlib>

#include <gtest/gtest.h>

namespace tread {
namespace {

TEST(NumberText, RoundTripTextReadsBackExactlyAndStaysShort) {
  for (double v : {0.1, 1.0 / 3.0, -2.0862138271331787, 1e-300, 4294967296.0, 0.0}) {
    const std::string t = roundTripText(v);
    EXPECT_EQ(std::strtod(t.c_str(), nullptr), v) << t;
  }
  EXPECT_EQ(roundTripText(0.1), "0.1");
  EXPECT_EQ(roundTripText(3.0), "3");
}

TEST(NumberText, MessageTextHasNineSignificantDigits) {
  EXPECT_EQ(messageText(1.0 / 3.0), "0.333333333");
  EXPECT_EQ(messageText(0.05), "0.05");
  EXPECT_EQ(messageText(3.0), "3");
}

}  // namespace
}  // namespace tread
