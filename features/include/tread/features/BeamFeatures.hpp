#pragma once
/// @file BeamFeatures.hpp
/// Per-beam features of one scan: d (paper Eq. 4), r (Eq. 5), height and hit point, validity and reason.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace tread {

/// Why a beam's features are (partly) missing. The most serious reason wins.
enum class FeatureReason : uint8_t {
  Ok = 0,            ///< d and r available
  InvalidRange = 1,  ///< the beam has no usable range: no feature at all
  NoGround = 2,      ///< the scan has too few ground points (e.g. facing a wall): r unavailable
  WindowCold = 3,  ///< the beam's rolling window holds too few entries (cold start, not moved): d unavailable
};

/// Features of one scan, one entry per bin. Unavailable values are 0, never NaN.
struct BeamFeatures {
  int64_t stamp_ns = 0;
  std::vector<float> d;         ///< rolling-window Mahalanobis distance (Eq. 4)
  std::vector<float> r;         ///< normalised ground-surface residual (Eq. 5)
  std::vector<float> residual;  ///< e_i = z_i - GP mean at the beam [m]
  /// h_i: largest |z_j - z_i| over the valid beams within step.radius of arc length [m] (every valid beam)
  std::vector<float> step;
  /// c_i = sqrt(|e_i - m_t| h_i): the single-scan obstacle score [m] (where r is available, else 0). A beam
  /// must both leave the guarded ground surface and sit at a height change: doc/features.md, "Score".
  std::vector<float> score;
  std::vector<float> slope;   ///< |slope angle| of the beam's split-and-merge segment [rad] (pi/2: none)
  std::vector<float> height;  ///< height above the support plane [m]
  std::vector<Eigen::Vector3f> point;  ///< hit point, base frame [m] (0 where invalid)
  std::vector<uint8_t> valid;          ///< 1: range valid and r available (the classifier can use the beam)
  std::vector<uint8_t> d_valid;        ///< 1: d available as well
  std::vector<uint8_t> ground;         ///< 1: the beam lies on a selected ground segment
  std::vector<FeatureReason> reason;
  double residual_median = 0.0;  ///< m_t of this scan [m]
  double residual_sigma = 0.0;   ///< s_t of this scan [m]
  int ground_count = 0;          ///< ground points of this scan

  int size() const { return static_cast<int>(valid.size()); }
  /// Resizes to n bins (buffers reused), everything invalid.
  void reset(int n);
};

}  // namespace tread
