#pragma once
/// @file BaselineBeamClassifier.hpp
/// The conventional cascade (baseline/CascadeClassifier) behind the BeamClassifier interface.

#include <vector>

#include "tread/baseline/CascadeClassifier.hpp"
#include "tread/runtime/BeamClassifier.hpp"

namespace tread {

/// Classifies with the cascade of height filters; sigma_h,i = sigma * |d_z,i| from the pipeline's vertical
/// components, sigma the configured range noise (CascadeParams::range_noise_sigma, else the sensor's). The
/// normalised margin is the cascade's margin over the robot's larger step limit, clamped to [-1, 1].
class BaselineBeamClassifier final : public BeamClassifier {
 public:
  /// @param robot step and slope limits. @param params cascade parameters.
  /// @param sensor_noise_sigma the sensor's range noise [m] (used when params.range_noise_sigma is 0).
  /// @throw std::invalid_argument as CascadeClassifier.
  BaselineBeamClassifier(const RobotModel& robot, const CascadeParams& params, double sensor_noise_sigma);

  std::string method() const override { return "baseline"; }
  bool needsFeatures() const override { return false; }
  void classify(const ScanResult& scan, BeamDecisions& out) override;

  double rangeNoiseSigma() const { return sigma_; }

 private:
  CascadeClassifier cascade_;
  double sigma_;
  double margin_scale_;  ///< the robot's larger step limit [m]: margin = score / this
  std::vector<float> sigma_h_;
};

}  // namespace tread
