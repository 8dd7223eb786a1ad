// ScanOrganizer: P_ij from ring fields, the firing order and elevation; every input point counted once; the
// shared KITTI and CASIA scans.
#include "tread/terrain/ScanOrganizer.hpp"

#include <cstdio>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "Angles.hpp"
#include "TerrainTestData.hpp"
#include "tread/core/SensorModel.hpp"

namespace tread {
namespace {

using test::kPi;

void expectCountsAddUp(const OrganizeCounts& c) {
  EXPECT_EQ(c.placed + c.invalid + c.no_ring + c.collided, c.input);
}

OrganizerParams fieldParams(int rings, int columns) {
  OrganizerParams p;
  p.rings = rings;
  p.columns = columns;
  p.ring_source = RingSource::Field;
  return p;
}

TEST(ScanOrganizer, PointsGoToTheirRingAndAzimuthColumn) {
  ScanOrganizer org(fieldParams(2, 8));  // 45 deg columns, column 0 from -180 deg
  std::vector<DatasetPoint> pts = {test::polarPoint(0.1, 0.0, 5.0, 0), test::polarPoint(-3.0, 0.1, 7.0, 1),
                                   test::polarPoint(3.0, 0.0, 2.0, 1)};
  pts[0].intensity = 0.25f;
  OrganizedScan s;
  org.organize(pts, s);
  ASSERT_EQ(s.rings, 2);
  ASSERT_EQ(s.columns, 8);
  EXPECT_EQ(s.source[s.cell(4, 0)], 0);
  EXPECT_EQ(s.source[s.cell(0, 1)], 1);
  EXPECT_EQ(s.source[s.cell(7, 1)], 2);
  EXPECT_EQ(s.point[s.cell(4, 0)], pts[0].xyz);
  EXPECT_EQ(s.intensity[s.cell(4, 0)], 0.25f);
  EXPECT_EQ(s.cell_of_point, (std::vector<int32_t>{4, 8, 15}));
  EXPECT_EQ(s.counts.placed, 3u);
  int valid = 0;
  for (size_t c = 0; c < s.point.size(); ++c) valid += s.valid(c);
  EXPECT_EQ(valid, 3);
  expectCountsAddUp(s.counts);
}

TEST(ScanOrganizer, NanPointsAndMissingRingsAreCountedNeverPlaced) {
  ScanOrganizer org(fieldParams(4, 36));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<DatasetPoint> pts(6, test::polarPoint(0.5, 0.0, 3.0, 1));
  pts[0].xyz.x() = nan;
  pts[1].xyz.z() = std::numeric_limits<float>::infinity();
  pts[2].ring = -1;  // no ring field
  pts[3].ring = 4;   // a ring the sensor does not have
  pts[4] = test::polarPoint(-0.5, 0.0, 3.0, 3);
  OrganizedScan s;
  org.organize(pts, s);
  EXPECT_EQ(s.counts.input, 6u);
  EXPECT_EQ(s.counts.invalid, 2u);
  EXPECT_EQ(s.counts.no_ring, 2u);
  EXPECT_EQ(s.counts.placed, 2u);
  EXPECT_EQ(s.counts.collided, 0u);
  for (size_t i : {0u, 1u, 2u, 3u}) EXPECT_EQ(s.cell_of_point[i], -1);
  expectCountsAddUp(s.counts);
  // A scan with rings missing or out of order: only the rings present have points, wherever they came from.
  std::vector<DatasetPoint> shuffled;
  for (int r : {3, 0, 3, 1})
    for (int i = 0; i < 36; ++i)
      shuffled.push_back(test::polarPoint(-kPi + (i + 0.5) * kPi / 18, 0.0, 4.0, r));
  org.organize(shuffled, s);
  EXPECT_EQ(s.counts.placed, 3u * 36u);
  EXPECT_EQ(s.counts.collided, 36u);  // ring 3 twice
  for (int i = 0; i < 36; ++i) EXPECT_FALSE(s.valid(s.cell(i, 2)));
  expectCountsAddUp(s.counts);
}

TEST(ScanOrganizer, TheNearerToTheColumnCentreKeepsACell) {
  ScanOrganizer org(fieldParams(1, 4));  // column 2 is [0, 90) deg, centre 45 deg
  const double deg = kPi / 180;
  std::vector<DatasetPoint> pts = {test::polarPoint(10 * deg, 0, 3, 0), test::polarPoint(40 * deg, 0, 3, 0),
                                   test::polarPoint(80 * deg, 0, 3, 0)};
  OrganizedScan s;
  org.organize(pts, s);
  EXPECT_EQ(s.source[s.cell(2, 0)], 1);
  EXPECT_EQ(s.counts.placed, 1u);
  EXPECT_EQ(s.counts.collided, 2u);
  // The losers still know their cell, so per-point results reach them.
  EXPECT_EQ(s.cell_of_point, (std::vector<int32_t>{2, 2, 2}));
}

TEST(ScanOrganizer, ShuffledInputWithRingFieldsGivesTheSameMatrix) {
  std::vector<DatasetPoint> pts;
  for (int r = 0; r < 16; ++r)
    for (int i = 0; i < 1800; ++i)
      if ((i * 7 + r) % 5 != 0)
        pts.push_back(test::polarPoint(-kPi + (i + 0.5) * kPi / 900, 0.01 * r, 5.0, r));
  ScanOrganizer org(fieldParams(16, 1800));
  OrganizedScan a, b;
  org.organize(pts, a);
  std::mt19937 rng(3);
  std::shuffle(pts.begin(), pts.end(), rng);
  org.organize(pts, b);
  EXPECT_EQ(a.counts.placed, pts.size());
  EXPECT_EQ(a.counts.placed, b.counts.placed);
  for (size_t c = 0; c < a.point.size(); ++c) {
    ASSERT_EQ(a.valid(c), b.valid(c));
    if (a.valid(c)) {
      ASSERT_EQ(a.point[c], b.point[c]);
    }
  }
}

TEST(ScanOrganizer, ElevationRingSourceUsesTheTable) {
  OrganizerParams p = fieldParams(16, 1800);
  p.ring_source = RingSource::Elevation;
  auto preset = findSensorPreset("vlp16_ring");
  ASSERT_TRUE(preset);
  p.elevations = preset->ring_elevations;
  ScanOrganizer org(p);
  std::vector<DatasetPoint> pts = {test::polarPoint(0.0, -15.1 * kPi / 180, 3.0),
                                   test::polarPoint(0.0, 9.1 * kPi / 180, 3.0)};
  OrganizedScan s;
  org.organize(pts, s);
  EXPECT_EQ(s.source[s.cell(900, 0)], 0);
  EXPECT_EQ(s.source[s.cell(900, 12)], 1);
  p.elevations.clear();
  EXPECT_THROW(ScanOrganizer{p}, std::invalid_argument);
  EXPECT_THROW(ScanOrganizer{fieldParams(0, 10)}, std::invalid_argument);
}

TEST(ScanOrganizer, SharedKittiScansFillTheHdl64Matrix) {
  TREAD_REQUIRE_SHARED_DATA("semantickitti-00");
  ScanOrganizer org;  // the defaults: HDL-64E, firing order
  OrganizedScan s;
  for (const auto& path : test::kittiScans()) {
    SCOPED_TRACE(path.string());
    auto frame = readKittiScan(path.string());
    ASSERT_TRUE(frame) << frame.status().message();
    org.organize(frame->points, s);
    expectCountsAddUp(s.counts);
    EXPECT_EQ(s.counts.turns, 64);
    EXPECT_EQ(s.counts.invalid + s.counts.no_ring, 0u);
    // One turn has 2,083 firings at 10 Hz but up to 2,159 on these scans: 8 % share a column (scan 0).
    EXPECT_LT(s.counts.collided, s.counts.input / 10);
    if (path == test::kittiScans().front())
      std::printf("KITTI scan 0: %zu points, %zu placed in 64 x 2083 cells, %zu collided\n", s.counts.input,
                  s.counts.placed, s.counts.collided);
    // Column c of every ring looks the same way: the azimuth of its points within half a column.
    for (size_t c = 0; c < s.point.size(); c += 97) {
      if (!s.valid(c)) continue;
      const double az = std::atan2(s.point[c].y(), s.point[c].x());
      const int col = static_cast<int>(c % 2083);
      EXPECT_LE(std::abs(std::remainder(az - s.columnAzimuth(col), 2 * kPi)), 0.51 * s.azimuthIncrement());
    }
  }
}

TEST(ScanOrganizer, SharedCasiaFramesFillTheVlp16Matrix) {
  TREAD_REQUIRE_SHARED_DATA("casia-curb-vlp16");
  ScanOrganizer org(fieldParams(16, 1800));
  OrganizedScan s;
  for (const auto& [bin, label] : test::labelledCasiaFrames()) {
    auto frame = readCasiaFrame(bin.string());
    ASSERT_TRUE(frame) << frame.status().message();
    org.organize(frame->points, s);
    expectCountsAddUp(s.counts);
    EXPECT_EQ(s.counts.no_ring, 0u);
    // 1,700-1,820 points per ring for 1,800 columns: 2-3 % share a column.
    EXPECT_LT(s.counts.collided, s.counts.input / 25);
    EXPECT_GT(s.counts.placed, 16u * 1600u);
  }
}

}  // namespace
}  // namespace tread
