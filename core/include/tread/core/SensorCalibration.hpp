#pragma once
/// @file SensorCalibration.hpp
/// Result of the flat-floor calibration of one sensor (written as CALIB.yaml, doc/calibration.md).

#include <cstdint>
#include <string>
#include <vector>

#include "tread/core/MountPose.hpp"

namespace tread {

/// Mount extrinsics and per-beam range bias of one sensor. Convention: range_bias = measured - true [m];
/// the corrected range is L - range_bias[i].
struct SensorCalibration {
  std::string sensor_id;
  std::string preset;
  int beam_count = 0;
  double angle_min = 0.0;         ///< of the beam table [rad]
  double angle_increment = 0.0;   ///< of the beam table [rad]
  MountPose mount;                ///< calibrated mount (held parameters keep their nominal value)
  std::vector<std::string> held;  ///< mount parameters taken from the description, not fitted (e.g. "z")
  double pitch_sigma = 0.0;       ///< standard deviation of the fitted pitch [rad]
  double roll_sigma = 0.0;        ///< standard deviation of the fitted roll [rad]
  double height_over_sin_tilt_sigma = 0.0;  ///< standard deviation of h / sin(tilt) [m]
  double dtilt_dh = 0.0;                    ///< tan(tilt) / h: tilt error per metre of height error [rad/m]
  double gauge_projection_norm = 0.0;       ///< norm of the bias part a mount change explains [m]
  std::vector<double> range_bias;           ///< per beam [m], 0 for uncalibrated beams
  std::vector<double> range_bias_variance;  ///< per beam [m^2]
  std::vector<int> uncalibrated;            ///< beams that never hit the floor
  double noise_sigma = 0.0;                 ///< estimated range noise [m]
  double height_noise_sigma = 0.0;          ///< estimated floor height noise (pooled) [m]
  double residual_rms_before = 0.0;         ///< floor height RMS before calibration [m]
  double residual_rms_after = 0.0;          ///< floor height RMS after [m]
  int64_t scans_used = 0;
  std::string input_hash;  ///< hash of the bag and descriptions used
};

}  // namespace tread
