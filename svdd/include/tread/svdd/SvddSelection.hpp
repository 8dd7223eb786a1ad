#pragma once
/// @file SvddSelection.hpp
/// Choosing (gamma, nu) for one terrain's boundary: contiguous-time k-fold cross-validation of the held-out
/// acceptance, then the smallest enclosed volume among the candidates that accept enough (Tax and Duin's
/// criterion; the paper's section 3.3 uses fivefold cross-validation). doc/svdd.md, "Choosing gamma and nu".

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tread/core/Status.hpp"
#include "tread/svdd/FeatureBox.hpp"
#include "tread/svdd/SvddModel.hpp"

namespace tread {

/// The grid and the criterion. Defaults: doc/svdd.md.
struct SvddSelectionConfig {
  /// RBF widths in scaled units (features have robust sigma ~1): about log-spaced 0.02 .. 2 (kernel widths
  /// 1 / sqrt(gamma) from 7 to 0.7 sigma).
  std::vector<double> gammas = {0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0};
  /// Outlier fractions; held-out acceptance is at most about 1 - nu, so the values that can meet 0.997 are
  /// <= 0.003 and 0.01 shows what a tighter boundary would cost.
  std::vector<double> nus = {0.0005, 0.001, 0.002, 0.003, 0.01};
  int folds = 5;
  double min_acceptance = 0.997;  ///< held-out fraction that must score >= 0
  int64_t min_heldout = 5000;     ///< fewer held-out samples cannot resolve 0.997 (0.3 % of 5000 is 15)
  int volume_points = 200000;     ///< uniform Monte-Carlo points in the box (same for every cell)
  double box_quantile = 0.999;
  double box_widen = 0.5;
  uint64_t seed = 1;
  int threads = 2;
};

/// One (gamma, nu) candidate of the grid.
struct SvddCvCell {
  double gamma = 0, nu = 0;
  double acceptance = 0;  ///< accepted / heldout, summed over the folds evaluated
  int64_t heldout = 0, accepted = 0;
  /// Folds evaluated: fewer than SvddSelectionConfig::folds when the cell rejected too many held-out samples
  /// to reach min_acceptance (its remaining folds are skipped unless no cell passes).
  int folds_evaluated = 0;
  double volume = NAN, volume_se = NAN;  ///< accepted fraction of the box and its binomial standard error
  bool accepts_face = false;             ///< the all-rows model accepts a point on a face of the box
  int support_vectors = 0;               ///< of the all-rows model (0 when it was not trained)
  bool eligible = false;
};

/// The outcome: the chosen cell's model trained on all rows, the whole table and the box it was measured in.
struct SvddSelection {
  std::shared_ptr<const SvddModel> model;
  SvddCvCell chosen;
  std::vector<SvddCvCell> table;  ///< gammas outer, nus inner
  FeatureBox box;
  bool criterion_met = false;  ///< an eligible cell existed
  std::vector<std::string> warnings;
};

/// Chooses (gamma, nu) on scaled samples whose rows are in time order; fold k is the k-th contiguous block
/// (neighbouring scans are correlated, random folds overstate acceptance). `nonnegative` flags the features
/// whose lower box edge is 0 (FeatureScaler::nonnegativeFlags). Deterministic for a given seed regardless of
/// the thread count. `mirrored` (empty: none) flags nonnegative features that are folded deviations: every
/// other row, in time order, is trained on with those coordinates negated, so that 0, the centre of the
/// signed deviation, is the centre of the data and not a face of it (doc/svdd.md, "Mirrored deviations");
/// held-out rows and the volume box stay as given, since they are what the runtime scores. A cell's folds run
/// in order and stop once it can no longer reach min_acceptance (unless no cell passes; then every fold runs,
/// so the fallback compares full acceptances).
/// @return BadInput for fewer rows than 2 * folds, folds < 2, a NaN/inf value, empty grids, a flag count other
///   than the column count, a mirrored flag on a signed feature, or a grid value libsvm cannot take
///   (gamma <= 0, nu outside (0, 1]).
Expected<SvddSelection> selectSvdd(const Eigen::MatrixXd& scaled, const std::vector<uint8_t>& nonnegative,
                                   const SvddSelectionConfig& config = {},
                                   const std::vector<uint8_t>& mirrored = {});

/// The CV table as text lines: gamma, nu, acceptance, held-out, folds, volume +- se, face, SVs, eligible,
/// chosen mark.
std::string formatCvTable(const SvddSelection& selection);
/// The same for a stored table (boundary.yaml), marking the cell with the chosen gamma and nu.
std::string formatCvTable(const std::vector<SvddCvCell>& table, double chosen_gamma, double chosen_nu);

}  // namespace tread
