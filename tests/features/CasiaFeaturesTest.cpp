#include <cstdio>

#include <gtest/gtest.h>

#include "CasiaEvaluation.hpp"
#include "TestData.hpp"

namespace tread {
namespace {

// The single-scan score c = sqrt(|e - m_t| h) is what the classifier uses while d is unavailable (the vehicle
// stands still here). It must beat the plain neighbour step in AUC and in specificity at road recall 0.98.
TEST(CasiaFeatures, SingleScanScoreBeatsThePlainNeighbourStep) {
  TREAD_REQUIRE_SHARED_DATA("casia-curb-vlp16");
  const auto res =
      test::evaluateCasia(test::sharedDataDir() / "casia-curb-vlp16", test::casiaFeatureConfig());
  // Counted from the data, not hard-coded, so the test runs on any folder of labelled CASIA frames (set
  // TREAD_SHARED_DATA); the shared folder gives the README's 10 frames, 2,336 road + 381 curb points.
  std::printf("%d labelled frames, %d road + %d curb points scored, %d lost to binning\n", res.frames,
              res.road, res.curb, res.lost_binning);
  ASSERT_GE(res.frames, 1);
  ASSERT_GT(res.road, 0);
  ASSERT_GT(res.curb, 0);
  EXPECT_EQ(res.road + res.curb + res.lost_binning, res.label_total);
  EXPECT_LE(res.lost_binning, res.label_total / 100);  // 0.1 deg bins: two points rarely share one
  int without_r = 0;
  for (const auto& s : res.samples) without_r += s.r_valid ? 0 : 1;
  EXPECT_EQ(without_r, 0);  // every labelled point lies on a ring with a ground surface
  const auto r = [](const test::CasiaSample& s) { return s.r; };
  const auto e = [](const test::CasiaSample& s) { return s.abs_residual; };
  const auto h = [](const test::CasiaSample& s) { return s.step; };
  const auto c = [](const test::CasiaSample& s) { return s.score; };
  const auto d = [](const test::CasiaSample& s) { return s.d; };
  const auto plain = [](const test::CasiaSample& s) { return s.neighbour_step; };
  std::printf("CASIA ROC AUC / specificity at road recall 0.98:\n");
  const std::pair<const char*, double (*)(const test::CasiaSample&)> rows[] = {
      {"r (Eq. 5)", +r},
      {"|e - m_t|", +e},
      {"h (local step)", +h},
      {"c = sqrt(|e - m_t| h)", +c},
      {"d (standing vehicle)", +d},
      {"plain neighbour step", +plain}};
  for (const auto& [name, f] : rows)
    std::printf("  %-24s %.4f / %.3f\n", name, test::rocAuc(res.samples, f),
                test::specificityAtRecall(res.samples, f, 0.98));
  EXPECT_GT(test::rocAuc(res.samples, c), test::rocAuc(res.samples, plain));
  EXPECT_GT(test::specificityAtRecall(res.samples, c, 0.98),
            test::specificityAtRecall(res.samples, plain, 0.98));
}

}  // namespace
}  // namespace tread
