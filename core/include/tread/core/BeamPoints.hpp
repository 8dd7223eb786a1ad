#pragma once
/// @file BeamPoints.hpp
/// Per-bin 3D hit points of one scan in the base frame.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace tread {

/// Hit points of one scan, one per bin; invalid bins hold NaN coordinates.
struct BeamPoints {
  int64_t stamp_ns = 0;
  std::vector<Eigen::Vector3f> point;  ///< hit in the base frame (support-plane levelled) [m]
  std::vector<float> height;           ///< height above the support plane [m] (= point.z)
  std::vector<float> range;            ///< the (corrected) range used [m]
  std::vector<uint8_t> valid;          ///< 1 where the bin has a hit

  int size() const { return static_cast<int>(valid.size()); }
  void reset(int n);
};

}  // namespace tread
