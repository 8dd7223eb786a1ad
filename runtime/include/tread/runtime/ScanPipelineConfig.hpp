#pragma once
/// @file ScanPipelineConfig.hpp
/// Policies of the per-scan path (runtime/config/pipeline.yaml documents every key and default): how the IMU
/// enters the projection, what a scan's stamp means, de-skew, and which features are computed.

#include <cstdint>

#include "tread/features/FeatureConfig.hpp"
#include "tread/features/FeatureExtractor.hpp"

namespace tread {

/// How the IMU attitude enters the projection.
enum class ImuMode {
  Off,      ///< ignore the IMU: the base is level on its support plane
  Raw,      ///< the IMU's roll and pitch as they are (relative to gravity)
  Highpass  ///< the IMU's attitude minus its running mean: chassis vibration only (the default)
};

/// The IMU policy. The support plane follows the terrain's slope, the IMU follows gravity: `highpass` keeps
/// only the fast part of the attitude (the chassis rocking on its suspension), so a robot on a ramp still
/// sees the ramp as its support plane. The running mean is the slope under the robot, fixed in the world, so it
/// is turned by the gyro's yaw rate as the robot turns (doc/pipeline.md). The baseline's k = 3.0 was tuned
/// under the highpass of its time (doc/baseline.md: the same rule gives 2.0 today).
struct ImuPolicy {
  ImuMode mode = ImuMode::Highpass;
  double time_constant = 1.0;  ///< [s] of the running mean removed in highpass mode
  /// An attitude further than this from the scan (no valid IMU message since, or none yet: an IMU that starts
  /// later) is dropped: the scan is projected level [s].
  double max_age = 1.0;
  /// Past the newest IMU message, carry the attitude on with that message's roll and pitch rates (the gyro)
  /// instead of holding it. A scan's header stamp is its first beam and the sweep lasts 10-30 ms, so the
  /// last beams fire after the newest IMU message a bag or a node has seen; chassis vibration at 7-17 Hz
  /// turns a held attitude into a height error of several millimetres per metre of reach there
  /// (doc/pipeline.md, "Attitude across the sweep").
  bool gyro_propagation = true;
};

/// What to do with a scan whose stamp does not advance.
enum class RepeatedStamp {
  Error,  ///< BadInput naming the stamp (commands exit 2: predictions are keyed by stamp)
  Skip    ///< drop the scan and report it through the problem callback (a node keeps running)
};

/// The stamp policy. The header stamp is the firing time of the first beam of the scan
/// (sensor_msgs/LaserScan: "acquisition time of the first ray"), late by `latency`; beam k fires k *
/// time_increment after it.
struct StampPolicy {
  double latency = 0.0;            ///< [s] subtracted from every header stamp (driver and transport delay)
  bool zero_uses_log_time = true;  ///< a 0 stamp (driver without a clock) takes the log (receive) time
  RepeatedStamp repeated = RepeatedStamp::Error;
  /// [s] A scan or odometry stamp this far before the newest one of its kind starts that history over
  /// instead of being refused: a looped bag (`ros2 bag play --loop`), a restarted driver or a clock stepped
  /// back. The d windows and the odometry track (and the IMU history, which already restarts at any step
  /// back) are cleared, the run goes on, and it is reported. 0: never (the repeated-stamp policy and the
  /// odometry drop rule see every step back).
  double jump_back_restart = 1.0;
};

/// De-skew: each beam is projected with the odometry pose and IMU attitude at its own firing time, then
/// expressed in the base frame at the scan's first beam.
struct DeskewPolicy {
  bool enabled = true;
  /// Odometry is extrapolated at constant velocity at most this far past its newest pose [s] (the later
  /// beams of a scan fire before the next odometry message arrives).
  double max_extrapolation = 0.25;
};

/// Which beams stay out of the rolling d window. The window must describe the ground as the robot saw it, so
/// obstacle-like beams are kept out; training (`tread collect`) and run time (`tread classify`) use this same
/// geometric rule, never the classifier's own decision, so that both see the same d (doc/pipeline.md).
struct KeepOutPolicy {
  /// A beam whose ground residual lies more than this many robust sigmas s_t from its scan's median m_t
  /// (r > residual_sigmas^2, Eq. 5) is kept out; 0 keeps every beam in. At 4 sigma a Gaussian floor loses
  /// 6e-5 of its beams, so the window's spread is not truncated measurably.
  double residual_sigmas = 4.0;
};

/// Everything the pipeline needs beyond the sensor, its calibration and the feature parameters.
struct ScanPipelineConfig {
  ImuPolicy imu;
  StampPolicy stamps;
  DeskewPolicy deskew;
  KeepOutPolicy keep_out;
  bool compute_features = true;  ///< false: stop after projection (calibration, the baseline)
  GpMode gp_mode = GpMode::Fast;
  /// A scan whose beams lie on average more than this many bins off the bin centres is reported once
  /// (the sensor YAML's angle table does not match the driver's).
  double angle_offset_warning = 0.25;
  FeatureConfig features;
};

}  // namespace tread
