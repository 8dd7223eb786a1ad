#pragma once
/// @file PoseTrack.hpp
/// A time series of planar robot poses (from odometry) with interpolation and travelled distance, kept over a
/// bounded window of time so that a long-running node holds constant memory.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>

#include <Eigen/Geometry>

namespace tread {

/// Planar pose of the base in the odometry frame.
struct PlanarPose {
  int64_t stamp_ns = 0;
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
  Eigen::Isometry2d transform() const;
};

/// True when x, y and yaw are all finite: what PoseTrack and the pipeline accept from odometry.
bool isFinitePose(const PlanarPose& pose);

/// The pose a fraction u of the way from a to b (u outside [0, 1] extrapolates): position and stamp linearly,
/// yaw along the shorter arc, wrapped to (-pi, pi].
PlanarPose interpolatePose(const PlanarPose& a, const PlanarPose& b, double u);

/// Poses sorted by stamp; queries interpolate linearly (yaw along the shorter arc).
///
/// Window: poses older than `window_ns` before the newest one are dropped (and at most `max_poses` are kept),
/// so queries before the window answer as for the oldest kept pose. The path length is kept cumulatively:
/// distanceAt() is the length from the very first pose ever added, whatever has been dropped since. The
/// default window, 60 s, covers any look-back of the pipeline (one scan) and of the footprint collector (a
/// horizon of a few metres at walking speed); calibration, which looks at a whole bag, uses unbounded().
class PoseTrack {
 public:
  static constexpr int64_t kDefaultWindowNs = 60'000'000'000;
  static constexpr size_t kDefaultMaxPoses = 100'000;

  /// @param window_ns time span kept behind the newest pose. @param max_poses most poses kept.
  explicit PoseTrack(int64_t window_ns = kDefaultWindowNs, size_t max_poses = kDefaultMaxPoses);
  /// A track that keeps every pose (offline tools over one bag).
  static PoseTrack unbounded();

  /// Appends a pose; stamps must not decrease (out-of-order poses are dropped and counted), and a pose with a
  /// non-finite x, y or yaw is dropped and counted too: one NaN would make every later path length NaN.
  void add(const PlanarPose& pose);
  bool empty() const { return poses_.empty(); }
  size_t size() const { return poses_.size(); }
  const std::deque<PlanarPose>& poses() const { return poses_; }
  int64_t droppedOutOfOrder() const { return dropped_out_of_order_; }
  /// Poses dropped for a non-finite x, y or yaw (a faulty message, or an orientation that is no rotation).
  int64_t droppedNotFinite() const { return dropped_not_finite_; }
  /// Poses removed because they left the window.
  int64_t expired() const { return expired_; }

  /// Pose at a stamp; std::nullopt outside [first, last] by more than `max_extrapolation_ns` (within it, the
  /// nearer end pose is held).
  std::optional<PlanarPose> at(int64_t stamp_ns, int64_t max_extrapolation_ns = 0) const;
  /// Pose at a stamp, extrapolated past the newest pose at the last segment's constant velocity (for a scan
  /// whose later beams fire before the next odometry message arrives); std::nullopt outside [first, last +
  /// max_extrapolation_ns] or for an empty track.
  std::optional<PlanarPose> predict(int64_t stamp_ns, int64_t max_extrapolation_ns) const;
  /// Path length travelled from the first pose ever added to `stamp_ns` [m] (clamped to the kept window).
  double distanceAt(int64_t stamp_ns) const;

 private:
  void expire();

  int64_t window_ns_;
  size_t max_poses_;
  std::deque<PlanarPose> poses_;
  std::deque<double> cumulative_;  ///< path length at each pose
  int64_t dropped_out_of_order_ = 0;
  int64_t dropped_not_finite_ = 0;
  int64_t expired_ = 0;
};

}  // namespace tread
