#pragma once
/// @file FeatureExtractor.hpp
/// Per-scan terrain features [d_i, r_i] (SVDD paper section 3.1), the local height step h_i and the
/// single-scan score c_i from a scan's base-frame points.

#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "tread/core/BeamPoints.hpp"
#include "tread/core/SensorModel.hpp"
#include "tread/features/BeamFeatures.hpp"
#include "tread/features/FeatureConfig.hpp"
#include "tread/features/GroundSurfaceGp.hpp"
#include "tread/features/LocalHeightStep.hpp"
#include "tread/features/RollingWindow.hpp"
#include "tread/features/SplitAndMerge.hpp"

namespace tread {

/// Which ground-surface GP computes r.
enum class GpMode { Fast, Exact };

/// A beam's height variance from its range noise and |d_z| (gp.beam_noise): (sigma_r |d_z|)^2, 0 when not
/// finite.
inline double beamHeightVariance(double range_sigma, double vertical) {
  const double sh = range_sigma * vertical;
  return std::isfinite(sh) ? sh * sh : 0.0;
}

/// Computes d (rolling window, Eq. 4) and r (guarded GPR ground residual, Eq. 5) for every valid beam.
///
/// r: the valid points are laid out as a height profile (arc length s along the scan line in x-y, height z),
/// segmented by split-and-merge; segments that are near-horizontal, near the expected floor height and long
/// enough are ground. The GP (prior mean: a robust least-squares plane through the ground points) is fit to
/// the ground points and e_i = z_i - mean_i with the guard of GroundSurfaceGp. m_t and s_t are the median
/// and 1.4826 x MAD of e over the ground points (robust to the few obstacle points a ground segment may
/// hold), s_t floored at residual_sigma_floor. Without enough ground points r is unavailable (reason
/// NoGround) and the beam is invalid.
///
/// h_i (every valid beam): the largest height difference to the valid beams within step.radius of arc length
/// (LocalHeightStep). c_i = sqrt(|e_i - m_t| h_i) where r is available: the score a single scan classifies
/// with while d is unavailable (doc/features.md, "Single-scan score").
class FeatureExtractor {
 public:
  /// @param beam_count bins per scan. @param config parameters.
  /// @throw std::invalid_argument as RollingWindow.
  FeatureExtractor(int beam_count, const FeatureConfig& config);

  /// Computes the features of a scan; the rolling window is read, not advanced.
  /// @param points the scan (base frame). @param out receives the features (buffers reused).
  /// @param vertical per bin, |d_z| of the beam's direction in the base frame: with gp.beam_noise each ground
  ///   point's GP noise gains (range noise x |d_z|)^2 (empty: sn alone).
  void compute(const BeamPoints& points, BeamFeatures& out, GpMode mode = GpMode::Fast,
               std::span<const double> vertical = {});
  /// Advances the rolling window with this scan. @param travelled odometry path length [m].
  /// @param keep_out optional per-bin mask of values to keep out (the runtime's obstacle hook).
  /// @return true if the window advanced.
  bool commit(const BeamPoints& points, double travelled, std::span<const uint8_t> keep_out = {});
  /// compute() then commit() without keep-out.
  void process(const BeamPoints& points, double travelled, BeamFeatures& out, GpMode mode = GpMode::Fast,
               std::span<const double> vertical = {});

  const FeatureConfig& config() const { return cfg_; }
  RollingWindow& window() { return window_; }
  GroundSurfaceGp& surface() { return surface_; }
  void setHyperparameters(const GpHyperparameters& hyper);
  /// Declares the scan line closed (a full-turn ring): the guard then wraps where the line closes.
  void setFullTurn(bool full_turn) { full_turn_ = full_turn; }
  /// Declares the scan a cone (ring sensor) rather than a plane: resolves SurfacePrior::Auto.
  void setCone(bool cone) { cone_ = cone; }
  /// setFullTurn(sensor.fullTurn()), setCone(sensor is a ring) and setRangeNoiseSigma(its range noise).
  void configureFor(const SensorModel& sensor);
  /// The range noise that, times a beam's |d_z|, is its height noise in the ground GP (gp.beam_noise) [m].
  void setRangeNoiseSigma(double sigma) { range_noise_sigma_ = sigma; }
  /// Segments of the last scan (indices into its compacted valid points).
  const std::vector<LineSegment>& segments() const { return segments_; }
  /// Selects ground segments by the configured thresholds.
  static bool isGroundSegment(const LineSegment& seg, std::span<const Eigen::Vector2d> profile,
                              const GroundSelectionConfig& cfg);

 private:
  void computeArcLength();
  bool fitPlane();

  FeatureConfig cfg_;
  bool full_turn_ = false;
  bool cone_ = false;
  double range_noise_sigma_ = 0.0;
  RollingWindow window_;
  SplitAndMerge splitter_;
  GroundSurfaceGp surface_;
  LocalHeightStep step_;
  std::vector<LineSegment> segments_;
  std::vector<int> index_;
  std::vector<Eigen::Vector3d> pts_;
  std::vector<double> s_;
  std::vector<Eigen::Vector2d> profile_;
  std::vector<uint8_t> ground_;
  std::vector<double> mean_, mean_right_, extra_var_;
  std::vector<double> scratch_;
  std::vector<float> h_;
  double period_ = 0.0;  ///< arc length of the closed scan line, 0 if open
  Eigen::Vector3d plane_ = Eigen::Vector3d::Zero();
};

}  // namespace tread
