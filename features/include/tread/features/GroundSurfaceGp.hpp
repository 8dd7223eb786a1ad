#pragma once
/// @file GroundSurfaceGp.hpp
/// The ground surface of one scan line: GPR z = f(x, y) on the ground-segment points, predicted at every
/// valid beam WITHOUT the ground points near that beam (the guard), exactly or by the fast local path.

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "tread/features/FeatureConfig.hpp"
#include "tread/features/SquaredExponentialGp.hpp"

namespace tread {

/// Guard: the scan line (arc length s along the valid points) is cut into blocks of guard_radius * l /
/// guard_blocks. The surface at a beam in block b is predicted from the ground points outside blocks
/// b-guard_blocks..b+guard_blocks, so every ground point within guard_radius * l of the beam (and none
/// farther than (1 + 1/guard_blocks) guard radii) is left out: a small obstacle lying inside a ground segment
/// cannot pull the surface onto itself. A closed scan line (a full-turn ring) can be declared cyclic: block
/// distances then wrap.
///
/// Exact path: one Cholesky over all ground points; leave-out means by the Schur complement of the precision
/// matrix (SquaredExponentialGp::leaveOutMeans). O(n^3).
/// Fast path: per block b a local DTC (projected-process) GP whose inducing points lie every inducing_spacing
/// * l along the scan line within window_length * l of b, trained on the ground points of that window outside
/// the guard. Kernel values between points more than the window apart (5 l by default, k < 4e-6 sf^2) are
/// dropped, so each point's kernel row and each block's Gram sum are computed once per scan: O(n) per scan.
class GroundSurfaceGp {
 public:
  explicit GroundSurfaceGp(const GroundGpConfig& config);

  void setHyperparameters(const GpHyperparameters& hyper);
  const GroundGpConfig& config() const { return cfg_; }

  /// @param period arc length of a closed scan line [m] (its points' s span plus the closing gap), or 0 for
  /// an open one.
  void setCyclic(double period) { period_ = period; }

  /// @param points valid beams of the scan in scan order (base frame).
  /// @param s their arc length along the scan line (non-decreasing, starting at 0) [m].
  /// @param ground 1 for ground-segment points (the training set).
  /// @param plane prior mean of the surface, z = plane(0) + plane(1) x + plane(2) y [m] (the GP models the
  ///   departure from this plane, so a tilted vehicle or a road's cross slope is not a residual).
  /// @param mean receives the guarded surface height at every point.
  /// @param side 0: from the ground on both sides of the guard; -1: only from before it (smaller s); +1: only
  ///   from after it.
  /// @return false if there are fewer than min_ground_points ground points (mean left untouched).
  bool predictFast(std::span<const Eigen::Vector3d> points, std::span<const double> s,
                   std::span<const uint8_t> ground, const Eigen::Vector3d& plane, std::span<double> mean,
                   int side = 0);
  /// Same with the exact reference GP.
  bool predictExact(std::span<const Eigen::Vector3d> points, std::span<const double> s,
                    std::span<const uint8_t> ground, const Eigen::Vector3d& plane, std::span<double> mean,
                    int side = 0);

  /// Per-point observation variance beyond sn^2 (the beam's own height noise) for the next predictions: one
  /// value per point of the calls that follow, or empty for sn^2 alone. A point of variance sn^2 + v weighs
  /// sn^2 / (sn^2 + v) of a point of variance sn^2 in the DTC system (heteroscedastic GP regression).
  /// A value that is not finite and >= 0 counts as 0 (sn^2 alone), the same in both paths.
  void setExtraVariance(std::span<const double> variance);

  /// Guard block length used in the last call [m].
  double blockLength() const { return block_length_; }

 private:
  int countGround(std::span<const uint8_t> ground) const;
  /// Blocks of the original points; returns the block count.
  int assignBlocks(std::span<const double> s);
  bool guarded(int block, int target, int side) const;

  // Fast path steps, in order; each fills the scratch members named in its comment in the .cpp.
  /// A run [lo, hi) of extended blocks whose Gram sums are in the sliding accumulator.
  struct BlockRun {
    int lo = 0, hi = 0;
  };
  void extendSequence(std::span<const Eigen::Vector3d> points, std::span<const double> s,
                      std::span<const uint8_t> ground, const Eigen::Vector3d& plane);
  void indexExtendedBlocks();
  void placeInducingPoints();
  int bandLo(int block) const;
  int bandHi(int block) const;
  void computeKernelRows();
  void layoutBlockGrams();
  void sumBlockGram(int block);
  void computeBandedKuu();
  void resetSlidingSums();
  void addBlockGram(int block, double sign);
  void moveRun(BlockRun& run, int new_lo, int new_hi);
  void slideGuardedWindow(int block, int side);
  void assembleDtcSystem(int u0, int m);
  void predictBlock(int block, std::span<const Eigen::Vector3d> points, const Eigen::Vector3d& plane,
                    std::span<double> mean);
  void predictPlane(int block, std::span<const Eigen::Vector3d> points, const Eigen::Vector3d& plane,
                    std::span<double> mean) const;

  GroundGpConfig cfg_;
  double period_ = 0.0;
  bool cyclic_ = false;
  double block_length_ = 0.0;
  int blocks_ = 0;
  int win_ = 0;
  int gb_ = 1;
  double inv_two_l2_ = 0.0;
  double sf2_ = 0.0;
  std::vector<int> block_;   ///< per original point
  int pad_ = 0;              ///< fast path: blocks copied before and after a cyclic line
  int extended_blocks_ = 0;  ///< fast path: blocks_ + 2 pad_
  int band_ = 0;             ///< fast path: widest band of inducing points of a block
  int used_ground_ = 0;      ///< fast path: ground points in the sliding accumulator
  BlockRun left_, right_;    ///< fast path: the used runs before and after the guard
  // Extended (cyclically padded) sequence used by the fast path.
  std::vector<Eigen::Vector2d> exy_;
  std::vector<double> ez_, es_;
  std::vector<int> eblock_, eorig_;
  std::vector<uint8_t> eground_;
  std::vector<double> esqrt_weight_;  ///< per extended point: sqrt(sn^2 / (sn^2 + its extra variance))
  std::vector<double> wk_, wy_;       ///< weighted kernel columns and targets of one run of ground points
  std::vector<double> extra_var_;
  std::vector<int> block_begin_, inducing_, inducing_begin_;
  std::vector<double> krow_;         ///< per extended point: kernel to the inducing points of its band
  std::vector<int> krow_offset_;     ///< per extended point
  std::vector<float> kexp_;          ///< exponent scratch for krow_
  std::vector<double> gram_, gvec_;  ///< per block: sum of k k^T and k y over its ground points
  std::vector<int> gram_offset_, gvec_offset_;
  std::vector<double> kuu_;  ///< banded K_uu
  std::vector<double> a_, w_;
  std::vector<double> acc_, accv_;  ///< sliding Gram sums of the used blocks, global banded coordinates
  std::vector<int> block_ground_;   ///< ground points per extended block
  // Exact path scratch.
  SquaredExponentialGp exact_;
  std::vector<Eigen::Vector2d> xy_, q_;
  std::vector<double> z_, out_, ground_var_;
  std::vector<uint8_t> excluded_;
  std::vector<int> ground_index_;
};

}  // namespace tread
