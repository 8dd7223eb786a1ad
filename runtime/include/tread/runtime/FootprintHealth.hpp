#pragma once
/// @file FootprintHealth.hpp
/// Health while driving (doc/runtime.md): beams whose hit points the robot later drives over were truly
/// traversable for it, so those labelled obstacle are false alarms that can be counted live, per material.
/// A rising rate is the signal that the terrain changed under a stored boundary: collect and retrain.

#include <cstdint>
#include <deque>
#include <memory>
#include <vector>

#include "tread/runtime/BeamClassifier.hpp"
#include "tread/runtime/FootprintCollector.hpp"
#include "tread/runtime/MaterialSource.hpp"

namespace tread {

/// The footprint rule and the alarm of the health monitor.
struct FootprintHealthParams {
  /// The footprint rule of `tread collect` (footprint, margin, horizon), with at most 200,000 pending points
  /// instead of collect's million: a robot moving at all covers or expires its beams within the horizon (an
  /// LMS-111 at 50 Hz driving 3 m at 1.2 m/s leaves about 70,000), so only a robot standing still reaches the
  /// cap, and its beams would never be covered; the million would hold about 90 MB of a run for nothing.
  FootprintCollectorConfig footprint = [] {
    FootprintCollectorConfig c;
    c.max_pending = 200'000;
    return c;
  }();
  /// The recent rate is an exponential average over about this many footprint beams of a material.
  double window_beams = 2000.0;
  int64_t min_beams = 500;   ///< no alarm before a material has this many footprint beams
  double alarm_rate = 0.02;  ///< recent false-alarm rate that raises the alarm (re-armed below half of it)
  size_t max_scans = 3000;   ///< labels kept for scans not yet driven over (a robot standing still)
};

/// One material's figures.
struct MaterialHealth {
  int64_t footprint_beams = 0;  ///< beams the footprint covered (labelled traversable or obstacle)
  int64_t false_alarms = 0;     ///< of those, labelled obstacle
  double recent_rate = 0.0;     ///< exponential average of the false-alarm indicator
  bool alarmed = false;
  double rate() const {
    return footprint_beams > 0 ? static_cast<double>(false_alarms) / footprint_beams : 0.0;
  }
};

/// A raised alarm: which material, when, and its recent rate.
struct HealthAlarm {
  int material = 0;
  int64_t stamp_ns = 0;
  double recent_rate = 0.0;
};

/// Counts, per material, the footprint beams labelled obstacle as the drive goes on (file comment).
class FootprintHealth {
 public:
  /// @throw std::invalid_argument as FootprintCollector, or for a non-positive window.
  FootprintHealth(FootprintHealthParams params, std::shared_ptr<const MaterialSource> material);

  /// An odometry pose (x, y, yaw) with the path length travelled at it (PoseTrack::distanceAt).
  void onPose(int64_t stamp_ns, const Eigen::Vector3d& pose_xy_yaw, double travelled);
  /// A classified scan (scans without features or pose are not candidates).
  void addScan(const ScanResult& scan, const BeamDecisions& decisions);
  /// Alarms raised since the last call.
  std::vector<HealthAlarm> takeAlarms();

  /// Per material index of the source's names().
  const std::vector<MaterialHealth>& byMaterial() const { return health_; }

 private:
  struct ScanLabels {
    int64_t stamp_ns = 0;
    std::vector<uint8_t> label;
  };
  void account();

  FootprintHealthParams params_;
  FootprintCollector collector_;
  std::deque<ScanLabels> scans_;  ///< labels of recent scans by stamp (ascending)
  std::vector<MaterialHealth> health_;
  std::vector<HealthAlarm> alarms_;
};

}  // namespace tread
