// GeometricMeasures: stepHeight and incline (paper Sec. III-B) by hand on small matrices, against their
// definition on a shared KITTI scan, the bounds on neighbours and comparisons, the IMU levelling, and the
// scaled K on the close rings of the CASIA frames.
#include "tread/terrain/GeometricMeasures.hpp"

#include <cstdio>
#include <limits>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "Angles.hpp"
#include "TerrainTestData.hpp"
#include "tread/terrain/ScanOrganizer.hpp"

namespace tread {
namespace {

using test::kPi;
const float kNan = std::numeric_limits<float>::quiet_NaN();

/// Parameters for hand computations: no smoothing, no scaling.
MeasureParams plainParams() {
  MeasureParams p;
  p.smoothing_half_window = 0;
  p.scale_along_ring_reach = false;
  return p;
}

/// A rings x columns matrix of points on a flat floor z = 0: column c at x = spacing * c, ring j at
/// y = ring_gap * j.
OrganizedScan floorGrid(int rings, int columns, float spacing, float ring_gap) {
  OrganizedScan s;
  s.reset(rings, columns);
  for (int j = 0; j < rings; ++j)
    for (int c = 0; c < columns; ++c) {
      s.point[s.cell(c, j)] =
          Eigen::Vector3f(spacing * static_cast<float>(c), ring_gap * static_cast<float>(j), 0);
      s.source[s.cell(c, j)] = static_cast<int32_t>(s.cell(c, j));
    }
  return s;
}

TEST(GeometricMeasures, LargestZDifferenceAmongThePointAndItsFourNeighbours) {
  OrganizedScan s = floorGrid(3, 40, 0.1f, 0.1f);
  // Around column 20 of ring 1: along the ring +0.10 m up on one side, -0.10 m on the other.
  s.point[s.cell(21, 1)].z() = 0.10f;
  s.point[s.cell(19, 1)].z() = -0.10f;
  TerrainMeasures m;
  GeometricMeasures(plainParams()).compute(s, std::nullopt, m);
  const size_t c = s.cell(20, 1);
  EXPECT_EQ(m.neighbours[c], 4);
  // The pair is the two neighbours (not the point itself): 0.2 m over 0.2 m, 45 deg.
  EXPECT_NEAR(m.step_height[c], 0.20f, 1e-6);
  EXPECT_NEAR(m.incline[c], kPi / 4, 1e-5);  // FastAtan's error bound
  // Column 21 itself: its neighbours 20 (z 0), 22 (z 0), ring 0 and 2 (z 0): 0.1 m over 0.1 m.
  EXPECT_NEAR(m.step_height[s.cell(21, 1)], 0.10f, 1e-6);
  EXPECT_NEAR(m.incline[s.cell(21, 1)], kPi / 4, 1e-5);
  // A flat cell far from the bump: 0 and 0.
  EXPECT_EQ(m.step_height[s.cell(5, 0)], 0.0f);
  EXPECT_EQ(m.incline[s.cell(5, 0)], 0.0f);
  EXPECT_EQ(m.neighbours[s.cell(5, 0)], 3);  // ring 0 has no ring below
}

TEST(GeometricMeasures, TheFirstNeighbourFartherThanXIsUsedAndNoFurther) {
  // 2 cm along the ring: columns +-1 and +-2 lie within x = 5 cm, column +3 (6 cm) is the first beyond it.
  OrganizedScan s = floorGrid(1, 60, 0.02f, 1.0f);
  s.point[s.cell(32, 0)].z() = 0.01f;  // within x: never a neighbour
  s.point[s.cell(33, 0)].z() = 0.03f;  // the first farther than x
  s.point[s.cell(34, 0)].z() = 0.50f;  // beyond the first: never looked at
  TerrainMeasures m;
  GeometricMeasures(plainParams()).compute(s, std::nullopt, m);
  const size_t c = s.cell(30, 0);
  EXPECT_EQ(m.neighbours[c], 2);
  EXPECT_NEAR(m.step_height[c], 0.03f, 1e-6);
  EXPECT_NEAR(m.incline[c], std::atan2(0.03, 0.06), 1e-5);
  // K = 2 cannot reach 5 cm at 2 cm spacing: no neighbour, 0 and 0.
  MeasureParams short_reach = plainParams();
  short_reach.along_ring_reach = 2;
  GeometricMeasures(short_reach).compute(s, std::nullopt, m);
  EXPECT_EQ(m.neighbours[s.cell(10, 0)], 0);
  EXPECT_EQ(m.step_height[s.cell(10, 0)], 0.0f);
  EXPECT_EQ(m.incline[s.cell(10, 0)], 0.0f);
}

TEST(GeometricMeasures, EmptyCellsAreSkippedAndStayNan) {
  OrganizedScan s = floorGrid(2, 20, 0.1f, 0.1f);
  // Column 11 empty: the search along ring 0 from column 10 goes on to column 12.
  s.point[s.cell(11, 0)].setConstant(kNan);
  s.source[s.cell(11, 0)] = -1;
  s.point[s.cell(12, 0)].z() = 0.3f;
  TerrainMeasures m;
  GeometricMeasures(plainParams()).compute(s, std::nullopt, m);
  EXPECT_TRUE(std::isnan(m.step_height[s.cell(11, 0)]));
  EXPECT_TRUE(std::isnan(m.incline[s.cell(11, 0)]));
  EXPECT_EQ(m.neighbours[s.cell(11, 0)], 0);
  EXPECT_NEAR(m.step_height[s.cell(10, 0)], 0.3f, 1e-6);
  EXPECT_NEAR(m.incline[s.cell(10, 0)], std::atan2(0.3, 0.2), 1e-5);
  EXPECT_EQ(m.valid, 39u);
  // A scan with no point at all.
  OrganizedScan empty;
  empty.reset(4, 8);
  GeometricMeasures().compute(empty, std::nullopt, m);
  EXPECT_EQ(m.valid, 0u);
  EXPECT_EQ(m.comparisons, 0u);
}

/// The definition, straight from the paper, in double: average over +-h columns (mod columns), level, then
/// for every point the first point farther than x along the ring both ways (up to K_ij) and across the rings
/// both ways (up to L); stepHeight and incline of the pair with the largest z difference.
struct Reference {
  std::vector<double> step, incline;
  std::vector<int> neighbours;
};

Reference referenceMeasures(const OrganizedScan& s, const MeasureParams& p, const Eigen::Matrix3d& level) {
  const int C = s.columns, R = s.rings;
  std::vector<Eigen::Vector3d> sm(s.point.size(), Eigen::Vector3d::Constant(std::nan("")));
  const int h = std::min(p.smoothing_half_window, (C - 1) / 2);
  for (int j = 0; j < R; ++j)
    for (int c = 0; c < C; ++c) {
      if (!s.point[s.cell(c, j)].allFinite()) continue;
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      int n = 0;
      for (int k = -h; k <= h; ++k) {
        const auto& q = s.point[s.cell(((c + k) % C + C) % C, j)];
        if (!q.allFinite()) continue;
        sum += q.cast<double>();
        ++n;
      }
      sm[s.cell(c, j)] = level * (sum / n);
    }
  Reference out;
  out.step.assign(sm.size(), std::nan(""));
  out.incline.assign(sm.size(), std::nan(""));
  out.neighbours.assign(sm.size(), 0);
  const double dphi = 2 * kPi / C;
  const int cap = std::min(p.max_along_ring_reach, (C - 1) / 2);
  for (int j = 0; j < R; ++j)
    for (int c = 0; c < C; ++c) {
      const Eigen::Vector3d& pt = sm[s.cell(c, j)];
      if (!pt.allFinite()) continue;
      int K = std::min(p.along_ring_reach, cap);
      if (p.scale_along_ring_reach)
        K = std::clamp(
            static_cast<int>(std::ceil(p.reach_margin * p.min_distance / (pt.head<2>().norm() * dphi))), K,
            cap);
      std::vector<Eigen::Vector3d> set = {pt};
      for (int dir : {1, -1})
        for (int k = 1; k <= K; ++k) {
          const auto& q = sm[s.cell(((c + dir * k) % C + C) % C, j)];
          if (q.allFinite() && (q - pt).norm() > p.min_distance) {
            set.push_back(q);
            break;
          }
        }
      for (int dir : {1, -1})
        for (int l = 1; l <= p.across_ring_reach; ++l) {
          const int jj = j + dir * l;
          if (jj < 0 || jj >= R) break;
          const auto& q = sm[s.cell(c, jj)];
          if (q.allFinite() && (q - pt).norm() > p.min_distance) {
            set.push_back(q);
            break;
          }
        }
      size_t lo = 0, hi = 0;
      for (size_t k = 1; k < set.size(); ++k) {
        if (set[k].z() < set[lo].z()) lo = k;
        if (set[k].z() > set[hi].z()) hi = k;
      }
      const Eigen::Vector3d d = set[hi] - set[lo];
      const size_t cell = s.cell(c, j);
      out.step[cell] = d.z();
      out.incline[cell] = set.size() > 1 ? std::atan2(d.z(), d.head<2>().norm()) : 0.0;
      out.neighbours[cell] = static_cast<int>(set.size()) - 1;
    }
  return out;
}

TEST(GeometricMeasures, MatchTheirDefinitionOnASharedKittiScan) {
  TREAD_REQUIRE_SHARED_DATA("semantickitti-00");
  auto frame = readKittiScan(test::kittiScans().front().string());
  ASSERT_TRUE(frame) << frame.status().message();
  OrganizedScan s;
  ScanOrganizer().organize(frame->points, s);
  const Attitude attitude{0.02, -0.03};
  for (bool scaled : {false, true}) {
    SCOPED_TRACE(scaled ? "scaled K" : "fixed K");
    MeasureParams p;
    p.scale_along_ring_reach = scaled;
    TerrainMeasures m;
    GeometricMeasures(p).compute(s, attitude, m);
    const Reference ref = referenceMeasures(s, p, attitude.rotation());
    size_t compared = 0, differ = 0;
    for (size_t c = 0; c < s.point.size(); ++c) {
      if (std::isnan(ref.step[c])) {
        ASSERT_TRUE(std::isnan(m.step_height[c]));
        continue;
      }
      ++compared;
      // float against double: a neighbour right at x, or K_ij right at an integer, may differ in a few cells.
      differ += std::abs(m.step_height[c] - ref.step[c]) > 1e-4 ||
                std::abs(m.incline[c] - ref.incline[c]) > 1e-3 || m.neighbours[c] != ref.neighbours[c];
    }
    EXPECT_EQ(compared, m.valid);
    EXPECT_GT(compared, 110000u);  // 114,868 points own a cell
    EXPECT_LE(differ, compared / 1000) << differ << " of " << compared;
    std::printf("KITTI scan 0, %s K: %zu of %zu cells differ from the double-precision definition\n",
                scaled ? "scaled" : "fixed", differ, compared);
  }
}

TEST(GeometricMeasures, AtMostFourNeighboursAndTwoKPlusLPlusOneComparisons) {
  TREAD_REQUIRE_SHARED_DATA("semantickitti-00");
  auto frame = readKittiScan(test::kittiScans().front().string());
  ASSERT_TRUE(frame);
  OrganizedScan s;
  ScanOrganizer().organize(frame->points, s);
  for (bool scaled : {false, true}) {
    MeasureParams p;
    p.scale_along_ring_reach = scaled;
    TerrainMeasures m;
    GeometricMeasures(p).compute(s, std::nullopt, m);
    int largest_reach = 0;
    for (size_t c = 0; c < s.point.size(); ++c) {
      ASSERT_LE(m.neighbours[c], 4);
      if (std::isnan(m.step_height[c])) continue;
      ASSERT_GE(m.step_height[c], 0.0f);
      ASSERT_GE(m.incline[c], 0.0f);
      ASSERT_LE(m.incline[c], static_cast<float>(kPi / 2));
      ASSERT_GE(m.reach[c], p.along_ring_reach);
      largest_reach = std::max<int>(largest_reach, m.reach[c]);
    }
    // The paper's bound 2 (K + L) + 1 per point, with K the point's own (scaled) reach.
    EXPECT_LE(m.max_comparisons, 2 * (largest_reach + p.across_ring_reach) + 1);
    if (!scaled) {
      EXPECT_EQ(largest_reach, 5);
      EXPECT_LE(m.max_comparisons, 2 * (5 + 2) + 1);
    }
    std::printf("KITTI scan 0, %s K: %.2f comparisons per point (at most %d), largest K_ij %d\n",
                scaled ? "scaled" : "fixed",
                static_cast<double>(m.comparisons) / static_cast<double>(m.valid), m.max_comparisons,
                largest_reach);
  }
}

TEST(GeometricMeasures, RollAndPitchAreCompensatedBeforeTheZDifferences) {
  // A 16-ring lidar 1.7 m above a flat floor, the robot rolled and pitched: the sensor sees the floor tilted.
  const Attitude attitude{0.06, -0.08};
  const Eigen::Matrix3d to_sensor = attitude.rotation().transpose();
  OrganizedScan s;
  s.reset(16, 900);
  for (int j = 0; j < 16; ++j)
    for (int c = 0; c < 900; ++c) {
      const double az = s.columnAzimuth(c), el = (-25.0 + j) * kPi / 180;
      // The ray in the levelled frame, hitting z = -1.7.
      const Eigen::Vector3d ray(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const Eigen::Vector3d world = ray * (-1.7 / ray.z());
      s.point[s.cell(c, j)] = (to_sensor * world).cast<float>();
      s.source[s.cell(c, j)] = 1;
    }
  TerrainMeasures level, tilted;
  GeometricMeasures().compute(s, attitude, level);
  GeometricMeasures().compute(s, std::nullopt, tilted);
  float worst = 0.0f;
  std::vector<double> tilted_steps;
  for (size_t c = 0; c < s.point.size(); ++c) {
    worst = std::max(worst, level.step_height[c]);
    tilted_steps.push_back(tilted.step_height[c]);
    // The levelled points lie on the floor again.
    ASSERT_NEAR(level.point[c].z(), -1.7f, 1e-4f);
  }
  EXPECT_LT(worst, 1e-4f);
  // Without the IMU the floor rises and falls by 0.1 rad: centimetres between neighbours a ring apart.
  EXPECT_GT(test::median(tilted_steps), 0.01);
}

TEST(GeometricMeasures, ScaledKFindsNeighboursAlongTheCloseCasiaRings) {
  TREAD_REQUIRE_SHARED_DATA("casia-curb-vlp16");
  OrganizerParams op;
  op.rings = 16;
  op.columns = 1800;
  op.ring_source = RingSource::Field;
  ScanOrganizer org(op);
  OrganizedScan s;
  // Only the search along the ring (L = 0), so the neighbour count says whether it cleared x.
  MeasureParams fixed;
  fixed.across_ring_reach = 0;
  fixed.scale_along_ring_reach = false;
  MeasureParams scaled = fixed;
  scaled.scale_along_ring_reach = true;
  size_t points = 0, cleared_fixed = 0, cleared_scaled = 0, both_ways_scaled = 0;
  std::vector<double> reach;
  for (const auto& [bin, label] : test::labelledCasiaFrames()) {
    auto frame = readCasiaFrame(bin.string());
    ASSERT_TRUE(frame) << frame.status().message();
    org.organize(frame->points, s);
    TerrainMeasures a, b;
    GeometricMeasures(fixed).compute(s, std::nullopt, a);
    GeometricMeasures(scaled).compute(s, std::nullopt, b);
    for (int c = 0; c < s.columns; ++c) {
      const size_t cell = s.cell(c, 0);
      if (!s.valid(cell)) continue;
      ++points;
      cleared_fixed += a.neighbours[cell] > 0;
      cleared_scaled += b.neighbours[cell] > 0;
      both_ways_scaled += b.neighbours[cell] == 2;
      reach.push_back(b.reach[cell]);
    }
  }
  const auto frac = [&](size_t n) { return static_cast<double>(n) / static_cast<double>(points); };
  std::printf(
      "CASIA ring 0, %zu points: a neighbour along the ring beyond 5 cm with K = 5: %.3f; with the scaled K "
      "(median K_ij %.0f): %.3f (both ways %.3f)\n",
      points, frac(cleared_fixed), test::median(reach), frac(cleared_scaled), frac(both_ways_scaled));
  ASSERT_GT(points, 10000u);
  // Points 0.9 cm apart: five columns span 4.4 cm, so K = 5 clears 5 cm only where the ring leaves the floor.
  EXPECT_LT(frac(cleared_fixed), 0.2);
  EXPECT_GT(frac(both_ways_scaled), 0.95);
}

}  // namespace
}  // namespace tread
