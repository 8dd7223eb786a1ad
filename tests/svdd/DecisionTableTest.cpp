#include "tread/svdd/DecisionTable.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace tread {
namespace {

Eigen::MatrixXd gaussianCloud(int n, int dims, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd x(n, dims);
  for (int i = 0; i < n; ++i) {
    x(i, 0) = std::abs(normal(rng));  // like sqrt(d): nonnegative, heavy toward 0
    for (int k = 1; k < dims; ++k) x(i, k) = normal(rng);
  }
  return x;
}

std::vector<uint8_t> flags(int dims) {
  std::vector<uint8_t> f(static_cast<size_t>(dims), 0);
  f[0] = 1;
  return f;
}

struct Agreement {
  int64_t points = 0, disagree = 0, disagree_far = 0, interpolated = 0;
};

/// Compares the table's label with libsvm's on uniform points over the box and 40 % beyond each side, plus
/// points jittered around the support vectors (they lie on the boundary, where labels are hardest).
Agreement compare(const SvddModel& model, const DecisionTable& table, const FeatureBox& box,
                  const Eigen::MatrixXd& x, int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.4, 1.4);
  std::normal_distribution<double> jitter(0.0, 0.05);
  std::uniform_int_distribution<Eigen::Index> pick(0, x.rows() - 1);
  const int dims = box.dimension();
  Agreement a;
  std::vector<double> z(static_cast<size_t>(dims));
  for (int i = 0; i < n; ++i) {
    const bool near = i % 5 == 0;
    const Eigen::Index row = pick(rng);
    for (int k = 0; k < dims; ++k)
      z[static_cast<size_t>(k)] =
          near ? x(row, k) + jitter(rng) : box.lower(k) + u(rng) * (box.upper(k) - box.lower(k));
    const double lib = model.libsvmDecision(z.data());
    const double s = table.score(z.data());
    ++a.points;
    if (s != model.score(z.data())) ++a.interpolated;
    if ((s > 0.0) != (lib > 0.0)) {
      ++a.disagree;
      if (std::abs(lib) > 0.01 * model.rho()) ++a.disagree_far;
    }
  }
  return a;
}

void expectAgreement(const SvddParams& params, int dims, int resolution) {
  const Eigen::MatrixXd x = gaussianCloud(3000, dims, 21);
  auto trained = SvddModel::train(x, params);
  ASSERT_TRUE(trained) << trained.status().message();
  auto model = std::make_shared<const SvddModel>(std::move(*trained));
  const FeatureBox box = FeatureBox::fromSamples(x, flags(dims));
  const DecisionTable table = DecisionTable::build(model, box, resolution);
  ASSERT_TRUE(table.tabulated());
  const Agreement a = compare(*model, table, box, x, 150000, 4);
  ::testing::Test::RecordProperty("disagree", std::to_string(a.disagree));
  ::testing::Test::RecordProperty("interpolated", std::to_string(a.interpolated));
  EXPECT_LE(a.disagree, a.points / 1000) << a.disagree << " of " << a.points;
  EXPECT_EQ(a.disagree_far, 0);
  EXPECT_GT(a.interpolated, a.points / 3);  // the table, not the exact path, answered most points
  EXPECT_GT(table.maxGuard(), 0.0);
}

TEST(DecisionTable, TwoDimensionalTableAgreesWithLibsvm) {
  expectAgreement({0.5, 0.003}, 2, 256);
}

TEST(DecisionTable, NarrowKernelAndCoarseGridStillAgree) {
  expectAgreement({4.0, 0.01}, 2, 64);
}

TEST(DecisionTable, OneDimensionalTableAgreesWithLibsvm) {
  expectAgreement({1.0, 0.005}, 1, 256);
}

TEST(DecisionTable, MoreThanTwoDimensionsFallBackToExact) {
  const Eigen::MatrixXd x = gaussianCloud(800, 3, 5);
  auto trained = SvddModel::train(x, {0.5, 0.01});
  ASSERT_TRUE(trained);
  auto model = std::make_shared<const SvddModel>(std::move(*trained));
  const DecisionTable table = DecisionTable::build(model, FeatureBox::fromSamples(x, flags(3)));
  EXPECT_FALSE(table.tabulated());
  EXPECT_EQ(table.maxGuard(), 0.0);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  for (int i = 0; i < 1000; ++i) {
    const double z[3] = {u(rng), u(rng), u(rng)};
    EXPECT_EQ(table.score(z), model->score(z));
  }
}

TEST(DecisionTable, OutsideTheBoxIsExact) {
  const Eigen::MatrixXd x = gaussianCloud(1000, 2, 6);
  auto trained = SvddModel::train(x, {0.5, 0.01});
  ASSERT_TRUE(trained);
  auto model = std::make_shared<const SvddModel>(std::move(*trained));
  const FeatureBox box = FeatureBox::fromSamples(x, flags(2));
  const DecisionTable table = DecisionTable::build(model, box, 32);
  ASSERT_TRUE(table.tabulated());
  const double outside[][2] = {
      {-0.1, 0.0}, {box.upper(0) + 1e-9, 0.0}, {0.5, box.lower(1) - 1.0}, {0.5, box.upper(1) * 3}};
  for (const auto& z : outside) EXPECT_EQ(table.score(z), model->score(z));
  const double inside[2] = {0.5 * box.upper(0), 0.0};
  EXPECT_GT(table.score(inside), 0.0);
}

TEST(DecisionTable, BoxOfAnotherDimensionGivesTheExactPath) {
  const Eigen::MatrixXd x = gaussianCloud(500, 2, 2);
  auto trained = SvddModel::train(x, {0.5, 0.02});
  ASSERT_TRUE(trained);
  auto model = std::make_shared<const SvddModel>(std::move(*trained));
  const DecisionTable table = DecisionTable::build(model, FeatureBox::fromSamples(x.leftCols(1), flags(1)));
  EXPECT_FALSE(table.tabulated());
  const double z[2] = {0.3, 0.1};
  EXPECT_EQ(table.score(z), model->score(z));
}

TEST(DecisionTable, DefaultConstructedHasNoModelAndScoresNaN) {
  const DecisionTable table;
  EXPECT_FALSE(table.tabulated());
  const double z[2] = {0.0, 0.0};
  EXPECT_TRUE(std::isnan(table.score(z)));
  EXPECT_TRUE(std::isnan(DecisionTable::build(nullptr, FeatureBox{}).score(z)));
}

}  // namespace
}  // namespace tread
