#pragma once
/// @file ScanOrganizer.hpp
/// Builds the matrix P_ij (OrganizedScan) of one turn of a rotating multi-beam lidar from a point list: the
/// azimuth gives the column, the ring (from the points, their firing order or their elevation) the row.

#include <optional>
#include <span>
#include <vector>

#include "tread/io/PointDatasets.hpp"
#include "tread/terrain/ElevationRings.hpp"
#include "tread/terrain/FiringOrderRings.hpp"
#include "tread/terrain/OrganizedScan.hpp"

namespace tread {

/// Where the row of a point comes from.
enum class RingSource {
  Field,        ///< the point's own ring (CASIA frames, a PointCloud2 with a ring field)
  FiringOrder,  ///< recovered from the firing order (KITTI `.bin`, FiringOrderRings)
  Elevation     ///< the ring of nearest nominal elevation (ElevationRings; VLP-16-like sensors only)
};

/// Parameters of the organizer. Defaults: the HDL-64E of KITTI (64 rings, 2083 firings per turn at 10 Hz,
/// 0.1728 deg, as the `hdl64e_ring` preset), rings from the firing order.
struct OrganizerParams {
  int rings = 64;
  int columns = 2083;
  RingSource ring_source = RingSource::FiringOrder;
  FiringOrderParams firing_order;    ///< used with FiringOrder (its max_rings is taken from `rings`)
  std::vector<double> elevations;    ///< nominal ring elevations [rad], used with Elevation
  double elevation_tolerance = 0.0;  ///< ElevationRings' tolerance [rad]; 0 = half the smallest ring gap
};

/// Organizes scans; holds its scratch, so a scan allocates nothing once warm.
class ScanOrganizer {
 public:
  /// @throw std::invalid_argument for rings or columns below 1, or Elevation without elevations.
  explicit ScanOrganizer(const OrganizerParams& params = {});

  /// Fills `out` (reset to rings x columns) from `points`. Never fails: a point with a non-finite coordinate
  /// is counted invalid, one without a usable ring no_ring, a second point for a cell collided (the point
  /// nearer the column's centre azimuth keeps the cell, as the 2D scan binning does).
  /// @param points one turn, in firing order for RingSource::FiringOrder.
  void organize(std::span<const DatasetPoint> points, OrganizedScan& out);

  const OrganizerParams& params() const { return params_; }

 private:
  void assignRings(std::span<const DatasetPoint> points, OrganizeCounts& counts);
  OrganizerParams params_;
  std::optional<ElevationRings> elevation_rings_;  ///< built once, for RingSource::Elevation
  std::vector<float> azimuth_;
  std::vector<int> ring_;
  std::vector<float> offset_;  ///< per cell: |azimuth - column centre| of its owner, in columns
};

}  // namespace tread
