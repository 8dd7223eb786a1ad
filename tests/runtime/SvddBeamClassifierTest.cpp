// The SVDD decision's normalised margin (runtime/SvddBeamClassifier.hpp): 0 on the boundary, +1 at its
// centre, -1 far outside, whatever the kernel's width.
#include "tread/runtime/SvddBeamClassifier.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace tread {
namespace {

TEST(SvddBeamClassifier, TheMarginRunsFromMinusOneFarOutsideToPlusOneAtTheCentre) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd x(1500, 2);
  for (Eigen::Index i = 0; i < x.rows(); ++i) x.row(i) << normal(rng), normal(rng);
  for (double gamma : {0.02, 0.5}) {
    auto m = SvddModel::train(x, {gamma, 0.01});
    ASSERT_TRUE(m) << m.status().message();
    EXPECT_DOUBLE_EQ(svddNormalisedMargin(*m, 0.0), 0.0);
    EXPECT_DOUBLE_EQ(svddNormalisedMargin(*m, m->centreDepth()), 1.0) << gamma;
    EXPECT_DOUBLE_EQ(svddNormalisedMargin(*m, 2.0 * m->centreDepth()), 1.0) << "capped";
    EXPECT_TRUE(std::isnan(svddNormalisedMargin(*m, std::nan("")))) << "no score, no margin";
    const double far[2] = {1e3, 1e3};
    EXPECT_NEAR(svddNormalisedMargin(*m, m->score(far)), -1.0, 1e-9) << gamma;
    // The sample's middle is inside; for the wide kernel (the one training picks on real drives) it is deep
    // inside, where one scale for both sides put it a few hundredths from the boundary.
    const double middle[2] = {0.0, 0.0};
    EXPECT_GT(svddNormalisedMargin(*m, m->score(middle)), gamma < 0.1 ? 0.8 : 0.0) << gamma;
    if (gamma < 0.1) {
      EXPECT_LT(m->score(middle) / svddFarFieldDepth(*m), 0.2);
    }
  }
}

}  // namespace
}  // namespace tread
