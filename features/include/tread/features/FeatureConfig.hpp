#pragma once
/// @file FeatureConfig.hpp
/// Parameters of the per-beam features (features/config/features.yaml documents every key and default).

namespace tread {

/// Rolling window of past heights per beam (paper Eq. 4).
struct RollingWindowConfig {
  int size = 20;                 ///< k: entries kept per beam
  int min_entries = 10;          ///< d is available once a beam's window holds this many entries
  double advance_distance = 0.02;  ///< delta-s: one entry per this much odometry travel [m]
  double sigma_floor = 0.003;    ///< lower bound on s_i [m] (sensor height noise) so a flat history stays finite
  int recompute_every = 64;      ///< pushes between exact recomputations of the running moments (drift guard)
};

/// Split-and-merge of the (arc length, height) profile of a scan line.
struct SegmentationConfig {
  double tolerance = 0.02;  ///< largest point-to-line distance inside a segment [m]
  double max_gap = 0.30;    ///< a larger step between consecutive points starts a new run [m]
  int min_points = 3;       ///< fewer points do not form a segment
};

/// Which segments are ground.
struct GroundSelectionConfig {
  double max_slope = 0.15;        ///< largest |slope| of a ground segment [rad]
  double expected_height = 0.0;   ///< floor height in the base frame [m]
  double height_tolerance = 0.05;  ///< largest |mean height - expected_height| [m]
  double min_length = 0.10;       ///< shortest ground segment (arc length) [m]
  int min_points = 5;             ///< fewest points of a ground segment
};

/// Squared-exponential GP hyperparameters: k(a, b) = sf^2 exp(-|a - b|^2 / (2 l^2)) + sn^2 [a == b].
struct GpHyperparameters {
  double signal_sigma = 0.02;  ///< sf [m]
  double length_scale = 0.5;   ///< l [m]
  double noise_sigma = 0.005;  ///< sn [m]
};

/// The ground-surface GP and its fast path.
struct GroundGpConfig {
  GpHyperparameters hyper;
  double guard_factor = 1.0;   ///< leave-out block length, in length scales (guard radius >= one block)
  int window_blocks = 5;       ///< local window: blocks each side of a beam's block used by the fast path
  int inducing_per_block = 3;  ///< inducing points per block in the fast path
  int min_ground_points = 8;   ///< fewer ground points: no surface, r unavailable
  double residual_sigma_floor = 0.003;  ///< lower bound on s_t [m]
};

/// Everything the feature extractor needs.
struct FeatureConfig {
  RollingWindowConfig window;
  SegmentationConfig segmentation;
  GroundSelectionConfig ground;
  GroundGpConfig gp;
};

}  // namespace tread
