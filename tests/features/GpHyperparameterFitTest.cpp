#include "tread/features/GpHyperparameterFit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "tread/features/SquaredExponentialGp.hpp"

namespace tread {
namespace {

const GpHyperparameters kTruth{0.03, 0.4, 0.004};  // sf, l, sn [m]
const GpHyperparameters kStart{0.01, 1.5, 0.02};   // a factor 3-5 off in each

/// Ground points along a scan line: `n` points at uniform random positions over 6 m of the line
/// y = 0.3 x (15 length scales), heights drawn from the GP with hyperparameters `h` plus a per-set offset.
GpTrainingSet drawSet(std::mt19937& rng, int n, const GpHyperparameters& h, double offset) {
  std::uniform_real_distribution<double> u(0.0, 6.0 / std::hypot(1.0, 0.3));
  std::normal_distribution<double> g(0.0, 1.0);
  GpTrainingSet s;
  for (int i = 0; i < n; ++i) {
    const double x = u(rng);
    s.xy.emplace_back(x, 0.3 * x);
  }
  std::sort(s.xy.begin(), s.xy.end(), [](const auto& a, const auto& b) { return a.x() < b.x(); });
  SquaredExponentialGp kernel(h);
  Eigen::MatrixXd k(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      k(i, j) = kernel.kernel(s.xy[static_cast<size_t>(i)], s.xy[static_cast<size_t>(j)]);
  // Points 2.4 cm apart with l = 0.4 m make K singular in double precision: a jitter of 1e-8 sf^2 (a
  // standard deviation of 3e-6 m, 1/1000 of sn) lets the Cholesky factor exist.
  k.diagonal().array() += 1e-8 * h.signal_sigma * h.signal_sigma;
  const Eigen::MatrixXd l = k.llt().matrixL();
  Eigen::VectorXd xi(n), eta(n);
  for (int i = 0; i < n; ++i) xi(i) = g(rng);
  for (int i = 0; i < n; ++i) eta(i) = g(rng);
  const Eigen::VectorXd f = l * xi;
  for (int i = 0; i < n; ++i) s.z.push_back(offset + f(i) + h.noise_sigma * eta(i));
  return s;
}

std::vector<GpTrainingSet> drawSets(unsigned seed, int sets, int n) {
  std::mt19937 rng(seed);
  std::vector<GpTrainingSet> out;
  for (int k = 0; k < sets; ++k) out.push_back(drawSet(rng, n, kTruth, -0.7 + 0.05 * k));
  return out;
}

double medianOf(std::vector<double> z) {
  std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(z.size() / 2), z.end());
  return z[z.size() / 2];
}

/// What the fit maximises: the summed log marginal likelihood, each set about its median, and its gradient
/// with respect to (log sf, log l, log sn).
double summedLogLikelihood(const std::vector<GpTrainingSet>& sets, const GpHyperparameters& h,
                           Eigen::Vector3d* gradient = nullptr) {
  double total = 0.0;
  if (gradient) gradient->setZero();
  for (const auto& s : sets) {
    SquaredExponentialGp gp(h);
    EXPECT_TRUE(gp.fit(s.xy, s.z, medianOf(s.z)));
    total += gp.logMarginalLikelihood();
    if (gradient) *gradient += gp.logMarginalLikelihoodGradient();
  }
  return total;
}

Eigen::Vector3d logParams(const GpHyperparameters& h) {
  return {std::log(h.signal_sigma), std::log(h.length_scale), std::log(h.noise_sigma)};
}
GpHyperparameters fromLog(const Eigen::Vector3d& p) {
  return {std::exp(p(0)), std::exp(p(1)), std::exp(p(2))};
}

/// Standard errors of (log sf, log l, log sn) at the truth from the Fisher information of the sets' inputs,
/// I_ij = 1/2 sum_sets tr(K^-1 dK/di K^-1 dK/dj) (Rasmussen & Williams Eq. 5.9's second derivative).
Eigen::Vector3d fisherStandardErrors(const std::vector<GpTrainingSet>& sets, const GpHyperparameters& h) {
  Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
  for (const auto& s : sets) {
    const auto n = static_cast<Eigen::Index>(s.xy.size());
    Eigen::MatrixXd kf(n, n), r2(n, n);
    SquaredExponentialGp kernel(h);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j) {
        kf(i, j) = kernel.kernel(s.xy[static_cast<size_t>(i)], s.xy[static_cast<size_t>(j)]);
        r2(i, j) = (s.xy[static_cast<size_t>(i)] - s.xy[static_cast<size_t>(j)]).squaredNorm();
      }
    Eigen::MatrixXd k = kf;
    k.diagonal().array() += h.noise_sigma * h.noise_sigma;
    const Eigen::MatrixXd kinv = k.llt().solve(Eigen::MatrixXd::Identity(n, n));
    const Eigen::MatrixXd d[3] = {2.0 * kf, kf.cwiseProduct(r2) / (h.length_scale * h.length_scale),
                                  2.0 * h.noise_sigma * h.noise_sigma * Eigen::MatrixXd::Identity(n, n)};
    Eigen::MatrixXd a[3];
    for (int i = 0; i < 3; ++i) a[i] = kinv * d[i];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) info(i, j) += 0.5 * (a[i].cwiseProduct(a[j].transpose())).sum();
  }
  return info.inverse().diagonal().cwiseSqrt();
}

