#include "tread/svdd/FeatureScaler.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace tread {
namespace {

Eigen::MatrixXd column(const std::vector<double>& v) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(v.size()), 1);
  for (size_t i = 0; i < v.size(); ++i) m(static_cast<Eigen::Index>(i), 0) = v[i];
  return m;
}

TEST(FeatureScaler, NamesTransformsAndSigns) {
  for (const char* n : {"d", "r", "residual", "step", "score"})
    EXPECT_TRUE(FeatureScaler::isKnownFeature(n)) << n;
  EXPECT_FALSE(FeatureScaler::isKnownFeature("h"));
  EXPECT_EQ(FeatureScaler::transformFor("d"), FeatureTransform::Sqrt);
  EXPECT_EQ(FeatureScaler::transformFor("r"), FeatureTransform::Sqrt);
  EXPECT_EQ(FeatureScaler::transformFor("residual"), FeatureTransform::Identity);
  EXPECT_EQ(FeatureScaler::transformFor("step"), FeatureTransform::Sqrt);
  EXPECT_EQ(FeatureScaler::transformFor("score"), FeatureTransform::Identity);
  EXPECT_FALSE(FeatureScaler::isNonnegative("residual"));
  EXPECT_TRUE(FeatureScaler::isNonnegative("d"));
  EXPECT_TRUE(FeatureScaler::isNonnegative("score"));
  // Folded deviations (mirrored in training) are the magnitudes of one signed deviation; step is a range.
  EXPECT_TRUE(FeatureScaler::isFoldedDeviation("d"));
  EXPECT_TRUE(FeatureScaler::isFoldedDeviation("r"));
  EXPECT_TRUE(FeatureScaler::isFoldedDeviation("score"));
  EXPECT_FALSE(FeatureScaler::isFoldedDeviation("step"));
  EXPECT_FALSE(FeatureScaler::isFoldedDeviation("residual"));
  auto scaler = FeatureScaler::fromScales({{"d", FeatureTransform::Sqrt, 1.0},
                                           {"step", FeatureTransform::Sqrt, 1.0},
                                           {"residual", FeatureTransform::Identity, 1.0}});
  ASSERT_TRUE(scaler) << scaler.status().message();
  EXPECT_EQ(scaler->foldedDeviationFlags(), (std::vector<uint8_t>{1, 0, 0}));
  EXPECT_EQ(scaler->nonnegativeFlags(), (std::vector<uint8_t>{1, 1, 0}));
}

TEST(FeatureScaler, MadScaleOfTheSquareRootMatchesAHandComputation) {
  // d = {0, 1, 4, 9, 16}: sqrt {0, 1, 2, 3, 4}, median 2, |dev| {2, 1, 0, 1, 2}, MAD 1.
  // residual = {1, 2, 3, 4, 100}: median 3, |dev| {2, 1, 0, 1, 97}, MAD 1 (the outlier does not move it).
  Eigen::MatrixXd raw(5, 2);
  raw << 0, 1, 1, 2, 4, 3, 9, 4, 16, 100;
  auto s = FeatureScaler::fit({"d", "residual"}, raw);
  ASSERT_TRUE(s) << s.status().message();
  ASSERT_EQ(s->dimension(), 2);
  EXPECT_NEAR(s->scales()[0].scale, 1.4826, 1e-12);
  EXPECT_NEAR(s->scales()[1].scale, 1.4826, 1e-12);
  EXPECT_EQ(s->scales()[0].transform, FeatureTransform::Sqrt);
  EXPECT_TRUE(s->scales()[0].nonnegative);
  EXPECT_FALSE(s->scales()[1].nonnegative);
  EXPECT_EQ(s->names(), (std::vector<std::string>{"d", "residual"}));
  EXPECT_EQ(s->nonnegativeFlags(), (std::vector<uint8_t>{1, 0}));
  const double x[2] = {9.0, -3.0};
  double y[2];
  s->apply(x, y);
  EXPECT_NEAR(y[0], 3.0 / 1.4826, 1e-12);   // sqrt, then scale
  EXPECT_NEAR(y[1], -3.0 / 1.4826, 1e-12);  // no centering
  const Eigen::MatrixXd all = s->apply(raw);
  for (Eigen::Index i = 0; i < raw.rows(); ++i) {
    double row[2];
    const double in[2] = {raw(i, 0), raw(i, 1)};
    s->apply(in, row);
    EXPECT_EQ(all(i, 0), row[0]);
    EXPECT_EQ(all(i, 1), row[1]);
  }
}

TEST(FeatureScaler, EvenCountMedianAveragesTheMiddlePair) {
  // score (an identity feature) = {1, 2, 4, 8}: median 3, |dev| {2, 1, 1, 5}, median 1.5.
  auto s = FeatureScaler::fit({"score"}, column({1, 2, 4, 8}));
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->scales()[0].scale, 1.4826 * 1.5, 1e-12);
}

TEST(FeatureScaler, ZeroMadFallsBackToTheMeanAbsoluteDeviation) {
  // score = {0 x6, 1, 2}: median 0 and MAD 0, yet not constant. Mean 0.375, mean |dev| 0.5625.
  auto s = FeatureScaler::fit({"score"}, column({0, 0, 0, 0, 0, 0, 1, 2}));
  ASSERT_TRUE(s) << s.status().message();
  EXPECT_NEAR(s->scales()[0].scale, 1.2533141373155001 * 0.5625, 1e-12);
}

