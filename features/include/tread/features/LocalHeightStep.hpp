#pragma once
/// @file LocalHeightStep.hpp
/// h_i, the local height step of each point of a scan line: the largest |z_j - z_i| over the points within a
/// radius of arc length. O(n) per scan by two monotonic queues (sliding maximum and minimum). A point with no
/// other point within the radius takes the larger height difference to its nearest neighbours instead
/// (IsolatedStep::Nearest), or 0 (IsolatedStep::Zero).

#include <span>
#include <vector>

#include <Eigen/Core>

#include "tread/features/FeatureConfig.hpp"

namespace tread {

/// Sliding-window height range along a scan line. Holds its scratch so a scan allocates nothing once warm.
class LocalHeightStep {
 public:
  /// @param profile (arc length s, height z) of the points in scan order; s non-decreasing from 0 [m].
  /// @param radius half width of the window [m] (>= 0).
  /// @param period arc length of a closed line, its points' span plus the closing gap (the window wraps where
  ///   it closes), or 0 for an open line [m]. A period shorter than the last s is taken as an open line.
  /// @param out receives h_i = max(max_W z - z_i, z_i - min_W z) per point (same length as profile).
  /// @param isolated what a point alone in its window takes (its window gives 0).
  void compute(std::span<const Eigen::Vector2d> profile, double radius, double period, std::span<float> out,
               IsolatedStep isolated = IsolatedStep::Nearest);

 private:
  std::vector<int> max_queue_, min_queue_;
};

}  // namespace tread