constexpr int kSets = 4;
constexpr int kPoints = 250;

TEST(GpHyperparameterFit, RecoversTheHyperparametersDataWereDrawnWith) {
  // Per seed: 4 sets of 250 points (1,000 heights, 60 length scales). The Fisher standard errors of (log sf,
  // log l, log sn) are 0.105, 0.041, 0.023; over 40 seeds the errors' spread was 0.92, 1.19, 0.96 times
  // those and the largest error 2.7, 2.5, 3.0 of them. So: each recovered log-hyperparameter within 4 SE of
  // the truth, and the RMS over these 6 seeds (measured 1.14, 1.49, 1.43 SE) below 2 SE, so the band is not
  // the only thing keeping the estimates near the truth. sf comes out low on average (-0.06 in log over 40
  // seeds): each set's mean is fixed at its median instead of being estimated with the GP, which takes the
  // variance of the set's mean of f (~2.5 l / L of sf^2 here) out of the signal.
#ifdef TREAD_SANITIZE_BUILD
  const unsigned seeds[] = {1, 2, 3};  // a fit takes ~1 s in Release, several under the sanitizers
#else
  const unsigned seeds[] = {1, 2, 3, 4, 5, 6};
#endif
  const double count = static_cast<double>(std::size(seeds));
  const Eigen::Vector3d truth = logParams(kTruth);
  Eigen::Vector3d sum_sq = Eigen::Vector3d::Zero(), sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d se_mean = Eigen::Vector3d::Zero();
  for (unsigned seed : seeds) {
    const auto sets = drawSets(seed, kSets, kPoints);
    const Eigen::Vector3d se = fisherStandardErrors(sets, kTruth);
    se_mean += se / count;
    const GpFitResult res = GpHyperparameterFit::fit(sets, kStart);
    ASSERT_TRUE(res.converged) << "seed " << seed;
    EXPECT_GT(res.iterations, 1);
    const Eigen::Vector3d err = logParams(res.hyper) - truth;
    std::printf("seed %u: sf %.4f l %.3f sn %.5f (log errors %+.3f %+.3f %+.3f; SE %.3f %.3f %.3f), %d its\n",
                seed, res.hyper.signal_sigma, res.hyper.length_scale, res.hyper.noise_sigma, err(0), err(1),
                err(2), se(0), se(1), se(2), res.iterations);
    for (int i = 0; i < 3; ++i)
      EXPECT_LT(std::abs(err(i)), 4.0 * se(i)) << "seed " << seed << " parameter " << i;
    sum += err;
    sum_sq += err.cwiseAbs2();
  }
  const Eigen::Vector3d rms = (sum_sq / count).cwiseSqrt();
  std::printf("RMS log error %.3f %.3f %.3f, mean %+.3f %+.3f %+.3f, Fisher SE %.3f %.3f %.3f\n", rms(0),
              rms(1), rms(2), sum(0) / count, sum(1) / count, sum(2) / count, se_mean(0), se_mean(1),
              se_mean(2));
  for (int i = 0; i < 3; ++i) EXPECT_LT(rms(i), 2.0 * se_mean(i)) << "parameter " << i;
}

TEST(GpHyperparameterFit, StopsAtAMaximumOfTheSummedLikelihood) {
  const auto sets = drawSets(11, kSets, kPoints);
  const GpFitResult res = GpHyperparameterFit::fit(sets, kStart);
  ASSERT_TRUE(res.converged);
  // The reported likelihood is the summed one at the returned hyperparameters.
  Eigen::Vector3d g;
  const double at_fit = summedLogLikelihood(sets, res.hyper, &g);
  EXPECT_NEAR(res.log_likelihood, at_fit, 1e-6 * std::abs(at_fit));
  // Better than the start and than the truth itself (the maximum of this sample), worse a step away in every
  // direction: 0.05 in log is half a standard error of sf, 1.2 of l, 2 of sn.
  EXPECT_GT(at_fit, summedLogLikelihood(sets, kStart) + 100.0);
  EXPECT_GE(at_fit, summedLogLikelihood(sets, kTruth));
  const Eigen::Vector3d p = logParams(res.hyper);
  for (int i = 0; i < 3; ++i)
    for (double step : {-0.05, 0.05}) {
      Eigen::Vector3d q = p;
      q(i) += step;
      EXPECT_LT(summedLogLikelihood(sets, fromLog(q)), at_fit) << "parameter " << i << " step " << step;
    }
  // Stationary: a Newton step g_i SE_i^2 from the fit is a small fraction of a standard error, |g_i| SE_i <
  // 0.1 (measured 0.025, 0.006, 0.021), while at the start the gradient is ~1e2-1e3 per unit log.
  const Eigen::Vector3d se = fisherStandardErrors(sets, res.hyper);
  Eigen::Vector3d g_start;
  summedLogLikelihood(sets, kStart, &g_start);
  std::printf("gradient at the fit %.2e %.2e %.2e (x SE: %.3f %.3f %.3f), at the start %.2e %.2e %.2e\n",
              g(0), g(1), g(2), std::abs(g(0)) * se(0), std::abs(g(1)) * se(1), std::abs(g(2)) * se(2),
              g_start(0), g_start(1), g_start(2));
  for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(g(i)) * se(i), 0.1) << "parameter " << i;
  EXPECT_GT(g_start.norm(), 100.0);
}

