#include "tread/features/SquaredExponentialGp.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Dense>

namespace tread {
namespace {

struct Data {
  std::vector<Eigen::Vector2d> x;
  std::vector<double> z;
};

Data sample(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.003);
  Data d;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d p(u(rng), 0.3 * u(rng));
    d.x.push_back(p);
    d.z.push_back(0.1 + 0.02 * std::sin(3.0 * p.x()) + noise(rng));
  }
  return d;
}

TEST(SquaredExponentialGp, MeanAndVarianceMatchTheDirectFormula) {
  const GpHyperparameters h{0.03, 0.4, 0.004};
  const Data d = sample(25, 1);
  SquaredExponentialGp gp(h);
  ASSERT_TRUE(gp.fit(d.x, d.z, 0.1));
  const int n = 25;
  Eigen::MatrixXd k(n, n);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) {
    y(i) = d.z[static_cast<size_t>(i)] - 0.1;
    for (int j = 0; j < n; ++j) {
      const double r2 = (d.x[static_cast<size_t>(i)] - d.x[static_cast<size_t>(j)]).squaredNorm();
      k(i, j) = h.signal_sigma * h.signal_sigma * std::exp(-0.5 * r2 / (h.length_scale * h.length_scale)) +
                (i == j ? h.noise_sigma * h.noise_sigma : 0.0);
    }
  }
  const Eigen::MatrixXd kinv = k.inverse();
  for (const Eigen::Vector2d& q : {Eigen::Vector2d(0.1, 0.05), Eigen::Vector2d(1.5, -0.2)}) {
    Eigen::VectorXd ks(n);
    for (int i = 0; i < n; ++i) ks(i) = gp.kernel(q, d.x[static_cast<size_t>(i)]);
    const double mean = 0.1 + ks.dot(kinv * y);
    const double var = h.signal_sigma * h.signal_sigma - ks.dot(kinv * ks);
    double m = 0.0, v = 0.0;
    gp.predict(q, m, v);
    EXPECT_NEAR(m, mean, 1e-10);
    EXPECT_NEAR(v, var, 1e-10);
    EXPECT_NEAR(gp.mean(q), mean, 1e-10);
  }
}

TEST(SquaredExponentialGp, LeaveOutMeansEqualARefitWithoutThosePoints) {
  const GpHyperparameters h{0.03, 0.4, 0.004};
  const Data d = sample(30, 2);
  SquaredExponentialGp full(h);
  ASSERT_TRUE(full.fit(d.x, d.z, 0.1));
  std::vector<uint8_t> excluded(30, 0);
  Data kept;
  for (int i = 0; i < 30; ++i) {
    excluded[static_cast<size_t>(i)] = (i % 3 == 0) ? 1 : 0;
    if (!excluded[static_cast<size_t>(i)]) {
      kept.x.push_back(d.x[static_cast<size_t>(i)]);
      kept.z.push_back(d.z[static_cast<size_t>(i)]);
    }
  }
  SquaredExponentialGp sub(h);
  ASSERT_TRUE(sub.fit(kept.x, kept.z, 0.1));
  const std::vector<Eigen::Vector2d> q = {d.x[0], d.x[3], {0.2, 0.1}};
  std::vector<double> out(3);
  full.leaveOutMeans(excluded, q, out);
  for (size_t i = 0; i < q.size(); ++i) EXPECT_NEAR(out[i], sub.mean(q[i]), 1e-9);
}

/// The analytic gradient of the log marginal likelihood with respect to (log sf, log l, log sn) against
/// central differences, with each point's extra variance v (empty: sn alone).
void expectGradientMatchesFiniteDifferences(const Data& d, const GpHyperparameters& h,
                                            const std::vector<double>& v = {}) {
  SquaredExponentialGp gp(h);
  ASSERT_TRUE(gp.fit(d.x, d.z, 0.1, v));
  const Eigen::Vector3d g = gp.logMarginalLikelihoodGradient();
  const double eps = 1e-5;
  for (int k = 0; k < 3; ++k) {
    double lp = 0.0, lm = 0.0;
    for (int sgn : {1, -1}) {
      GpHyperparameters hh = h;
      double* p = k == 0 ? &hh.signal_sigma : k == 1 ? &hh.length_scale : &hh.noise_sigma;
      *p *= std::exp(sgn * eps);
      SquaredExponentialGp g2(hh);
      ASSERT_TRUE(g2.fit(d.x, d.z, 0.1, v));
      (sgn > 0 ? lp : lm) = g2.logMarginalLikelihood();
    }
    EXPECT_NEAR(g(k), (lp - lm) / (2 * eps), 1e-4 * std::max(1.0, std::abs(g(k))));
  }
}

TEST(SquaredExponentialGp, GradientMatchesFiniteDifferences) {
  expectGradientMatchesFiniteDifferences(sample(20, 3), {0.03, 0.4, 0.004});
}

TEST(SquaredExponentialGp, PerPointNoiseMatchesTheDirectFormulaAndItsGradient) {
  // Heteroscedastic noise: K + sn^2 I + diag(v). The mean is the direct formula's, and the gradient with
  // respect to (log sf, log l, log sn) still matches finite differences (v does not depend on them).
  const GpHyperparameters h{0.03, 0.4, 0.004};
  const Data d = sample(20, 4);
  std::vector<double> v;
  for (int i = 0; i < 20; ++i) v.push_back(i % 2 ? 1e-4 : 4e-6);
  SquaredExponentialGp gp(h);
  ASSERT_TRUE(gp.fit(d.x, d.z, 0.1, v));
  const int n = 20;
  Eigen::MatrixXd k(n, n);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) {
    y(i) = d.z[static_cast<size_t>(i)] - 0.1;
    for (int j = 0; j < n; ++j)
      k(i, j) = gp.kernel(d.x[static_cast<size_t>(i)], d.x[static_cast<size_t>(j)]) +
                (i == j ? h.noise_sigma * h.noise_sigma + v[static_cast<size_t>(i)] : 0.0);
  }
  const Eigen::Vector2d q(0.2, 0.05);
  Eigen::VectorXd ks(n);
  for (int i = 0; i < n; ++i) ks(i) = gp.kernel(q, d.x[static_cast<size_t>(i)]);
  EXPECT_NEAR(gp.mean(q), 0.1 + ks.dot(k.inverse() * y), 1e-10);
  SquaredExponentialGp plain(h);
  ASSERT_TRUE(plain.fit(d.x, d.z, 0.1));
  EXPECT_GT(std::abs(plain.mean(q) - gp.mean(q)), 1e-6);  // the noise changed something
  expectGradientMatchesFiniteDifferences(d, h, v);
}

TEST(SquaredExponentialGp, EmptyOrMismatchedInputIsRefused) {
  SquaredExponentialGp gp;
  EXPECT_FALSE(gp.fit({}, {}, 0.0));
  const std::vector<Eigen::Vector2d> x = {{0, 0}};
  const std::vector<double> z = {0.0, 1.0};
  EXPECT_FALSE(gp.fit(x, z, 0.0));
  const std::vector<double> z1 = {0.0};
  const std::vector<double> v2 = {1e-4, 1e-4};
  EXPECT_FALSE(gp.fit(x, z1, 0.0, v2));
}

}  // namespace
}  // namespace tread
