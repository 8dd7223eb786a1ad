#pragma once
/// @file FeatureConfig.hpp
/// Parameters of the per-beam features (features/config/features.yaml documents every key and default).

#include <cstdint>

namespace tread {

/// Rolling window of past heights per beam (paper Eq. 4).
struct RollingWindowConfig {
  int size = 20;                   ///< k: entries kept per beam
  int min_entries = 10;            ///< d is available once a beam's window holds this many entries
  double advance_distance = 0.02;  ///< delta-s: one entry per this much odometry travel [m]
  double sigma_floor =
      0.003;                 ///< lower bound on s_i [m] (sensor height noise) so a flat history stays finite
  int recompute_every = 64;  ///< pushes between exact recomputations of the running moments (drift guard)
};

/// Split-and-merge of the (arc length, height) profile of a scan line.
struct SegmentationConfig {
  double tolerance = 0.02;  ///< largest point-to-line distance inside a segment [m]
  double max_gap = 0.30;    ///< a larger step between consecutive points starts a new run [m]
  int min_points = 3;       ///< fewer points do not form a segment
};

/// Which segments are ground.
struct GroundSelectionConfig {
  double max_slope = 0.15;         ///< largest |slope| of a ground segment [rad]
  double expected_height = 0.0;    ///< floor height in the base frame [m]
  double height_tolerance = 0.05;  ///< largest |mean height - expected_height| [m]
  double min_length = 0.10;        ///< shortest ground segment (arc length) [m]
  int min_points = 5;              ///< fewest points of a ground segment
};

/// The step of an isolated point: one with no other point of the line within the radius (the far, sparse end
/// of a tilted scan line, where consecutive returns lie farther apart than a wheel radius).
enum class IsolatedStep : uint8_t {
  /// the larger height difference to its nearest neighbours on the line, the closest evidence of a step there
  /// is (the default)
  Nearest,
  Zero,  ///< 0, as if it sat on perfectly flat ground (the definition before 2026-12-24)
};

/// Local height step h_i of a beam (a single-scan feature beside r).
struct StepConfig {
  /// Half width of the arc-length window along the scan line [m]. Used as is when `wheel_radius` is false; a
  /// caller without a robot also falls back to it.
  double radius = 0.4;
  /// true (the default, features.yaml `radius: wheel_radius`): the window is the robot's wheel radius, set by
  /// applyRobotToFeatureConfig. A wheel meets a step within its radius, which is where the simulator's truth
  /// (and a robot) calls floor an obstacle; a wider window gives the floor beyond it the step of the wall or
  /// box beside it (doc/features.md, "Step radius").
  bool wheel_radius = true;
  /// An isolated point's step. Zero would read "no neighbour" as "flatter than any floor": a one-class
  /// boundary trained on footprint beams, which always have neighbours, rejects it (doc/features.md,
  /// "Isolated points").
  IsolatedStep isolated = IsolatedStep::Nearest;
};

/// Squared-exponential GP hyperparameters: k(a, b) = sf^2 exp(-|a - b|^2 / (2 l^2)) + sn^2 [a == b].
struct GpHyperparameters {
  double signal_sigma = 0.02;  ///< sf [m]
  double length_scale = 0.5;   ///< l [m]
  double noise_sigma = 0.005;  ///< sn [m]
};

/// Prior mean of the ground surface.
enum class SurfacePrior {
  Auto,      ///< Plane for ring (cone) sensors, Constant for planar ones
  Constant,  ///< median ground height
  Plane      ///< robust least-squares plane through the ground points
};

/// The ground-surface GP and its fast path.
struct GroundGpConfig {
  GpHyperparameters hyper;
  /// A planar lidar's points are coplanar by construction: its own scan plane fits every point, obstacles
  /// included, so a plane prior would explain them away. A ring's cone is not coplanar.
  SurfacePrior prior = SurfacePrior::Auto;
  double guard_radius = 0.5;  ///< ground points at least this near a beam are left out of its mean [l]
  int guard_blocks = 1;  ///< blocks per guard radius (the guard leaves out between 1 and 1 + 1/this radii)
  double window_length = 5.0;      ///< fast path: ground points and inducing points within this of a beam [l]
  double inducing_spacing = 0.45;  ///< fast path: inducing points every this along the scan line [l]
  /// e_i is the smaller (in magnitude) of the residuals against the surface predicted from the ground before
  /// the guard only and after it only: at a step (a kerb) the floor beside it is compared with its own side.
  bool one_sided = false;
  /// Each ground point's observation noise is sn^2 + (sigma_range |d_z,i|)^2, its own beam's height noise,
  /// instead of sn^2 alone: dense, steep near beams then average instead of being followed, so the guarded
  /// mean does not extrapolate the slope of a noisy cluster (doc/features.md, "Beam noise in the ground").
  bool beam_noise = true;
  int min_ground_points = 8;            ///< fewer ground points: no surface, r unavailable
  double residual_sigma_floor = 0.003;  ///< lower bound on s_t [m]
};

/// Everything the feature extractor needs.
struct FeatureConfig {
  RollingWindowConfig window;
  SegmentationConfig segmentation;
  GroundSelectionConfig ground;
  GroundGpConfig gp;
  StepConfig step;
};

}  // namespace tread
