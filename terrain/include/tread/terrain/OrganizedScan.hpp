#pragma once
/// @file OrganizedScan.hpp
/// One turn of a rotating multi-beam lidar arranged as the matrix P_ij of the terrain-adaptive obstacle
/// detection paper (Sec. III-B): column i is the azimuth, row j the ring (laser). Empty cells hold NaN.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace tread {

/// Where the points of one scan went; every input point is counted in exactly one of the last four.
struct OrganizeCounts {
  size_t input = 0;     ///< points given
  size_t placed = 0;    ///< points that own a cell
  size_t invalid = 0;   ///< a NaN or infinite x, y or z: never placed
  size_t no_ring = 0;   ///< ring unknown (-1) or outside 0 .. rings - 1: never placed
  size_t collided = 0;  ///< a second point for a taken cell; the one nearer the column centre keeps it
  int turns = 0;        ///< rings recovered from the firing order (0 when the rings came with the points)
};

/// The matrix P_ij, stored ring-major (cell = ring * columns + column) so that a ring is contiguous: the
/// search along a ring (i +- k) and the sliding-window average walk memory in order.
struct OrganizedScan {
  int rings = 0;
  int columns = 0;
  std::vector<Eigen::Vector3f> point;  ///< P_ij in the sensor frame [m]; NaN where no point fell in the cell
  std::vector<float> intensity;        ///< the point's intensity or remission (NaN where empty)
  std::vector<int32_t> source;         ///< index of the input point in each cell, -1 where empty
  /// Per input point: its cell, the cell it lost to (collided), or -1 (invalid, no ring). Lets per-point
  /// results (labels, predictions) be read for every input point, not only the cell owners.
  std::vector<int32_t> cell_of_point;
  OrganizeCounts counts;

  /// Clears to `rings` x `columns` empty cells and no input point (keeps the capacity).
  void reset(int ring_count, int column_count);
  /// Cell index of column i and ring j (no bounds check).
  size_t cell(int column, int ring) const {
    return static_cast<size_t>(ring) * static_cast<size_t>(columns) + static_cast<size_t>(column);
  }
  /// True where a point fell in the cell.
  bool valid(size_t cell_index) const { return source[cell_index] >= 0; }
  /// Azimuth step between columns [rad]: one turn over the columns.
  double azimuthIncrement() const;
  /// Column of an azimuth in [-pi, pi] [rad]: column 0 starts at -pi (behind the sensor), as the ring
  /// presets' beam tables; -1 for a non-finite azimuth.
  int columnOf(float azimuth) const;
  /// Azimuth of a column's centre [rad].
  double columnAzimuth(int column) const;
};

}  // namespace tread
