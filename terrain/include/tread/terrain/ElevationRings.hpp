#pragma once
/// @file ElevationRings.hpp
/// Ring recovery from elevation, for point lists without a ring field from a lidar whose rings lie far apart
/// in elevation (VLP-16: 2 deg). Not for the HDL-64E: its lasers sit off the axis, so a ring's elevation seen
/// from the origin wanders by 0.4-1.3 deg while rings are 0.2-0.7 deg apart (use FiringOrderRings there).

#include <span>
#include <utility>
#include <vector>

#include "tread/io/PointDatasets.hpp"

namespace tread {

/// Assigns each point the ring whose nominal elevation is nearest to the point's elevation seen from the
/// sensor origin.
class ElevationRings {
 public:
  /// @param elevations nominal elevation of each ring [rad], indexed by ring (any order, e.g. a sensor
  /// preset's
  ///   ring_elevations). @param tolerance largest accepted |elevation - nominal| [rad]; 0 = half the smallest
  ///   gap between two rings' elevations.
  explicit ElevationRings(std::vector<double> elevations, double tolerance = 0.0);

  /// Sets `ring` of every point: the nearest ring within the tolerance, else -1 (also for a non-finite
  /// point).
  void assign(std::span<DatasetPoint> points) const;
  /// The ring of one point, or -1.
  int ringOf(const Eigen::Vector3f& xyz) const;

  double tolerance() const { return tolerance_; }

 private:
  std::vector<std::pair<double, int>> sorted_;  ///< (elevation, ring) by elevation
  double tolerance_ = 0.0;
};

}  // namespace tread
