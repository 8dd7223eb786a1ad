#pragma once
/// @file RingSmoother.hpp
/// The pre-processing of the terrain-adaptive obstacle detection paper (Sec. III-B): each point is replaced
/// by the average of the points P_(i+-k)j, 0 <= k <= half window, on its ring, by a sliding window (O(1) per
/// point), to reduce the influence of the range noise on stepHeight and incline.

#include <span>

#include <Eigen/Core>

namespace tread {

/// Sliding-window average along each ring of an organized scan (ring-major, NaN = empty cell).
class RingSmoother {
 public:
  /// @param half_window k of the window +-k columns (0 = no averaging, only the rotation).
  /// @throw std::invalid_argument for a negative half window.
  explicit RingSmoother(int half_window);

  /// Each valid cell of `in` becomes `rotation` times the mean of the valid cells within +-half_window
  /// columns on its ring; empty cells stay NaN (no hole is filled). A ring is one closed turn, so the window
  /// wraps at the seam; a window wider than the ring is cut to the ring. Sums in double: a float running sum
  /// would drift by millimetres over a 2,000-point ring.
  /// @param in rings x columns points, ring-major. @param rings rows. @param columns columns.
  /// @param rotation applied to every averaged point (the IMU levelling; identity for none).
  /// @param out receives the result (same size as in; may not alias it).
  void smooth(std::span<const Eigen::Vector3f> in, int rings, int columns, const Eigen::Matrix3f& rotation,
              std::span<Eigen::Vector3f> out) const;

  int halfWindow() const { return half_window_; }

 private:
  void smoothRing(const Eigen::Vector3f* in, int columns, const Eigen::Matrix3f& rotation,
                  Eigen::Vector3f* out) const;
  int half_window_ = 0;
};

}  // namespace tread