TEST(FeatureScaler, NegativeSquaredRatioFromRoundingMapsToZero) {
  auto s = FeatureScaler::fit({"r"}, column({-1e-17, 1, 4, 9}));
  ASSERT_TRUE(s);
  const double x = -1e-17;
  double y = 1.0;
  s->apply(&x, &y);
  EXPECT_EQ(y, 0.0);
}

void expectBadInput(const Expected<FeatureScaler>& s, const std::string& fragment) {
  ASSERT_FALSE(s) << "expected BadInput with '" << fragment << "'";
  EXPECT_EQ(s.status().code(), StatusCode::BadInput);
  EXPECT_NE(s.status().message().find(fragment), std::string::npos) << s.status().message();
}

TEST(FeatureScaler, FitRefusesBadInput) {
  Eigen::MatrixXd ok(3, 1);
  ok << 1, 2, 3;
  expectBadInput(FeatureScaler::fit({"height"}, ok), "unknown feature 'height'");
  expectBadInput(FeatureScaler::fit({}, Eigen::MatrixXd(3, 0)), "no feature names");
  expectBadInput(FeatureScaler::fit({"d", "d"}, Eigen::MatrixXd::Ones(3, 2)), "twice");
  expectBadInput(FeatureScaler::fit({"d", "r"}, ok), "1 feature columns for 2 names");
  expectBadInput(FeatureScaler::fit({"d"}, column({1})), "at least 2 samples");

  Eigen::MatrixXd nan(4, 2);
  nan << 1, 1, 2, 2, 3, std::numeric_limits<double>::quiet_NaN(), 4, 4;
  expectBadInput(FeatureScaler::fit({"d", "residual"}, nan), "feature 'residual' is nan in sample row 2");
  Eigen::MatrixXd inf = Eigen::MatrixXd::Ones(3, 1);
  inf(1, 0) = std::numeric_limits<double>::infinity();
  expectBadInput(FeatureScaler::fit({"score"}, inf), "feature 'score' is inf in sample row 1");

  Eigen::MatrixXd constant(1234, 2);
  for (Eigen::Index i = 0; i < constant.rows(); ++i) constant.row(i) << static_cast<double>(i), 0.01;
  expectBadInput(FeatureScaler::fit({"d", "step"}, constant),
                 "feature 'step' is constant (0.01) over all 1234 samples");
  expectBadInput(FeatureScaler::fit({"d", "step"}, Eigen::MatrixXd::Constant(7, 2, 0.5)),
                 "all 7 samples are identical");
}

TEST(FeatureScaler, FromScalesValidatesAndTakesTheSignFromTheName) {
  auto ok = FeatureScaler::fromScales(
      {{"d", FeatureTransform::Sqrt, 2.0, false}, {"residual", FeatureTransform::Identity, 0.01, true}});
  ASSERT_TRUE(ok) << ok.status().message();
  EXPECT_TRUE(ok->scales()[0].nonnegative);
  EXPECT_FALSE(ok->scales()[1].nonnegative);
  const double x[2] = {16.0, 0.02};
  double y[2];
  ok->apply(x, y);
  EXPECT_DOUBLE_EQ(y[0], 2.0);
  EXPECT_DOUBLE_EQ(y[1], 2.0);

  expectBadInput(FeatureScaler::fromScales({}), "no feature names");
  expectBadInput(FeatureScaler::fromScales({{"x", FeatureTransform::Identity, 1.0}}), "unknown feature 'x'");
  expectBadInput(FeatureScaler::fromScales({{"d", FeatureTransform::Identity, 1.0}}),
                 "transform identity, expected sqrt");
  expectBadInput(FeatureScaler::fromScales({{"residual", FeatureTransform::Sqrt, 1.0}}),
                 "transform sqrt, expected identity");
  expectBadInput(FeatureScaler::fromScales({{"score", FeatureTransform::Sqrt, 1.0}}),
                 "transform sqrt, expected identity");
  // A boundary trained before step took the square root still loads, and scores as it was trained.
  auto legacy = FeatureScaler::fromScales({{"step", FeatureTransform::Identity, 0.5}});
  ASSERT_TRUE(legacy) << legacy.status().message();
  const double h = 0.04;
  double y_legacy = 0.0;
  legacy->apply(&h, &y_legacy);
  EXPECT_DOUBLE_EQ(y_legacy, 0.08);
  auto current = FeatureScaler::fromScales({{"step", FeatureTransform::Sqrt, 0.5}});
  ASSERT_TRUE(current) << current.status().message();
  double y_current = 0.0;
  current->apply(&h, &y_current);
  EXPECT_DOUBLE_EQ(y_current, 0.4);
  for (double bad :
       {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()})
    expectBadInput(FeatureScaler::fromScales({{"step", FeatureTransform::Identity, bad}}), "has scale");
  expectBadInput(FeatureScaler::fromScales(
                     {{"step", FeatureTransform::Identity, 1.0}, {"step", FeatureTransform::Identity, 1.0}}),
                 "twice");
}

}  // namespace
}  // namespace tread
