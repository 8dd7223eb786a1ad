#pragma once
/// @file SvddModel.hpp
/// A trained one-class boundary: libsvm's nu one-class SVM with the RBF kernel, read in the paper's SVDD form
/// (section 3.3, eq. 8). With K(x, x) = 1 the nu one-class SVM and SVDD give the same boundary (Tax and
/// Duin), so libsvm's solver trains it and its text model format stores it. libsvm stays out of this header.

#include <memory>
#include <string>

#include <Eigen/Core>

#include "tread/core/Status.hpp"

namespace tread {

/// RBF width and outlier fraction: K(x, y) = exp(-gamma |x - y|^2) in scaled units; nu bounds from above the
/// fraction of training samples left outside the boundary.
struct SvddParams {
  double gamma = 0.5;
  double nu = 0.003;
};

/// Immutable after training or loading; copies share the support vectors (cheap, thread-safe to read).
class SvddModel {
 public:
  /// Trains on scaled samples (rows).
  /// @return BadInput for fewer than 2 rows, no columns, a NaN/inf value, gamma <= 0 or not finite, nu
  /// outside
  ///   (0, 1]; Internal if libsvm returns no model.
  static Expected<SvddModel> train(const Eigen::MatrixXd& scaled, const SvddParams& params);

  /// libsvm's decision value f(z) = sum_i a_i K(z, x_i) - rho (positive inside). z has dimension() values.
  double decisionValue(const double* z) const;
  /// The paper's eq. 8 form, R^2 - F(z) (positive = traversable), computed from the formula with
  /// beta_i = a_i / sum(a): F(z) = 1 - 2 sum_i beta_i K(z, x_i) + sum_ij beta_i beta_j K(x_i, x_j) and
  /// R^2 = 1 + sum_ij beta_i beta_j K(x_i, x_j) - 2 rho / sum(a). It equals 2 f(z) / sum(a).
  double score(const double* z) const;
  /// score() of every row of Z (cols = dimension()) into out, by blocks with an Eigen-vectorised kernel.
  void scoreRows(const Eigen::MatrixXd& Z, Eigen::VectorXd& out) const;
  /// libsvm's own svm_predict_values on z (for tests and cross-checks).
  double libsvmDecision(const double* z) const;

  double radiusSquared() const;
  /// The highest score (found by mean-shift climbs on first use, thread-safe): how deep the boundary's inside
  /// is, the scale of a positive score. A wide kernel has a shallow inside: its scores inside are a small
  /// fraction of 2 rho / sum(a), the depth outside.
  double centreDepth() const;
  double rho() const;
  /// sum_i a_i; libsvm's one-class coefficients sum to nu * l (l = training rows).
  double sumCoefficients() const;
  int supportVectorCount() const;
  int dimension() const;
  const SvddParams& params() const;

  /// Writes libsvm's text model format to path (readable by svm_load_model). Numbers are written in the
  /// shortest form that reads back exactly (libsvm's own writer rounds the support vectors to 8 digits), so a
  /// save and load round trip scores identically. The caller handles atomicity (it writes into a staging
  /// folder).
  /// @return IoError if the file cannot be written.
  [[nodiscard]] Status save(const std::string& path) const;
  /// Reads a libsvm text model and validates it before handing it to svm_load_model (libsvm's loader is not
  /// robust against truncated files): svm_type one_class, kernel_type rbf, gamma > 0, nr_class 2, total_sv,
  /// rho, exactly total_sv SV lines, each "coef 1:v 2:v ..." with the indices 1..expected_dimension, finite
  /// values, positive coefficients, every line ending in a newline.
  /// @return NotFound if missing; BadInput naming the file and what is wrong (one line).
  static Expected<SvddModel> load(const std::string& path, int expected_dimension);

  struct Impl;  ///< support vectors, coefficients and the libsvm view (SvddModel.cpp)

 private:
  explicit SvddModel(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

  std::shared_ptr<const Impl> impl_;
};

}  // namespace tread
