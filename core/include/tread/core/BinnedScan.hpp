#pragma once
/// @file BinnedScan.hpp
/// A scan resampled onto its sensor's fixed beam table: index i is always the same physical beam.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace tread {

/// Why a bin holds no usable range in this scan.
enum class BeamFault : uint8_t {
  None = 0,    ///< valid
  NoBeam,      ///< no measured beam fell within half a step of this bin
  NotANumber,  ///< NaN range
  Infinite,    ///< +-inf range (no return)
  Negative,    ///< negative range
  BelowMin,    ///< below range_min (often 0: no return)
  AboveMax,    ///< above range_max
  SelfMask,    ///< the robot's own body (sensor description `self_mask`)
};

/// Counts of faulty beams of one scan (or summed over many), by reason.
struct BeamFaultCounts {
  int64_t nan = 0;
  int64_t inf = 0;
  int64_t negative = 0;
  int64_t below_min = 0;
  int64_t above_max = 0;
  int64_t unbinned = 0;  ///< raw beams whose angle fits no bin, or lost to a nearer beam in the same bin
  /// Of `unbinned`, those lost to a nearer beam in the same bin: bins coarser than the driver's beams
  /// (another table), where beams outside the bins' span only say the table covers less than the driver
  /// publishes.
  int64_t unbinned_shared = 0;
  int64_t self_mask = 0;  ///< bins masked as the robot's own body
  int64_t total() const { return nan + inf + negative + below_min + above_max + unbinned + self_mask; }
  BeamFaultCounts& operator+=(const BeamFaultCounts& o) {
    nan += o.nan;
    inf += o.inf;
    negative += o.negative;
    below_min += o.below_min;
    above_max += o.above_max;
    unbinned += o.unbinned;
    unbinned_shared += o.unbinned_shared;
    self_mask += o.self_mask;
    return *this;
  }
};

/// One scan on the sensor's bin grid. Invalid bins hold range NaN and a fault reason.
struct BinnedScan {
  int64_t stamp_ns = 0;
  std::vector<float> range;        ///< [m], NaN where invalid
  std::vector<float> intensity;    ///< device units, NaN where absent
  std::vector<float> time_offset;  ///< seconds after stamp at which the beam fired (index * time_increment)
  /// measured angle - bin centre angle [rad] of the beam binned here (0 where invalid): projection uses the
  /// measured angle, the per-bin range bias stays per bin
  std::vector<float> angle_offset;
  std::vector<BeamFault> fault;  ///< BeamFault::None where valid
  BeamFaultCounts faults;        ///< raw-beam fault counts of this scan
  int raw_beam_count = 0;        ///< beams in the recorded scan

  bool valid(int i) const { return fault[static_cast<size_t>(i)] == BeamFault::None; }
  int size() const { return static_cast<int>(range.size()); }
  int validCount() const;
  /// Resizes to n bins, all invalid (NoBeam).
  void reset(int n);
};

}  // namespace tread
