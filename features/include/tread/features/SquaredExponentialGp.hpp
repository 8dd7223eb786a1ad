#pragma once
/// @file SquaredExponentialGp.hpp
/// Exact Gaussian process regression z = f(x, y) with a squared-exponential kernel plus noise (Cholesky over
/// all training points): the reference for the fast ground surface and the marginal likelihood for fitting.

#include <cstdint>
#include <span>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "tread/features/FeatureConfig.hpp"

namespace tread {

/// k(a, b) = sf^2 exp(-|a - b|^2 / (2 l^2)); observations z = m0 + f + N(0, sn^2) with a constant prior mean
/// m0.
class SquaredExponentialGp {
 public:
  explicit SquaredExponentialGp(const GpHyperparameters& hyper = {}) : hyper_(hyper) {}

  void setHyperparameters(const GpHyperparameters& hyper) { hyper_ = hyper; }
  const GpHyperparameters& hyperparameters() const { return hyper_; }
  /// Kernel without the noise term.
  double kernel(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;

  /// Factorises K + sn^2 I + diag(extra_variance) over the training points.
  /// @param x inputs. @param z targets (same size). @param prior_mean m0.
  /// @param extra_variance per-point observation variance beyond sn^2 (heteroscedastic noise), or empty.
  /// @return false if there are no points, sizes differ, or the matrix is not positive definite.
  bool fit(std::span<const Eigen::Vector2d> x, std::span<const double> z, double prior_mean,
           std::span<const double> extra_variance = {});
  int size() const { return static_cast<int>(x_.rows()); }

  /// Posterior mean of z at x.
  double mean(const Eigen::Vector2d& x) const;
  /// Posterior mean and variance of the latent f at x (add sn^2 for a new observation).
  void predict(const Eigen::Vector2d& x, double& mean, double& variance) const;

  /// log p(z | X, hyperparameters).
  double logMarginalLikelihood() const;
  /// Gradient of logMarginalLikelihood with respect to (log sf, log l, log sn).
  Eigen::Vector3d logMarginalLikelihoodGradient() const;

  /// Exact posterior means at the queries from all training points except those flagged in `excluded`, by the
  /// Schur complement of the full precision matrix P = (K + sn^2 I)^-1:
  /// (K_RR)^-1 z_R = alpha_R - P_RS P_SS^-1 alpha_S, R the kept and S the excluded points.
  /// @param excluded one flag per training point. @param queries where to predict. @param out their means.
  void leaveOutMeans(std::span<const uint8_t> excluded, std::span<const Eigen::Vector2d> queries,
                     std::span<double> out) const;

 private:
  void ensurePrecision() const;

  GpHyperparameters hyper_;
  Eigen::MatrixX2d x_;
  Eigen::VectorXd y_;  ///< targets minus the prior mean
  double prior_mean_ = 0.0;
  // Built from a 1x1 identity so that copying an unfitted GP never reads Eigen's uninitialised info flag.
  Eigen::LLT<Eigen::MatrixXd> llt_{Eigen::MatrixXd::Identity(1, 1)};
  Eigen::VectorXd alpha_;
  mutable Eigen::MatrixXd precision_;
  mutable bool have_precision_ = false;
};

}  // namespace tread
