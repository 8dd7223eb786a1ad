#pragma once
/// @file FloorCalibrator.hpp
/// Flat-floor calibration of one sensor from static scans: mount pitch and roll (Ceres, MountFitter) and
/// per-beam range bias (scalar Kalman filters, BeamBiasFilter), SVDD paper section 2; doc/calibration.md.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "tread/calib/BeamBiasFilter.hpp"
#include "tread/calib/MountFitter.hpp"
#include "tread/calib/StaticSegmentFinder.hpp"
#include "tread/core/BinnedScan.hpp"
#include "tread/core/SensorCalibration.hpp"
#include "tread/core/SensorModel.hpp"
#include "tread/core/Status.hpp"

namespace tread {

/// Thresholds of the flat-floor calibration.
struct FloorCalibrationOptions {
  double min_valid_fraction = 0.5;  ///< a floor beam must be valid in this share of the static scans
  double min_down = 0.05;  ///< a floor beam must point down by this |d_z| (grazing beams are ill-conditioned)
  double range_std_sigmas =
      3.0;                     ///< gate: a beam whose range spread exceeds this many noise sigmas sees motion
  double gate_sigmas = 4.0;    ///< gate: |height - median| over this many robust sigmas is not floor
  double min_gate = 0.015;     ///< gate never tighter than this height [m]
  double robust_scale = 0.01;  ///< Cauchy scale of the robust mount pass [m]
  /// gate: a beam whose floor error, as a range, exceeds this is not floor. Cheap lidars' per-beam biases are
  /// centimetres (SVDD paper, Fig. 5); a step, a ramp or a wall near the floor line shows up as more.
  double max_range_bias = 0.05;
  double prior_variance = 1.0;  ///< Kalman prior variance of each beam's height error [m^2]
  bool estimate_noise = true;   ///< use the noise estimated from the data (else the sensor's datasheet sigma)
  double max_rejected_fraction = 0.1;  ///< more rejected floor beams than this share gives a flatness warning
  double refuse_rejected_fraction =
      0.5;  ///< more than this share rejected: refuse (floor or nominal mount wrong)
  /// A fitted tilt this far from the nominal one [rad] (1 deg) is said in a warning, with the common range
  /// offset it is equivalent to: a flat floor cannot tell the two apart.
  double nominal_tilt_warning = 0.017453292519943295;
  /// Refuse a fitted tilt further than this from the nominal one [rad] (5 deg: the operator's pitch "only
  /// needs to be within a few degrees") when it also moves the floor straight ahead by more than
  /// max_range_bias, more than any common range offset explains: the floor seen is not the one the robot
  /// stands on (a step down, stairs, a ramp ahead), or the nominal mount is wrong.
  double refuse_tilt_from_nominal = 0.08726646259971647;
  /// Refuse when the floor beams' median range spread exceeds this many datasheet sigmas: still stretches
  /// recorded in different places pooled, or a robot that moved; the calibration would absorb it as bias. A
  /// cheap lidar on a dark floor may be two or three times noisier than its datasheet, which stays a
  /// calibration (with the noise it measured); two places pooled were ten times.
  double max_noise_ratio = 5.0;
};

/// Everything the calibration found, beyond what CALIB.yaml stores.
struct FloorCalibrationReport {
  SensorCalibration
      calibration;             ///< mount, range_bias (measured - true), noise, residuals (input_hash empty)
  MountFitResult fit;          ///< the final least-squares mount fit
  std::vector<uint8_t> floor;  ///< per bin: 1 if calibrated on the floor
  std::vector<int> rejected;   ///< bins that point at the floor but were gated out (wall, person, step)
  int rejected_by_spread = 0;  ///< of those, rejected for their range spread (something moving)
  std::vector<double>
      height_before;  ///< per-bin mean floor height, nominal mount, no bias [m]; NaN if no data
  std::vector<double> height_after;      ///< per-bin mean floor height, calibrated [m]; NaN off the floor
  double preset_noise_sigma = 0.0;       ///< the datasheet range sigma [m]
  double pitch_sigma_with_height = 0.0;  ///< pitch sigma including the operator's height sigma [rad]
  std::vector<std::string> warnings;     ///< e.g. a floor that is not flat
};

/// Runs the calibration over the static scans of one sensor.
class FloorCalibrator {
 public:
  /// @param sensor beam table, nominal mount (start of the fit; its height is held), noise and height sigma;
  ///   copied: the calibrator owns what it uses.
  explicit FloorCalibrator(SensorModel sensor, FloorCalibrationOptions options = {});

  /// @param scans binned scans. @param segments the static stretches of `scans` to use.
  /// When the scans' beams lie off the bin centres (BinnedScan::angle_offset: a driver's angle table off the
  /// description's), the fit uses each bin's mean measured angle over the static scans instead of its table
  /// angle (doc/calibration.md).
  /// @return the report, or BadInput when too few scans or beams see the floor (the message says why).
  Expected<FloorCalibrationReport> calibrate(std::span<const BinnedScan> scans,
                                             std::span<const StaticSegment> segments) const;
  /// Same, with every scan static.
  Expected<FloorCalibrationReport> calibrate(std::span<const BinnedScan> scans) const;

 private:
  struct FloorBins;  ///< per-bin statistics and floor flags the steps below share (defined in the .cpp)

  /// The sensor with its beam directions at the bins' mean measured angles, or std::nullopt when every mean
  /// offset is below float rounding of a matching table.
  std::optional<SensorModel> sensorAtMeasuredAngles(std::span<const BinnedScan> scans,
                                                    std::span<const StaticSegment> segments) const;
  Expected<FloorCalibrationReport> calibrateAtTableAngles(std::span<const BinnedScan> scans,
                                                          std::span<const StaticSegment> segments) const;

  Status collectRangeStats(std::span<const BinnedScan> scans, std::span<const StaticSegment> segments,
                           FloorBins& bins) const;
  Status selectFloorCandidates(FloorBins& bins, FloorCalibrationReport& rep) const;
  double estimateRangeNoise(const FloorBins& bins) const;
  void gateMovingBeams(double sigma, FloorBins& bins, FloorCalibrationReport& rep) const;
  Expected<MountFitResult> fitRobustMount(const FloorBins& bins) const;
  void gateOffFloorBeams(const MountPose& robust_mount, FloorBins& bins, FloorCalibrationReport& rep) const;
  Status refuseMostlyRejected(const FloorBins& bins, const FloorCalibrationReport& rep) const;
  Expected<MountFitResult> fitFinalMount(const FloorBins& bins, const MountPose& robust_mount,
                                         double noise_sigma) const;
  BeamBiasFilter filterBeamHeights(std::span<const BinnedScan> scans, std::span<const StaticSegment> segments,
                                   const FloorBins& bins, const MountPose& mount, double noise_sigma) const;
  void describeSensor(SensorCalibration& c) const;
  void storeBiasesAndResiduals(const FloorBins& bins, const BeamBiasFilter& filter, const MountPose& mount,
                               FloorCalibrationReport& rep) const;
  void warnIfNotFlat(const FloorBins& bins, FloorCalibrationReport& rep) const;
  void warnIfFarFromNominalTilt(FloorCalibrationReport& rep) const;
  Status refuseNoisierThanTheSensor(double sigma) const;
  Status refuseOtherFloor(const MountPose& fitted) const;

  SensorModel sensor_;
  MountFitter fitter_;  ///< on sensor_'s beam table
  FloorCalibrationOptions options_;
};

}  // namespace tread
