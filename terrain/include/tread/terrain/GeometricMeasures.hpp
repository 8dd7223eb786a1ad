#pragma once
/// @file GeometricMeasures.hpp
/// stepHeight and incline of every point of an organized scan (the terrain-adaptive obstacle detection
/// paper, Sec. III-B), after the sliding-window average along the ring and the IMU roll / pitch levelling.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "tread/core/Attitude.hpp"
#include "tread/terrain/OrganizedScan.hpp"
#include "tread/terrain/RingSmoother.hpp"

namespace tread {

/// Parameters of the measures. Defaults: the paper's K = 5, L = 2, x = 0.05 m (Sec. III-B), with the reach
/// along the ring scaled where K columns span less than reach_margin * x (doc/terrain3d.md, "Scaled K").
struct MeasureParams {
  int along_ring_reach = 5;    ///< K: columns searched on each side along the ring
  int across_ring_reach = 2;   ///< L: rings searched above and below in the same column
  double min_distance = 0.05;  ///< x: a neighbour is the first point farther than this in 3D [m]
  /// Sliding-window average along the ring over +-this many columns first (the paper's K; 0 = off).
  int smoothing_half_window = 5;
  /// Scale K with the point spacing: K_ij = clamp(ceil(reach_margin * x / (rho_ij * dphi)), K, max reach),
  /// rho_ij the point's horizontal range and dphi the column step, so that the search can clear x.
  bool scale_along_ring_reach = true;
  double reach_margin = 2.0;      ///< how many times x the scaled reach spans (covers empty cells and noise)
  int max_along_ring_reach = 40;  ///< cap of the scaled K (bounds the comparisons next to the sensor)
};

/// The measures of one scan, in the organized scan's cell layout.
struct TerrainMeasures {
  int rings = 0;
  int columns = 0;
  std::vector<Eigen::Vector3f> point;  ///< smoothed and levelled P_ij [m]; NaN where the cell is empty
  std::vector<float> step_height;      ///< largest |z difference| among the point and its neighbours [m]
  std::vector<float> incline;          ///< angle of that pair's line to the xy-plane [rad], 0 .. pi / 2
  std::vector<uint8_t> neighbours;     ///< neighbours found, 0 .. 4 (0: step_height and incline are 0)
  std::vector<uint8_t> reach;          ///< the along-ring reach K_ij used (0 where empty)
  size_t valid = 0;                    ///< cells with a point
  size_t comparisons = 0;              ///< cells looked at in the searches, over the scan
  int max_comparisons = 0;             ///< the most for one point: at most 2 (K_ij + L) + 1

  /// Clears to rings x columns empty cells (keeps the capacity).
  void reset(int ring_count, int column_count);
};

/// Computes stepHeight and incline; holds no per-scan state but its parameters.
class GeometricMeasures {
 public:
  /// @throw std::invalid_argument for a parameter outside its documented range (TerrainConfigFile's ranges).
  explicit GeometricMeasures(const MeasureParams& params = {});

  /// @param scan the organized scan (sensor frame). @param attitude the robot's roll and pitch (std::nullopt:
  ///   the sensor is taken as level); points are rotated by Attitude::rotation() before the z differences.
  /// @param out receives the measures of every cell.
  void compute(const OrganizedScan& scan, const std::optional<Attitude>& attitude,
               TerrainMeasures& out) const;

  const MeasureParams& params() const { return params_; }

 private:
  void measureRing(int ring, TerrainMeasures& out) const;
  MeasureParams params_;
  RingSmoother smoother_;
};

}  // namespace tread
