#pragma once
/// @file RollingWindow.hpp
/// Per-beam rolling window of past heights and the Mahalanobis feature d_i (SVDD paper Eq. 4).

#include <cstdint>
#include <span>
#include <vector>

#include "tread/core/BeamPoints.hpp"
#include "tread/features/FeatureConfig.hpp"

namespace tread {

/// For each bin, the heights of its previous k entries in a ring buffer with running moments (Welford add and
/// remove, recomputed exactly every `recompute_every` pushes so rounding cannot drift). The window advances
/// with distance travelled, one entry per `advance_distance` of odometry, not per scan: a robot that stands
/// still (in front of a drop, say) never learns what it sees as normal. Invalid ranges neither enter nor get
/// a d. d is available once a bin holds `min_entries` entries; until then the classifier works from r alone.
class RollingWindow {
 public:
  /// @param beam_count bins per scan. @param config window parameters.
  /// @throw std::invalid_argument if beam_count <= 0, size < 2 or min_entries outside [2, size].
  RollingWindow(int beam_count, const RollingWindowConfig& config);

  /// d_i = (z_i - mu_i)^2 / s_i^2 against the entries so far (not changing them).
  /// @param points the current scan. @param d receives d (0 where unavailable).
  /// @param available receives 1 where d is available.
  void evaluate(const BeamPoints& points, std::span<float> d, std::span<uint8_t> available) const;

  /// Pushes the scan's valid heights if the robot moved `advance_distance` since the last push (the first
  /// call always pushes). @param travelled odometry path length so far [m].
  /// @param keep_out optional per-bin mask: 1 keeps that bin's value out (e.g. classified as obstacle).
  /// @return true if the window advanced.
  bool advance(const BeamPoints& points, double travelled, std::span<const uint8_t> keep_out = {});

  /// Forgets everything.
  void clear();

  int beamCount() const { return beams_; }
  int count(int beam) const { return count_[static_cast<size_t>(beam)]; }
  /// Window mean of a bin [m] (0 when empty).
  double mean(int beam) const { return mean_[static_cast<size_t>(beam)]; }
  /// s_i: sample standard deviation of a bin, floored at sigma_floor [m].
  double sigma(int beam) const;

 private:
  void push(size_t beam, float value);
  void recompute(size_t beam);

  int beams_;
  RollingWindowConfig cfg_;
  std::vector<float> ring_;  ///< beams x size
  std::vector<int> head_;    ///< next slot to write
  std::vector<int> count_;
  std::vector<double> mean_, m2_;
  std::vector<int> since_recompute_;
  bool pushed_ = false;
  double last_push_distance_ = 0.0;
};

}  // namespace tread
