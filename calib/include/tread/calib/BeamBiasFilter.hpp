#pragma once
/// @file BeamBiasFilter.hpp
/// One scalar Kalman filter per beam bin on the static floor height error (SVDD paper, Eqs. 1-2).

#include <cstddef>
#include <cstdint>
#include <vector>

namespace tread {

/// Per-bin estimate h_i of the height at which beam i sees a flat floor (true height 0) and its variance v_i.
/// Each measurement z with noise variance s^2 updates bin i as k = v / (v + s^2), h += k (z - h), v = (1 - k)
/// v: the paper's Eqs. (1)-(2), whose OCR copy is garbled. With a large prior variance h tends to the mean of
/// z.
class BeamBiasFilter {
 public:
  /// @param bins number of beam bins. @param prior_variance initial v of every bin [m^2] (prior h = 0).
  /// @throw std::invalid_argument if bins < 0 or prior_variance is not positive.
  explicit BeamBiasFilter(int bins, double prior_variance = 1.0);

  /// Folds one height measurement into a bin.
  /// @param bin beam bin. @param z measured floor height [m]. @param noise_variance s^2 of z [m^2], > 0.
  void update(int bin, double z, double noise_variance);

  int size() const { return static_cast<int>(h_.size()); }
  /// @return the estimated floor height error of a bin [m] (0 if it never had a measurement).
  double height(int bin) const { return h_[static_cast<size_t>(bin)]; }
  /// @return the variance of height(bin) [m^2] (the prior if no measurement).
  double variance(int bin) const { return v_[static_cast<size_t>(bin)]; }
  /// @return the number of measurements folded into a bin.
  int64_t count(int bin) const { return n_[static_cast<size_t>(bin)]; }

 private:
  std::vector<double> h_;
  std::vector<double> v_;
  std::vector<int64_t> n_;
};

}  // namespace tread
