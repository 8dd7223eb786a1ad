#pragma once
/// @file FootprintCollector.hpp
/// Self-supervised training samples (doc/collect.md): a beam is a sample of "traversable" when the robot's
/// footprint later drives over its hit point. ROS-free, prints nothing; `tread collect` and the node drive
/// it.

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "tread/io/SamplesFile.hpp"
#include "tread/runtime/BeamSamples.hpp"
#include "tread/runtime/MaterialSource.hpp"
#include "tread/runtime/ScanPipeline.hpp"

namespace tread {

/// Parameters of the footprint rule.
struct FootprintCollectorConfig {
  /// The robot's footprint polygon in the base frame (RobotModel::footprint), either orientation, convex or
  /// not.
  std::vector<Eigen::Vector2d> footprint;
  /// The footprint is shrunk inward by this much [m]: a point counts only when it lies inside the footprint
  /// and at least `margin` from its every edge, so odometry error of up to `margin` cannot put it outside the
  /// true footprint.
  double margin = 0.02;
  /// A beam must be covered within this much travel after its scan [m], or it is dropped: odometry drifts,
  /// and outdoors its lateral error grows to centimetres within a few metres.
  double horizon = 3.0;
  double max_step = 0.01;           ///< largest translation between consecutive coverage tests [m]
  double max_yaw_step = 0.0174533;  ///< largest rotation between consecutive coverage tests [rad] (1 deg)
  double cell = 0.1;                ///< bucket size of the pending-point grid [m]
  size_t max_pending = 1'000'000;   ///< most pending points kept (a robot scanning while standing still)
};

/// Run totals.
struct FootprintCollectorStats {
  int64_t scans = 0;                ///< scans given with a pose
  int64_t scans_without_pose = 0;   ///< scans ignored: no odometry covered them
  int64_t beams_hit = 0;            ///< beams with valid features and an odometry-frame point (candidates)
  int64_t samples = 0;              ///< candidates the footprint covered in time
  int64_t samples_with_d = 0;       ///< of those, with d available
  int64_t expired = 0;              ///< candidates dropped uncovered after `horizon` of travel (or at finish)
  int64_t dropped_capacity = 0;     ///< candidates dropped because max_pending was reached
  int64_t dropped_no_material = 0;  ///< covered, but the material source gave none
  double distance = 0.0;            ///< path length seen by onPose() [m]
  size_t pending = 0;               ///< candidates waiting now
  int64_t poses_not_finite = 0;     ///< poses ignored: a non-finite x, y, yaw or path length
};

/// Collects the beams the footprint drives over. Feed scans (addScan) and odometry poses (onPose) in log
/// order; each pose is tested against the pending points, interpolated from the previous pose so that
/// consecutive tests lie at most max_step / max_yaw_step apart. Pending points sit in a bucket grid, so a
/// test costs only the buckets under the footprint's bounding box; memory is bounded by horizon and
/// max_pending.
class FootprintCollector {
 public:
  /// @throw std::invalid_argument for a footprint of fewer than three points or non-positive parameters.
  FootprintCollector(FootprintCollectorConfig config, std::shared_ptr<const MaterialSource> material);

  /// Adds the candidates of one scan (copies what it needs). @param source index of the bag in the samples.
  void addScan(const ScanResult& result, uint32_t source);
  /// An odometry pose. @param pose_xy_yaw x, y [m], yaw [rad] in the odometry frame. @param travelled
  /// cumulative path length at the pose [m] (PoseTrack::distanceAt). A pose with anything non-finite is
  /// ignored and counted: kept, it would be the start of every later interpolation step.
  void onPose(int64_t stamp_ns, const Eigen::Vector3d& pose_xy_yaw, double travelled);
  /// Drops what is still pending and sorts the samples by (source, stamp, bin).
  void finish();

  const std::vector<Sample>& samples() const { return samples_; }
  /// Moves the samples collected so far out (any time; after finish() for all of them).
  std::vector<Sample> takeSamples() {
    std::vector<Sample> out;
    out.swap(samples_);
    return out;
  }
  const FootprintCollectorStats& stats() const { return stats_; }
  /// True if a base-frame point lies inside the footprint shrunk by margin.
  bool coversBase(const Eigen::Vector2d& p) const;

 private:
  struct Pending {
    Sample sample;
    double travelled = 0.0;  ///< path length at the scan
    int64_t cell = 0;        ///< bucket key
    bool done = false;       ///< collected (still in the queue until it reaches the front)
  };

  int64_t cellKey(double x, double y) const;
  static int64_t cellKeyOf(int64_t ix, int64_t iy) { return (ix << 32) ^ (iy & 0xffffffffLL); }
  void testPose(double x, double y, double yaw, double travelled);
  void collect(uint64_t id);
  void removeFromBucket(int64_t key, uint64_t id);
  void expire(double travelled);
  /// Removes the oldest queue entry. @return 1 if it was still pending (uncovered), else 0.
  int dropFront();

  FootprintCollectorConfig config_;
  std::shared_ptr<const MaterialSource> material_;
  Eigen::Vector2d box_min_, box_max_;  ///< footprint bounding box, base frame
  std::deque<Pending> queue_;          ///< pending points in arrival order; id = front_id_ + position
  uint64_t front_id_ = 0;
  std::unordered_map<int64_t, std::vector<uint64_t>> buckets_;  ///< ids of undone pending points per cell
  std::vector<uint64_t> hits_;                                  ///< scratch of testPose()
  std::vector<Sample> samples_;
  FootprintCollectorStats stats_;
  bool have_pose_ = false;
  Eigen::Vector3d last_pose_ = Eigen::Vector3d::Zero();
  double last_travelled_ = 0.0;
  double first_travelled_ = 0.0;
};

}  // namespace tread
