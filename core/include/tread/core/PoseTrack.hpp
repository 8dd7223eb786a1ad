#pragma once
/// @file PoseTrack.hpp
/// A time series of planar robot poses (from odometry) with interpolation and travelled distance.

#include <cstdint>
#include <optional>
#include <vector>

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

/// Poses sorted by stamp; queries interpolate linearly (yaw along the shorter arc).
class PoseTrack {
 public:
  /// Appends a pose; stamps must not decrease (out-of-order poses are dropped and counted).
  void add(const PlanarPose& pose);
  bool empty() const { return poses_.empty(); }
  size_t size() const { return poses_.size(); }
  const std::vector<PlanarPose>& poses() const { return poses_; }
  int64_t droppedOutOfOrder() const { return dropped_; }

  /// Pose at a stamp; std::nullopt outside [first, last] by more than `max_extrapolation_ns`.
  std::optional<PlanarPose> at(int64_t stamp_ns, int64_t max_extrapolation_ns = 0) const;
  /// Path length travelled from the first pose to `stamp_ns` [m] (clamped to the track).
  double distanceAt(int64_t stamp_ns) const;

 private:
  std::vector<PlanarPose> poses_;
  std::vector<double> cumulative_;  ///< path length at each pose
  int64_t dropped_ = 0;
};

}  // namespace tread
