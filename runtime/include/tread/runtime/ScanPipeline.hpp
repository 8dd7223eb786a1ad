#pragma once
/// @file ScanPipeline.hpp
/// The one per-scan path of tread (doc/pipeline.md): a LaserScan plus IMU and odometry become binned ranges,
/// de-skewed base-frame points and per-beam features. Every command (calibrate, features, classify, collect)
/// and the ROS 2 node drive it; nothing else bins, projects or applies the IMU.

#include <cstdint>
#include <deque>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tread/core/BeamPoints.hpp"
#include "tread/core/BinnedScan.hpp"
#include "tread/core/ImuSample.hpp"
#include "tread/core/LaserScan.hpp"
#include "tread/core/OdometrySample.hpp"
#include "tread/core/PoseTrack.hpp"
#include "tread/core/ScanBinner.hpp"
#include "tread/core/ScanProjector.hpp"
#include "tread/core/SensorModel.hpp"
#include "tread/core/Status.hpp"
#include "tread/features/BeamFeatures.hpp"
#include "tread/features/FeatureExtractor.hpp"
#include "tread/runtime/ScanPipelineConfig.hpp"

namespace tread {

/// Everything the pipeline knows about one scan. Buffers are reused from scan to scan.
struct ScanResult {
  int64_t stamp_ns = 0;         ///< firing time of the first beam: header stamp (or log time) - latency
  int64_t header_stamp_ns = 0;  ///< the stamp as recorded
  bool skipped = false;         ///< the scan was dropped (repeated stamp under RepeatedStamp::Skip)
  bool unbinnable = false;      ///< onScan failed: the scan's beam count or angle grid fits no bin grid
  BinnedScan binned;            ///< ranges on the sensor's bins, faults (incl. self mask), angle offsets
  /// Hit points in the base frame at stamp_ns (de-skewed), height above the support plane.
  BeamPoints points;
  /// Hit points in the odometry frame, each at its own beam time; NaN where invalid or without odometry.
  std::vector<Eigen::Vector3f> point_odom;
  /// |d_z| of each beam's unit direction in the base frame (mount only): a range error sigma moves the hit
  /// height by sigma * this (the baseline's sigma_h, the SVDD issue's sigma_h,i).
  std::vector<double> vertical_component;
  BeamFeatures features;  ///< valid when has_features
  bool has_features = false;
  bool has_pose = false;                ///< odometry covered the scan: pose, point_odom and de-skew are real
  bool has_attitude = false;            ///< an IMU attitude entered the projection
  PlanarPose pose;                      ///< base pose at stamp_ns in the odometry frame (when has_pose)
  double travelled = 0.0;               ///< odometry path length at stamp_ns [m] (0 without odometry)
  double mean_angle_offset_bins = 0.0;  ///< mean |measured angle - bin centre| over valid bins [bins]

