#include "tread/core/ScanBinner.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace tread {
namespace {

LaserScan makeScan(float angle_min, float inc, std::vector<float> ranges) {
  LaserScan s;
  s.angle_min = angle_min;
  s.angle_increment = inc;
  s.angle_max = angle_min + inc * static_cast<float>(ranges.size() - 1);
  s.range_min = 0.1f;
  s.range_max = 10.0f;
  s.ranges = std::move(ranges);
  return s;
}

TEST(ScanBinner, SameGridMapsOneToOne) {
  auto sensor = SensorModel::planar("p", 0.0, 0.1, 5);
  ScanBinner binner(sensor);
  BinnedScan out;
  ASSERT_TRUE(binner.bin(makeScan(0.0f, 0.1f, {1, 2, 3, 4, 5}), out).isOk());
  for (int i = 0; i < 5; ++i) {
    EXPECT_TRUE(out.valid(i));
    EXPECT_FLOAT_EQ(out.range[static_cast<size_t>(i)], static_cast<float>(i + 1));
  }
  EXPECT_EQ(out.faults.total(), 0);
}

TEST(ScanBinner, FaultyBeamsAreMarkedAndCounted) {
  auto sensor = SensorModel::planar("p", 0.0, 0.1, 6);
  ScanBinner binner(sensor);
  BinnedScan out;
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  ASSERT_TRUE(binner.bin(makeScan(0.0f, 0.1f, {1, nan, inf, -1, 0.0f, 20.0f}), out).isOk());
  EXPECT_TRUE(out.valid(0));
  EXPECT_EQ(out.fault[1], BeamFault::NotANumber);
  EXPECT_EQ(out.fault[2], BeamFault::Infinite);
  EXPECT_EQ(out.fault[3], BeamFault::Negative);
  EXPECT_EQ(out.fault[4], BeamFault::BelowMin);
  EXPECT_EQ(out.fault[5], BeamFault::AboveMax);
  EXPECT_EQ(out.faults.nan, 1);
  EXPECT_EQ(out.faults.inf, 1);
  EXPECT_EQ(out.faults.negative, 1);
  EXPECT_EQ(out.faults.below_min, 1);
  EXPECT_EQ(out.faults.above_max, 1);
  EXPECT_EQ(out.validCount(), 1);
  for (int i = 1; i < 6; ++i) EXPECT_TRUE(std::isnan(out.range[static_cast<size_t>(i)]));
}

TEST(ScanBinner, CoarserScanLeavesBinsInvalid) {
  auto sensor = SensorModel::planar("p", 0.0, 0.1, 9);
  ScanBinner binner(sensor);
  BinnedScan out;
  ASSERT_TRUE(binner.bin(makeScan(0.0f, 0.2f, {1, 2, 3, 4, 5}), out).isOk());
  EXPECT_EQ(out.validCount(), 5);
  EXPECT_EQ(out.fault[1], BeamFault::NoBeam);
  EXPECT_FLOAT_EQ(out.range[8], 5.0f);
}

TEST(ScanBinner, FinerScanKeepsNearestBeamPerBin) {
  auto sensor = SensorModel::planar("p", 0.0, 0.1, 3);
  ScanBinner binner(sensor);
  BinnedScan out;
  // Beams at 0, 0.06, 0.12, 0.18: 0 -> bin0, 0.06 -> bin1 (off 0.4), 0.12 -> bin1 (off 0.2, wins), 0.18 ->
  // bin2.
  ASSERT_TRUE(binner.bin(makeScan(0.0f, 0.06f, {1, 2, 3, 4}), out).isOk());
  EXPECT_FLOAT_EQ(out.range[1], 3.0f);
  EXPECT_EQ(out.faults.unbinned, 1);
  EXPECT_EQ(out.faults.unbinned_shared, 1) << "lost to a nearer beam in its bin";
}

TEST(ScanBinner, BeamsBeyondTheTablesSpanAreUnbinnedButShareNoBin) {
  // A driver that publishes more of the turn than the description covers: the beams past the last bin fit
  // no bin, and none of them competes for one (the described bins are binned one to one).
  auto sensor = SensorModel::planar("p", 0.0, 0.1, 3);
  ScanBinner binner(sensor);
  BinnedScan out;
  ASSERT_TRUE(binner.bin(makeScan(-0.2f, 0.1f, {1, 2, 3, 4, 5, 6, 7}), out).isOk());
  EXPECT_EQ(out.validCount(), 3);
  EXPECT_FLOAT_EQ(out.range[0], 3.0f);
  EXPECT_EQ(out.faults.unbinned, 4);
  EXPECT_EQ(out.faults.unbinned_shared, 0);
}

TEST(ScanBinner, EmptyScanIsValidWithNoBeams) {
  auto sensor = SensorModel::planar("p", 0.0, 0.1, 3);
  ScanBinner binner(sensor);
  BinnedScan out;
  LaserScan s;
  ASSERT_TRUE(binner.bin(s, out).isOk());
  EXPECT_EQ(out.validCount(), 0);
  EXPECT_EQ(out.size(), 3);
}

TEST(ScanBinner, IncrementFittingNoGridIsBadInput) {
  auto sensor = SensorModel::planar("p", 0.0, 0.1, 3);
  ScanBinner binner(sensor);
  BinnedScan out;
  EXPECT_EQ(binner.bin(makeScan(0.0f, 0.0f, {1, 2}), out).code(), StatusCode::BadInput);
  EXPECT_EQ(binner.bin(makeScan(0.0f, std::numeric_limits<float>::quiet_NaN(), {1, 2}), out).code(),
            StatusCode::BadInput);
  EXPECT_EQ(binner.bin(makeScan(0.0f, 1.0f, {1, 2}), out).code(), StatusCode::BadInput);
}

// Some drivers sweep clockwise: a negative angle_increment is a legitimate beam table (issue 13). Bin i of
// such a table is the beam at angle_min + i * angle_increment, whichever way a scan is published.
TEST(ScanBinner, ANegativeAngleIncrementBinsByAngle) {
  auto sensor = SensorModel::planar("cw", 0.5, -0.1, 11);
  ScanBinner binner(sensor);
  std::vector<float> ranges;
  for (int i = 0; i < 11; ++i) ranges.push_back(1.0f + 0.1f * static_cast<float>(i));
  BinnedScan same, reversed;
  ASSERT_TRUE(binner.bin(makeScan(0.5f, -0.1f, ranges), same).isOk());
  // The same beams published counter-clockwise: the first range is now the beam at -0.5 rad.
  ASSERT_TRUE(
      binner.bin(makeScan(-0.5f, 0.1f, std::vector<float>(ranges.rbegin(), ranges.rend())), reversed).isOk());
  for (int i = 0; i < 11; ++i) {
    const auto b = static_cast<size_t>(i);
    EXPECT_NEAR(sensor.angles()[b], 0.5 - 0.1 * i, 1e-12);
    ASSERT_TRUE(same.valid(i) && reversed.valid(i)) << i;
    EXPECT_FLOAT_EQ(same.range[b], ranges[b]) << i;
    EXPECT_FLOAT_EQ(reversed.range[b], ranges[b]) << i;
  }
  EXPECT_EQ(sensor.binOf(0.5), 0);
  EXPECT_EQ(sensor.binOf(-0.5), 10);
  EXPECT_EQ(same.faults.total() + reversed.faults.total(), 0);
}

}  // namespace
}  // namespace tread
