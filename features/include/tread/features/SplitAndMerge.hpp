#pragma once
/// @file SplitAndMerge.hpp
/// Split-and-merge segmentation of an ordered 2D polyline into straight segments.

#include <span>
#include <vector>

#include <Eigen/Core>

#include "tread/features/FeatureConfig.hpp"

namespace tread {

/// A straight run of consecutive input points [first, last] (inclusive; neighbouring segments that meet at a
/// corner share that point) with its total-least-squares line.
struct LineSegment {
  int first = 0;
  int last = 0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();  ///< unit, direction.x() >= 0
  double max_deviation = 0.0;  ///< largest distance of a member point to the fitted line
  int count() const { return last - first + 1; }
  /// Slope angle of the fitted line against the first axis [rad], in (-pi/2, pi/2].
  double slopeAngle() const;
};

/// Iterative end-point fit (split) followed by merging of neighbours that together stay within tolerance.
/// Points farther apart than max_gap start a new run. Segments shorter than min_points are dropped.
class SplitAndMerge {
 public:
  explicit SplitAndMerge(const SegmentationConfig& config) : cfg_(config) {}

  /// @param points ordered points (e.g. arc length and height along a scan line).
  /// @param out receives the segments in input order (buffer reused).
  void segment(std::span<const Eigen::Vector2d> points, std::vector<LineSegment>& out);

  const SegmentationConfig& config() const { return cfg_; }

 private:
  void splitRun(std::span<const Eigen::Vector2d> points, int first, int last);
  static double maxDistanceToChord(std::span<const Eigen::Vector2d> points, int first, int last, int* where);
  static void fit(std::span<const Eigen::Vector2d> points, LineSegment& seg);

  SegmentationConfig cfg_;
  std::vector<std::pair<int, int>> stack_;
  std::vector<std::pair<int, int>> pieces_;
};

}  // namespace tread