  int size() const { return binned.size(); }
};

/// A non-fatal problem the pipeline reports once (or per scan where said), instead of printing.
struct PipelineProblem {
  enum class Kind {
    AngleGridOffset,     ///< the scans' angle table lies off the sensor's bins (once per run)
    StampFromLogTime,    ///< zero header stamps replaced by the log time (once)
    RepeatedStamp,       ///< a scan skipped for a stamp that did not advance (every time)
    OdometryOutOfOrder,  ///< odometry stamps went backwards; those poses are dropped (once per run; counted)
    TimeJumpedBack,      ///< a stamp jumped back past jump_back_restart: history cleared (once; then counted)
    OdometryNotFinite,   ///< an odometry pose with a non-finite x, y or yaw was dropped (once; then counted)
    ImuWithoutOrientation,  ///< IMU messages without a usable orientation (zeros) are ignored (once; counted)
    BeamsOutsideTable  ///< more than 1 % of a scan's beams fit no bin of the sensor's table (once; counted)
  };
  Kind kind = Kind::AngleGridOffset;
  int64_t stamp_ns = 0;
  std::string message;  ///< one line, says what to do about it
};

/// Run totals.
struct PipelineStats {
  int64_t scans = 0;    ///< scans processed (not skipped)
  int64_t skipped = 0;  ///< scans skipped for a repeated stamp
  /// Scans onScan() could not bin (another beam count or angle table, a non-finite angle_min): refused with
  /// ScanResult::unbinnable, and not among `scans`. A driver goes on past them (Classifier, BagReplay).
  int64_t unbinnable_scans = 0;
  int64_t restarts = 0;  ///< times a stamp jumped back past StampPolicy::jump_back_restart (history cleared)
  int64_t stamps_from_log_time = 0;
  int64_t scans_without_pose = 0;      ///< no odometry covered the scan
  int64_t scans_without_attitude = 0;  ///< IMU policy not Off, but no valid attitude at the scan
  BeamFaultCounts faults;              ///< summed over the scans
  int64_t kept_out = 0;                ///< beams kept out of the d window by the KeepOutPolicy
  int64_t odometry_not_finite = 0;     ///< odometry poses dropped for a non-finite x, y or yaw
  /// Odometry poses dropped for a stamp before the newest one, by less than jump_back_restart (further back
  /// the history restarts instead).
  int64_t odometry_out_of_order = 0;
  /// IMU messages given to onImu() while the IMU policy is not Off (with Off none is counted), those among
  /// them without a usable orientation (ignored), and those with an orientation whose angular velocity was
  /// not finite (used with no rotation).
  int64_t imu_messages = 0, imu_without_orientation = 0, imu_rate_not_finite = 0;
};

/// The faults a pipeline survived as text for a run's summary: one line, indented by two spaces, per kind
/// that occurred (beams marked unknown by cause, scans without a pose or attitude, the IMU and odometry
/// messages it could not use, restarts); "" when there was none.
std::string pipelineFaultsText(const PipelineStats& stats);

/// The per-scan pipeline: owns its sensor model, mount, range bias, IMU policy, stamp policy and feature
/// configuration. Push interface: onImu() and onOdometry() as messages arrive, onScan() per scan. Not
/// copyable or movable (hold it by value or in a unique_ptr); no global state, so pipelines in different
/// threads are independent.
class ScanPipeline {
 public:
  /// Called with each scan's result after the features are computed and before the rolling window advances:
  /// keep_out arrives with the KeepOutPolicy's beams already set; the hook may add more (an extension point:
  /// anything it adds must be the same at collection and at run time, or the two see a different d).
  using KeepOutHook = std::function<void(const ScanResult& result, std::vector<uint8_t>& keep_out)>;
  using ProblemCallback = std::function<void(const PipelineProblem& problem)>;

  /// @param sensor beam table, nominal mount, noise and self mask (copied).
  /// @param config policies and feature parameters.
  /// @throw std::invalid_argument as FeatureExtractor for an unusable feature configuration.
  explicit ScanPipeline(SensorModel sensor, ScanPipelineConfig config = {});
  ScanPipeline(const ScanPipeline&) = delete;
  ScanPipeline& operator=(const ScanPipeline&) = delete;
  ScanPipeline(ScanPipeline&&) = delete;
  ScanPipeline& operator=(ScanPipeline&&) = delete;

  /// Uses a calibrated mount and per-bin range bias (measured - true) [m] (empty: none).
  /// @return BadInput when the bias size differs from the beam count.
  Status setCalibration(const MountPose& mount, std::vector<double> range_bias);
  void setKeepOutHook(KeepOutHook hook) { keep_out_hook_ = std::move(hook); }
  void setProblemCallback(ProblemCallback callback) { problem_ = std::move(callback); }

  /// An IMU reading (any rate; invalid attitudes are ignored).
  void onImu(const ImuSample& imu);
  /// An odometry reading (stamps must not decrease; others are dropped and reported once, but one more than
  /// StampPolicy::jump_back_restart back starts the track over).
  void onOdometry(const OdometrySample& odometry);

