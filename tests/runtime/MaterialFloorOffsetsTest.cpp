// MaterialFloorOffsets: each floor material's read offset above the support plane, learned over scans.
#include "tread/runtime/MaterialFloorOffsets.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace tread {
namespace {

constexpr int64_t kScanNs = 100'000'000;  // 10 Hz

/// One scan: `beams` beams on material 0 reading `offset0` high and the rest on material 1 reading
/// `offset1`, all shifted by the scan's attitude error; heights above the corrected line are the
/// offsets (the line takes the attitude).
struct Scan {
  BeamPoints points;
  std::vector<float> heights;
  std::vector<int16_t> materials;
};

Scan twoMaterialScan(int beams0, int beams1, double offset0, double offset1, double attitude,
                     std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.004);
  Scan s;
  const int n = beams0 + beams1;
  s.points.reset(n);
  for (int k = 0; k < n; ++k) {
    const bool first = k < beams0;
    const double e = noise(rng);
    const double z = attitude + (first ? offset0 : offset1) + e;
    s.points.point[static_cast<size_t>(k)] = Eigen::Vector3f(0.6f, 0.0f, static_cast<float>(z));
    s.points.valid[static_cast<size_t>(k)] = 1;
    s.heights.push_back(static_cast<float>((first ? offset0 : offset1) + e));
    s.materials.push_back(first ? 0 : 1);
  }
  return s;
}

/// One scan through the offsets as the Classifier gives it: the beams' offsets looked up, then the update
/// (a level line: slope 0).
void addScan(MaterialFloorOffsets& offsets, int64_t stamp_ns, const Scan& s) {
  std::vector<float> beam_offsets;
  offsets.offsetsOf(s.materials, beam_offsets);
  offsets.update(stamp_ns, s.points, s.heights, s.materials, beam_offsets, 0.0);
}

/// `scans` scans at 10 Hz from `t` on, each with an attitude error of sd `attitude_sd`. @return the next
/// stamp.
int64_t addScans(MaterialFloorOffsets& offsets, int64_t t, int scans, int beams0, int beams1, double offset0,
                 double offset1, std::mt19937& rng, double attitude_sd = 0.0) {
  std::normal_distribution<double> attitude(0.0, attitude_sd);
  for (int scan = 0; scan < scans; ++scan, t += kScanNs)
    addScan(offsets, t,
            twoMaterialScan(beams0, beams1, offset0, offset1, attitude_sd > 0.0 ? attitude(rng) : 0.0, rng));
  return t;
}

MaterialFloorOffsets withTimeConstant(double seconds) {
  MaterialFloorOffsetsParams params;
  params.time_constant_s = seconds;
  return MaterialFloorOffsets(params);
}

TEST(MaterialFloorOffsets, LearnsEachMaterialsOffsetThroughTheAttitudeNoise) {
  MaterialFloorOffsets offsets = withTimeConstant(5.0);
  EXPECT_EQ(offsets.offsetOf(0), 0.0) << "unseen: reads as the calibration floor";
  std::mt19937 rng(3);
  addScans(offsets, 0, 300, 200, 200, 0.005, 0.0, rng, 0.003);
  EXPECT_NEAR(offsets.offsetOf(0), 0.005, 0.0012);
  EXPECT_NEAR(offsets.offsetOf(1), 0.0, 0.0012);
  std::vector<float> per_beam;
  const std::vector<int16_t> materials{1, 0, -1};
  offsets.offsetsOf(materials, per_beam);
  ASSERT_EQ(per_beam.size(), 3u);
  EXPECT_FLOAT_EQ(per_beam[1], static_cast<float>(offsets.offsetOf(0)));
  EXPECT_EQ(per_beam[2], 0.0f);
  offsets.clear();
  EXPECT_EQ(offsets.offsetOf(0), 0.0);
}

// A scan weighs by its floor beams: a few scans that see only a sliver of a material (a strip along a wall,
// whose base reads high) barely move what whole floors of it said.
TEST(MaterialFloorOffsets, SliversOfAMaterialWeighLessThanItsWholeFloors) {
  MaterialFloorOffsets offsets = withTimeConstant(5.0);
  std::mt19937 rng(4);
  int64_t t = addScans(offsets, 0, 50, 300, 0, 0.0, 0.0, rng);
  addScans(offsets, t, 20, 12, 300, 0.012, 0.0, rng);
  EXPECT_LT(offsets.offsetOf(0), 0.003);
  // Fewer floor beams than min_beams say nothing at all.
  MaterialFloorOffsets fresh = withTimeConstant(5.0);
  addScan(fresh, 0, twoMaterialScan(5, 300, 0.012, 0.0, 0.0, rng));
  EXPECT_EQ(fresh.offsetOf(0), 0.0);
}

TEST(MaterialFloorOffsets, AZeroTimeConstantTurnsThemOff) {
  MaterialFloorOffsets offsets = withTimeConstant(0.0);
  std::mt19937 rng(5);
  const Scan s = twoMaterialScan(200, 0, 0.005, 0.0, 0.0, rng);
  addScan(offsets, 0, s);
  std::vector<float> per_beam;
  offsets.offsetsOf(s.materials, per_beam);
  EXPECT_EQ(offsets.offsetOf(0), 0.0);
  EXPECT_EQ(per_beam[0], 0.0f);
}

// The running mean forgets with its time constant: after a step in what a floor reads, about 1 - 1/e of the
// step is learned one time constant later; a stamp that goes back decays nothing; and beams without a
// material (-1, the baseline's) share one offset of their own.
TEST(MaterialFloorOffsets, FollowsAStepWithItsTimeConstant) {
  MaterialFloorOffsets offsets = withTimeConstant(2.0);
  std::mt19937 rng(6);
  int64_t t = addScans(offsets, 0, 200, 200, 0, 0.0, 0.0, rng);
  t = addScans(offsets, t, 20, 200, 0, 0.010, 0.0, rng);  // 2 s = one time constant at 10 Hz
  EXPECT_NEAR(offsets.offsetOf(0), 0.010 * (1.0 - std::exp(-1.0)), 0.0008);
  // A stamp before the last one (a looped log the pipeline did not restart for): no decay, no harm.
  const double before = offsets.offsetOf(0);
  addScan(offsets, t - 50 * kScanNs, twoMaterialScan(200, 0, 0.010, 0.0, 0.0, rng));
  EXPECT_GT(offsets.offsetOf(0), before);
  EXPECT_LT(offsets.offsetOf(0), 0.010);
  // Beams without a material learn their own shared offset.
  Scan none = twoMaterialScan(200, 0, 0.004, 0.0, 0.0, rng);
  std::fill(none.materials.begin(), none.materials.end(), int16_t{-1});
  for (int scan = 0; scan < 100; ++scan, t += kScanNs) addScan(offsets, t, none);
  EXPECT_NEAR(offsets.offsetOf(-1), 0.004, 0.0008);
}

}  // namespace
}  // namespace tread