TEST(GpHyperparameterFit, SummedGradientMatchesFiniteDifferences) {
  // The gradient the optimiser follows, at the scale it is used on (1,000 points), at the start and at the
  // truth: central differences of step 1e-5 in log, relative error 1e-4.
  const auto sets = drawSets(21, kSets, kPoints);
  for (const GpHyperparameters& h : {kStart, kTruth}) {
    Eigen::Vector3d g;
    summedLogLikelihood(sets, h, &g);
    const Eigen::Vector3d p = logParams(h);
    const double eps = 1e-5;
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d a = p, b = p;
      a(i) += eps;
      b(i) -= eps;
      const double fd =
          (summedLogLikelihood(sets, fromLog(a)) - summedLogLikelihood(sets, fromLog(b))) / (2 * eps);
      EXPECT_NEAR(g(i), fd, 1e-4 * std::max(1.0, std::abs(fd))) << "parameter " << i;
    }
  }
}

TEST(GpHyperparameterFit, WithEachPointsKnownNoiseItLearnsSnAsTheRest) {
  // The drawn sets (sn 4 mm) plus each point's own known noise: 10 mm on every other point, 1 mm on the rest
  // (near and far beams). Told that noise, the fit finds sn where it was drawn; not told, it takes the
  // beams' noise into sn.
  std::mt19937 rng(41);
  std::normal_distribution<double> g(0.0, 1.0);
  auto sets = drawSets(41, 6, 120);
  for (auto& s : sets)
    for (size_t i = 0; i < s.z.size(); ++i) {
      const double sigma = i % 2 ? 0.010 : 0.001;
      s.z[i] += sigma * g(rng);
      s.extra_variance.push_back(sigma * sigma);
    }
  const GpFitResult told = GpHyperparameterFit::fit(sets, kStart);
  for (auto& s : sets) s.extra_variance.clear();
  const GpFitResult untold = GpHyperparameterFit::fit(sets, kStart);
  ASSERT_TRUE(told.converged);
  ASSERT_TRUE(untold.converged);
  std::printf("sn told each point's noise %.2f mm, not told %.2f mm (drawn 4 mm)\n",
              told.hyper.noise_sigma * 1e3, untold.hyper.noise_sigma * 1e3);
  EXPECT_NEAR(std::log(told.hyper.noise_sigma), std::log(kTruth.noise_sigma), 0.2);
  EXPECT_GT(untold.hyper.noise_sigma, 1.5 * kTruth.noise_sigma);
  // A variance list of the wrong length makes its set unusable, like a height list of the wrong length.
  auto bad = sets;
  bad[0].extra_variance = {1e-6};
  const GpFitResult without0 =
      GpHyperparameterFit::fit(std::vector<GpTrainingSet>(sets.begin() + 1, sets.end()), kStart);
  const GpFitResult withbad = GpHyperparameterFit::fit(bad, kStart);
  EXPECT_EQ(withbad.log_likelihood, without0.log_likelihood);
}

TEST(GpHyperparameterFit, UnusableSetsAreIgnored) {
  auto sets = drawSets(31, 2, 120);
  const GpFitResult good = GpHyperparameterFit::fit(sets, kStart);
  ASSERT_TRUE(good.converged);
  // A set of 2 points and one with fewer heights than points change nothing.
  GpTrainingSet tiny{{{0, 0}, {1, 0}}, {0.0, 0.1}, {}};
  GpTrainingSet mismatched = sets[0];
  mismatched.z.pop_back();
  sets.push_back(tiny);
  sets.insert(sets.begin(), mismatched);
  const GpFitResult same = GpHyperparameterFit::fit(sets, kStart);
  ASSERT_TRUE(same.converged);
  EXPECT_EQ(same.hyper.signal_sigma, good.hyper.signal_sigma);
  EXPECT_EQ(same.hyper.length_scale, good.hyper.length_scale);
  EXPECT_EQ(same.hyper.noise_sigma, good.hyper.noise_sigma);
  EXPECT_EQ(same.log_likelihood, good.log_likelihood);
  // Nothing usable: not converged, the start returned.
  const GpFitResult none = GpHyperparameterFit::fit({tiny, mismatched}, kStart);
  EXPECT_FALSE(none.converged);
  EXPECT_EQ(none.hyper.signal_sigma, kStart.signal_sigma);
  EXPECT_EQ(none.hyper.length_scale, kStart.length_scale);
  EXPECT_EQ(none.hyper.noise_sigma, kStart.noise_sigma);
  EXPECT_EQ(none.iterations, 0);
  EXPECT_FALSE(GpHyperparameterFit::fit({}, kStart).converged);
}

}  // namespace
}  // namespace tread