  /// Processes one scan into `out` (its buffers are reused: no allocation after warm-up).
  /// @param log_time_ns when the message was logged or received (used for a 0 header stamp), 0 if unknown.
  /// @return BadInput for a scan whose angle grid fits no bin grid, or a repeated stamp under
  ///   RepeatedStamp::Error; faulty beams are not errors (they are invalid and counted).
  [[nodiscard]] Status onScan(const LaserScan& scan, ScanResult& out, int64_t log_time_ns = 0);
  /// Same, returning a fresh result.
  [[nodiscard]] Expected<ScanResult> onScan(const LaserScan& scan, int64_t log_time_ns = 0);
  /// A scan line that arrives as points rather than ranges (a ring of a 3D lidar dataset): one point per bin
  /// in the sensor frame (NaN / valid 0 where the bin is empty). Mount and attitude apply as for onScan();
  /// there is no per-beam time, so no de-skew.
  /// @return BadInput when the sizes differ from the beam count or the stamp repeats (as onScan()).
  [[nodiscard]] Status onSensorPoints(int64_t stamp_ns, std::span<const Eigen::Vector3f> points,
                                      std::span<const uint8_t> valid, ScanResult& out);

  const SensorModel& sensor() const { return projector_.sensor(); }
  const MountPose& mount() const { return projector_.mount(); }
  const std::vector<double>& rangeBias() const { return projector_.rangeBias(); }
  const ScanPipelineConfig& config() const { return config_; }
  const PipelineStats& stats() const { return stats_; }
  const PoseTrack& odometry() const { return track_; }

 private:
  struct TimedAttitude {
    int64_t stamp_ns = 0;
    Attitude attitude;
    Eigen::Vector2d rate = Eigen::Vector2d::Zero();  ///< roll and pitch rates [rad/s] (the gyro's x and y)
  };

  Status acceptStamp(int64_t stamp_ns, ScanResult& out);
  /// Whether `stamp_ns` lies more than jump_back_restart before `newest_ns`.
  bool jumpedBack(int64_t stamp_ns, int64_t newest_ns) const;
  /// Starts the time-ordered history over at `stamp_ns`: the d windows, the odometry track and the IMU
  /// history where they lie past it; reports `what` (the stamp that jumped back).
  void restartHistory(int64_t stamp_ns, const std::string& what);
  std::optional<Attitude> attitudeAt(int64_t stamp_ns) const;
  void updateVerticalComponents();
  void deskew(ScanResult& out, double duration_s);
  void checkAngleOffsets(const LaserScan& scan, ScanResult& out);
  /// Reports once when more than kOutsideTableWarning of a scan's beams fit no bin (a beam table that does
  /// not match the driver's): they are counted as unbinned faults either way.
  void checkBeamsOutsideTable(const LaserScan& scan, const ScanResult& out);
  /// Features of a scan whose points and vertical_component (the mount's per bin, or a dataset's per point,
  /// which the ground GP's beam noise reads) are set.
  void finishScan(ScanResult& out);
  /// Marks the beams the KeepOutPolicy keeps out of the d window (before the hook adds its own).
  void markKeptOut(const BeamFeatures& features);
  void report(PipelineProblem::Kind kind, int64_t stamp_ns, std::string message);

  ScanPipelineConfig config_;
  ScanBinner binner_;
  ScanProjector projector_;
  FeatureExtractor extractor_;
  PoseTrack track_;
  std::deque<TimedAttitude> attitudes_;  ///< filtered attitudes of the last few seconds
  std::optional<Attitude> imu_mean_;     ///< running mean (highpass mode)
  int64_t last_imu_ns_ = 0;
  std::optional<int64_t> last_scan_ns_;
  std::vector<double> vertical_;  ///< per bin, from the mount
  std::vector<uint8_t> keep_out_;
  KeepOutHook keep_out_hook_;
  ProblemCallback problem_;
  PipelineStats stats_;
  bool angle_offset_reported_ = false;
  bool outside_table_reported_ = false;
  bool log_time_reported_ = false;
};

}  // namespace tread
