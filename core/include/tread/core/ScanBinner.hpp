#pragma once
/// @file ScanBinner.hpp
/// Bins raw scans (any beam count and angle_increment) onto a SensorModel's fixed beam table.

#include "tread/core/BinnedScan.hpp"
#include "tread/core/LaserScan.hpp"
#include "tread/core/SensorModel.hpp"
#include "tread/core/Status.hpp"

namespace tread {

/// Assigns each raw beam to the nearest bin within half a step; a bin no beam reaches is invalid
/// for that scan, and when two beams reach one bin the nearer to its centre wins.
class ScanBinner {
 public:
  explicit ScanBinner(const SensorModel& sensor) : sensor_(&sensor) {}

  /// @param scan the recorded scan.
  /// @param out receives the binned scan (its buffers are reused: no allocation after warm-up).
  /// @return BadInput if the scan's angle grid fits no bin grid (increment not finite, zero, or more than
  ///   four times finer or coarser than the sensor's step). Faulty beams are not errors: they are counted.
  Status bin(const LaserScan& scan, BinnedScan& out) const;

  /// Range limits used for validity: the tighter of the sensor's and the scan's own.
  static bool rangeValid(float r, float scan_min, float scan_max, double sensor_min, double sensor_max,
                         BeamFault& fault);

 private:
  const SensorModel* sensor_;
  mutable std::vector<float> best_offset_;
};

}  // namespace tread
