#include "tread/features/SquaredExponentialGp.hpp"

#include <cmath>
#include <numbers>
#include <vector>

namespace tread {

double SquaredExponentialGp::kernel(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  const double l2 = hyper_.length_scale * hyper_.length_scale;
  return hyper_.signal_sigma * hyper_.signal_sigma * std::exp(-0.5 * (a - b).squaredNorm() / l2);
}

bool SquaredExponentialGp::fit(std::span<const Eigen::Vector2d> x, std::span<const double> z,
                               double prior_mean, std::span<const double> extra_variance) {
  have_precision_ = false;
  const auto n = static_cast<Eigen::Index>(x.size());
  if (n == 0 || z.size() != x.size() || (!extra_variance.empty() && extra_variance.size() != x.size())) {
    x_.resize(0, 2);
    return false;
  }
  x_.resize(n, 2);
  y_.resize(n);
  prior_mean_ = prior_mean;
  for (Eigen::Index i = 0; i < n; ++i) {
    x_.row(i) = x[static_cast<size_t>(i)].transpose();
    y_(i) = z[static_cast<size_t>(i)] - prior_mean;
  }
  Eigen::MatrixXd k(n, n);
  const double sn2 = hyper_.noise_sigma * hyper_.noise_sigma;
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j <= i; ++j) {
      const double v = kernel(x_.row(i).transpose(), x_.row(j).transpose());
      k(i, j) = v;
      k(j, i) = v;
    }
    k(i, i) += sn2 + (extra_variance.empty() ? 0.0 : extra_variance[static_cast<size_t>(i)]);
  }
  llt_.compute(k);
  if (llt_.info() != Eigen::Success) {
    x_.resize(0, 2);
    return false;
  }
  alpha_ = llt_.solve(y_);
  return true;
}

double SquaredExponentialGp::mean(const Eigen::Vector2d& x) const {
  double m = prior_mean_;
  for (Eigen::Index i = 0; i < x_.rows(); ++i) m += kernel(x, x_.row(i).transpose()) * alpha_(i);
  return m;
}

void SquaredExponentialGp::predict(const Eigen::Vector2d& x, double& mean, double& variance) const {
  Eigen::VectorXd ks(x_.rows());
  for (Eigen::Index i = 0; i < x_.rows(); ++i) ks(i) = kernel(x, x_.row(i).transpose());
  mean = prior_mean_ + ks.dot(alpha_);
  const Eigen::VectorXd v = llt_.matrixL().solve(ks);
  variance = std::max(0.0, hyper_.signal_sigma * hyper_.signal_sigma - v.squaredNorm());
}

double SquaredExponentialGp::logMarginalLikelihood() const {
  const auto n = static_cast<double>(x_.rows());
  const double logdet = 2.0 * llt_.matrixLLT().diagonal().array().log().sum();
  return -0.5 * y_.dot(alpha_) - 0.5 * logdet - 0.5 * n * std::log(2.0 * std::numbers::pi);
}

Eigen::Vector3d SquaredExponentialGp::logMarginalLikelihoodGradient() const {
  ensurePrecision();
  const Eigen::Index n = x_.rows();
  // dL/dtheta = 0.5 tr((alpha alpha^T - K^-1) dK/dtheta) (Rasmussen & Williams Eq. 5.9).
  const double l2 = hyper_.length_scale * hyper_.length_scale;
  const double sn2 = hyper_.noise_sigma * hyper_.noise_sigma;
  double g_sf = 0.0, g_l = 0.0, g_sn = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      const double w = alpha_(i) * alpha_(j) - precision_(i, j);
      const double r2 = (x_.row(i) - x_.row(j)).squaredNorm();
      const double kf = hyper_.signal_sigma * hyper_.signal_sigma * std::exp(-0.5 * r2 / l2);
      g_sf += w * 2.0 * kf;
      g_l += w * kf * r2 / l2;
    }
    g_sn += (alpha_(i) * alpha_(i) - precision_(i, i)) * 2.0 * sn2;
  }
  return {0.5 * g_sf, 0.5 * g_l, 0.5 * g_sn};
}

void SquaredExponentialGp::ensurePrecision() const {
  if (have_precision_) return;
  precision_ = llt_.solve(Eigen::MatrixXd::Identity(x_.rows(), x_.rows()));
  have_precision_ = true;
}

void SquaredExponentialGp::leaveOutMeans(std::span<const uint8_t> excluded,
                                         std::span<const Eigen::Vector2d> queries,
                                         std::span<double> out) const {
  const Eigen::Index n = x_.rows();
  Eigen::VectorXd beta = alpha_;
  std::vector<Eigen::Index> s;
  for (Eigen::Index i = 0; i < n; ++i)
    if (static_cast<size_t>(i) < excluded.size() && excluded[static_cast<size_t>(i)]) s.push_back(i);
  if (!s.empty()) {
    ensurePrecision();
    const auto m = static_cast<Eigen::Index>(s.size());
    Eigen::MatrixXd pss(m, m);
    Eigen::VectorXd as(m);
    for (Eigen::Index a = 0; a < m; ++a) {
      as(a) = alpha_(s[static_cast<size_t>(a)]);
      for (Eigen::Index b = 0; b < m; ++b)
        pss(a, b) = precision_(s[static_cast<size_t>(a)], s[static_cast<size_t>(b)]);
    }
    const Eigen::VectorXd v = pss.ldlt().solve(as);
    for (Eigen::Index a = 0; a < m; ++a) beta -= precision_.col(s[static_cast<size_t>(a)]) * v(a);
    for (Eigen::Index a = 0; a < m; ++a) beta(s[static_cast<size_t>(a)]) = 0.0;
  }
  for (size_t q = 0; q < queries.size(); ++q) {
    double m = prior_mean_;
    for (Eigen::Index i = 0; i < n; ++i)
      if (beta(i) != 0.0) m += kernel(queries[q], x_.row(i).transpose()) * beta(i);
    out[q] = m;
  }
}

}  // namespace tread
