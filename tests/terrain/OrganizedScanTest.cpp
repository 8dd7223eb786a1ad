// OrganizedScan: the cell layout of P_ij and the azimuth of its columns.
#include "tread/terrain/OrganizedScan.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace tread {
namespace {

constexpr float kPiF = std::numbers::pi_v<float>;

TEST(OrganizedScan, ResetGivesEmptyCellsRingMajor) {
  OrganizedScan s;
  s.reset(3, 10);
  ASSERT_EQ(s.point.size(), 30u);
  for (size_t c = 0; c < 30; ++c) {
    EXPECT_FALSE(s.valid(c));
    EXPECT_TRUE(std::isnan(s.point[c].x()));
    EXPECT_TRUE(std::isnan(s.intensity[c]));
  }
  // A ring is contiguous: the next column is the next cell, the next ring the next row.
  EXPECT_EQ(s.cell(0, 0), 0u);
  EXPECT_EQ(s.cell(1, 0), 1u);
  EXPECT_EQ(s.cell(0, 1), 10u);
  EXPECT_EQ(s.cell(9, 2), 29u);
  s.counts.placed = 5;
  s.cell_of_point = {1, 2};
  s.reset(2, 4);
  EXPECT_EQ(s.point.size(), 8u);
  EXPECT_EQ(s.counts.placed, 0u);
  EXPECT_TRUE(s.cell_of_point.empty());
}

TEST(OrganizedScan, ColumnsSplitOneTurnStartingBehind) {
  OrganizedScan s;
  s.reset(1, 4);  // 90 deg columns: [-pi, -pi/2), [-pi/2, 0), [0, pi/2), [pi/2, pi)
  EXPECT_DOUBLE_EQ(s.azimuthIncrement(), std::numbers::pi / 2);
  EXPECT_EQ(s.columnOf(-kPiF), 0);
  EXPECT_EQ(s.columnOf(-kPiF / 2 - 0.01f), 0);
  EXPECT_EQ(s.columnOf(-kPiF / 2 + 0.01f), 1);
  EXPECT_EQ(s.columnOf(0.01f), 2);
  EXPECT_EQ(s.columnOf(kPiF - 0.01f), 3);
  // atan2(+0, -1) is exactly +pi: straight behind is column 0 again, never a column past the end.
  EXPECT_EQ(s.columnOf(std::atan2(0.0f, -1.0f)), 0);
  EXPECT_EQ(s.columnOf(std::nanf("")), -1);
  EXPECT_NEAR(s.columnAzimuth(0), -3 * std::numbers::pi / 4, 1e-12);
  EXPECT_NEAR(s.columnAzimuth(3), 3 * std::numbers::pi / 4, 1e-12);
  // Every azimuth lands in the column whose centre is within half a step.
  s.reset(1, 2083);
  for (int k = 0; k < 10000; ++k) {
    const float az = -kPiF + 2 * kPiF * static_cast<float>(k) / 10000.0f;
    const int c = s.columnOf(az);
    ASSERT_GE(c, 0);
    ASSERT_LT(c, 2083);
    EXPECT_LE(std::abs(std::remainder(az - s.columnAzimuth(c), 2 * std::numbers::pi)),
              0.5 * s.azimuthIncrement() + 1e-5)
        << az;
  }
}

}  // namespace
}  // namespace tread
