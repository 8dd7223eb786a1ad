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
  /// instead of collect's million (about 18 MB against 90 MB). Beams wait until 3 m of travel has passed
  /// them, so a fast robot stays under it (an LMS-111 at 50 Hz, 27,000 beams a second, driving at 1.2 m/s
  /// leaves about 70,000) and one below about 0.4 m/s reaches it. At the cap new beams are refused, not the
  /// oldest, which are the next to be driven over: a slow robot's rate is then measured on fewer beams, and a
  /// robot standing still (whose beams are never covered) holds 18 MB instead of 90. The run prints how many
  /// were refused.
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
  /// Beams the footprint rule never tested because its pending store was full (a robot standing or crawling).
  int64_t refusedAtCapacity() const { return collector_.stats().dropped_capacity; }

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
