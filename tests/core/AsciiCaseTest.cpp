// asciiLowerCase: names compared without case.
#include "tread/core/AsciiCase.hpp"

#include <string>

#include <gtest/gtest.h>

namespace tread {
namespace {

TEST(AsciiCase, LowersAsciiLettersOnly) {
  EXPECT_EQ(asciiLowerCase("/Lidar_SERVO_angle"), "/lidar_servo_angle");
  EXPECT_EQ(asciiLowerCase("INTEL.CLF.GZ"), "intel.clf.gz");
  EXPECT_EQ(asciiLowerCase(""), "");
  EXPECT_EQ(asciiLowerCase("\xc3\x84 9_-"), "\xc3\x84 9_-") << "bytes beyond ASCII and non-letters stay";
}

}  // namespace
}  // namespace tread
