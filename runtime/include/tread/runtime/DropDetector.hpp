#pragma once
/// @file DropDetector.hpp
/// Negative obstacles (stairs down, holes, drains) for the obstacle grid: where the nominal mount says a beam
/// should meet the floor within the sensor's range, a missing return or a return from below the floor marks
/// a drop at the point where the floor was expected (doc/runtime.md, "Negative obstacles").

#include <vector>

#include <Eigen/Core>

#include "tread/core/MountPose.hpp"
#include "tread/core/SensorModel.hpp"
#include "tread/runtime/ScanPipeline.hpp"

namespace tread {

/// The drop detector's parameters (runtime.yaml `drops`).
struct DropParams {
  bool enabled = true;
  /// A valid return at least this far below the support plane is over-long: the floor it should have met is
  /// missing [m]. Well above the height noise of a beam at its floor range, and below the robot's step limit
  /// in practice (the grid uses the drop as evidence, not as proof).
  double min_depth = 0.05;
  /// Only beams whose expected floor range is at most this fraction of range_max count: near range_max a
  /// dark floor stops returning long before it ends.
  double max_range_fraction = 0.8;
};

/// Finds a scan's drops: beams that should meet the floor but return nothing or from below it (file comment).
class DropDetector {
 public:
  /// @param sensor beam table and range limits. @param mount the mount in use (calibrated or nominal).
  DropDetector(const SensorModel& sensor, const MountPose& mount, DropParams params = {});

  /// The odometry-frame points of this scan's drops (cleared first); none without a pose.
  void detect(const ScanResult& scan, std::vector<Eigen::Vector2d>& drops) const;
  /// Expected floor point of a bin in the base frame (NaN when the beam does not meet the floor in range).
  const Eigen::Vector3d& expectedFloor(int bin) const { return floor_[static_cast<size_t>(bin)]; }

 private:
  DropParams params_;
  std::vector<Eigen::Vector3d> floor_;
};

}  // namespace tread
