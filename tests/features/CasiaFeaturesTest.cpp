#include <cstdio>

#include <gtest/gtest.h>

#include "CasiaEvaluation.hpp"
#include "TestData.hpp"

namespace tread {
namespace {

TEST(CasiaFeatures, GroundResidualBeatsThePlainNeighbourStepInAuc) {
  TREAD_REQUIRE_SHARED_DATA("casia-curb-vlp16");
  const auto res =
      test::evaluateCasia(test::sharedDataDir() / "casia-curb-vlp16", test::casiaFeatureConfig());
  EXPECT_EQ(res.frames, 10);
  EXPECT_EQ(res.lost_binning, 0);
  ASSERT_EQ(res.labelled, 2717);  // README: 2,336 road + 381 curb
  const auto r = [](const test::CasiaSample& s) { return s.r; };
  const auto e = [](const test::CasiaSample& s) { return s.abs_residual; };
  const auto d = [](const test::CasiaSample& s) { return s.d; };
  const auto step = [](const test::CasiaSample& s) { return s.neighbour_step; };
  const double auc_e = test::rocAuc(res.samples, e), auc_step = test::rocAuc(res.samples, step);
  std::printf(
      "CASIA AUC / specificity at road recall 0.98:\n  r %.4f / %.4f\n  |e - m_t| %.4f / %.4f\n"
      "  d %.4f / %.4f\n  neighbour step %.4f / %.4f\n",
      test::rocAuc(res.samples, r), test::specificityAtRecall(res.samples, r, 0.98), auc_e,
      test::specificityAtRecall(res.samples, e, 0.98), test::rocAuc(res.samples, d),
      test::specificityAtRecall(res.samples, d, 0.98), auc_step,
      test::specificityAtRecall(res.samples, step, 0.98));
  EXPECT_GT(auc_e, auc_step);
  EXPECT_GT(test::specificityAtRecall(res.samples, e, 0.98),
            test::specificityAtRecall(res.samples, step, 0.98));
}

}  // namespace
}  // namespace tread
