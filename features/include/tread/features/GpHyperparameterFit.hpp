#pragma once
/// @file GpHyperparameterFit.hpp
/// Learns the ground GP's hyperparameters by maximising the summed log marginal likelihood of several scans.

#include <vector>

#include <Eigen/Core>

#include "tread/features/FeatureConfig.hpp"

namespace tread {

/// One scan's ground points (base frame) as training data.
struct GpTrainingSet {
  std::vector<Eigen::Vector2d> xy;
  std::vector<double> z;
  /// Per point, observation variance beyond sn^2 (its beam's height noise, gp.beam_noise), or empty: the fit
  /// then learns sn as what is left, the surface's own roughness.
  std::vector<double> extra_variance;
};

/// Result of a fit.
struct GpFitResult {
  GpHyperparameters hyper;
  double log_likelihood = 0.0;  ///< at the optimum, summed over the sets
  int iterations = 0;
  bool converged = false;
};

/// Maximises sum_k log p(z_k | X_k, theta) over theta = log(sf, l, sn) with Ceres' L-BFGS line search and the
/// analytic gradient (Rasmussen & Williams Eq. 5.9). Each set has its own constant prior mean (its median).
class GpHyperparameterFit {
 public:
  /// @param sets training data (sets with fewer than 3 points are ignored). @param start initial guess.
  /// @return the fitted hyperparameters; `converged` false if no set was usable or the solver failed.
  static GpFitResult fit(const std::vector<GpTrainingSet>& sets, const GpHyperparameters& start);
};

}  // namespace tread
