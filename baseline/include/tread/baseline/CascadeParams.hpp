#pragma once
/// @file CascadeParams.hpp
/// Parameters of the conventional cascade-of-filters classifier (baseline/config/baseline.yaml,
/// doc/baseline.md).

namespace tread {

/// Thresholds are the robot's limits plus k times the height noise of the beams involved; k is the only tuned
/// value (fixed once on the simulator's tuning scene, doc/baseline.md). The defaults are the shipped values.
struct CascadeParams {
  /// Noise multiplier k of every threshold: limit + k * sigma_h. Tuned on the `tuning` scene.
  double k = 3.0;
  /// Horizontal radius [m] within which neighbours along the scan are compared; 0 = the robot's wheel radius
  /// (the ground truth's "wheel-sized disc").
  double neighbour_radius = 0.0;
  /// Largest bin distance searched for neighbours (bounds the cost when beams are dense).
  int max_neighbour_bins = 64;
  /// Filter 0: median of the heights over +-smoothing_bins neighbouring bins (0 = off) before the other
  /// filters; the height noise is scaled by the median's 1.2533 / sqrt(n).
  int smoothing_bins = 2;
  /// Filter 1: |height above the support plane| > step limit + k sigma_h.
  bool height_filter = true;
  /// Filter 1 allowance: a surface within the slope limit may rise or fall tan(max_slope) per metre of
  /// horizontal distance from the robot before it is an obstacle (ground truth: a ramp within the slope limit
  /// is traversable even above the step limit).
  bool slope_allowance = false;
  /// Filter 2: |h_i - h_j| > min(step up, step down) + k sqrt(sigma_i^2 + sigma_j^2), j the farthest valid
  /// neighbour within neighbour_radius on each side (a step anywhere within the radius shows against it;
  /// comparing every neighbour would multiply the false alarms by the number of comparisons).
  bool difference_filter = true;
  /// Filter 3: slope to the neighbour nearest `slope_baseline` away exceeds the slope limit (plus noise).
  bool slope_filter = true;
  /// Horizontal distance [m] over which the slope is measured; 0 = the neighbour radius (a longer baseline
  /// would flag the floor beyond a wheel radius of a step, which the ground truth calls traversable).
  double slope_baseline = 0.0;
  /// Range noise sigma [m] behind sigma_h = sigma * |d_z|; 0 = the sensor's datasheet figure.
  double range_noise_sigma = 0.0;
};

}  // namespace tread
