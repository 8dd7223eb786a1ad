#pragma once
/// @file MaterialFloorOffsets.hpp
/// How high each floor material reads above the support plane, learned while driving (doc/runtime.md,
/// "Floor offsets"). A lidar's range bias depends on the surface (the SVDD paper's Fig. 6): calibrated on one
/// floor, another floor reads a few millimetres high or low (the simulated hall's granite, 7 mm shorter in
/// range than the PVC the URG-04LX was calibrated on, reads about 5 mm high). The scan line's floor line
/// takes that offset with the attitude error, so a box on that floor, which reads as on the calibration
/// floor, seems lower by the floor's offset. One scan cannot tell the two apart; over many scans the attitude
/// error averages out (the IMU's high-pass keeps the support plane), and what stays is the material's offset.

#include <cstdint>
#include <map>
#include <span>
#include <vector>

#include "tread/core/BeamPoints.hpp"

namespace tread {

/// Parameters of the running estimate.
struct MaterialFloorOffsetsParams {
  /// [s] time constant of the running mean; 0 turns the offsets off (every material reads 0).
  double time_constant_s = 5.0;
  /// [m] beams within this of the corrected floor line are floor beams of their material.
  double floor_band = 0.02;
  int min_beams = 10;  ///< fewer floor beams of a material in a scan: that scan says nothing about it
};

/// A running mean per material of its floor beams' height above the support plane (file comment).
class MaterialFloorOffsets {
 public:
  explicit MaterialFloorOffsets(MaterialFloorOffsetsParams params = {}) : params_(params) {}

  /// The offset of a material (-1: beams without one), 0 until it was seen.
  double offsetOf(int material) const;
  /// Each beam's offset by its material. @param materials one entry per beam (-1: none).
  void offsetsOf(std::span<const int16_t> materials, std::vector<float>& out) const;
  /// Adds one scan: the median height above the support plane of each material's floor beams, less the
  /// scan line's cross slope. Beams without a material (-1: the baseline's, points outside a map without a
  /// default) share one offset, the recent floor's, which follows a change of floor within the time constant.
  /// @param points the levelled base-frame hit points. @param heights each beam's height above the scan's
  ///   corrected floor line (NaN: none). @param materials one entry per beam (-1: none).
  /// @param beam_offsets the offsets the line was corrected by (offsetsOf before this scan's update).
  /// @param line_slope the corrected floor line's slope across the scan (ScanLineGround::slope).
  void update(int64_t stamp_ns, const BeamPoints& points, std::span<const float> heights,
              std::span<const int16_t> materials, std::span<const float> beam_offsets, double line_slope);
  /// Forgets every material (time started over).
  void clear() { means_.clear(); }

 private:
  /// Exponentially weighted mean with its weight, so that the first scans are not pulled toward 0.
  struct RunningMean {
    double sum = 0.0, weight = 0.0;
    int64_t last_ns = 0;
  };

  MaterialFloorOffsetsParams params_;
  std::map<int, RunningMean> means_;
  std::map<int, std::vector<float>> scan_heights_;  ///< reused per-material buffers
};

}  // namespace tread
