#pragma once
/// @file FiringOrderRings.hpp
/// Ring recovery for scans that carry no ring field (KITTI `.bin`): the HDL-64E writes one laser's turn after
/// another, so a ring ends where the azimuth drops back by nearly a full turn.

#include <cstddef>
#include <span>
#include <vector>

#include "tread/io/PointDatasets.hpp"

namespace tread {

/// Parameters of the firing-order ring recovery. The defaults are the rule eval's DatasetScanLines uses on
/// the KITTI files (measured on the shared scans: within a turn the azimuth steps back by at most 0.12 rad).
struct FiringOrderParams {
  int max_rings = 64;            ///< rings of the sensor; points of further turns get no ring
  size_t min_ring_points = 100;  ///< the first points of a turn never end it (jitter back below azimuth 0)
  float ring_end_drop = 1.0f;    ///< an azimuth drop larger than this ends a turn [rad]
};

/// Assigns ring = turn index in file order. Turn 0 is the file's first turn (on KITTI the top laser,
/// +2 deg); so rings are numbered as the file orders them, not by elevation.
class FiringOrderRings {
 public:
  explicit FiringOrderRings(const FiringOrderParams& params = {}) : params_(params) {}

  /// Sets `ring` of every point. A point with a non-finite x, y or z gets ring -1 and does not take part in
  /// the turn detection (a NaN azimuth would hide a turn's end).
  /// @param points in firing order. @return the number of turns found (may exceed max_rings: the points of
  ///   turns beyond it get ring -1, so a scan with too many turns is seen, not merged into the last ring).
  int assign(std::span<DatasetPoint> points) const;
  /// The same from the points' azimuths (atan2(y, x), NaN for an invalid point), for a caller that has them.
  /// @param azimuth per point in firing order [rad]. @param ring receives the ring of each point (same size).
  /// @return the number of turns found.
  int assign(std::span<const float> azimuth, std::span<int> ring) const;

  const FiringOrderParams& params() const { return params_; }

 private:
  FiringOrderParams params_;
};

}  // namespace tread
