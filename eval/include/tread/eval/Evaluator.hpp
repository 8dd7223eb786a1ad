#pragma once
/// @file Evaluator.hpp
/// Scores one predictions file against ground truth: pooled confusion, per obstacle type, per obstacle
/// height, coverage and, where scores exist, the ROC curve.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tread/core/Status.hpp"
#include "tread/eval/Confusion.hpp"
#include "tread/eval/RocCurve.hpp"
#include "tread/eval/TruthSet.hpp"
#include "tread/io/PredictionsFile.hpp"

namespace tread {

/// A range of true obstacle heights: lo < |h| <= hi [m] on one side of the support surface (a millimetre's
/// thousandth of slack, so a nominal 4 cm stored as float lands in the bin ending at 4 cm).
struct HeightBin {
  double lo = 0.0;
  double hi = 0.0;
  int sign = 1;  ///< +1 above the surface, -1 below, 0 both (the bin around zero)
  std::string name;
  /// @return true if the signed height h falls in this bin.
  bool contains(double h) const;
};

/// A range of true obstacle heights in units of the beam's own height noise: lo <= |h| / sigma_h,i < hi.
struct SigmaBin {
  double lo = 0.0;
  double hi = 0.0;
  std::string name;
};

/// Figures of one predictions file.
struct EvalResult {
  std::string name;  ///< column title (the method, or the file stem)
  std::string pred_file;
  Confusion pooled;
  std::map<int, Confusion> by_type;  ///< truth obstacle beams by obstacle type
  /// Truth traversable beams by what they hit (the truth's obstacle_type column: 0 the open floor, else the
  /// top of a curb, box, ramp, ... that the truth calls traversable, e.g. wider than the footprint)
  std::map<int, Confusion> by_surface;
  std::map<int, Confusion> by_material;  ///< all scored beams by the material hit (simulator truth)
  std::vector<Confusion>
      by_height;  ///< truth obstacle beams by Evaluator::heightBins(), last = height unknown
  /// Truth obstacle beams by Evaluator::sigmaBins() (own height |h| over the prediction's sigma_h); empty
  /// when the predictions carry no sigma_h column.
  std::vector<Confusion> by_sigma;
  int64_t scans = 0;              ///< scans scored (datasets: scan lines, or records of points)
  int64_t frames = 0;             ///< datasets: labelled frames scored
  int64_t unlabelled_scans = 0;   ///< prediction scans without truth (datasets only: unlabelled frames)
  int64_t ignored_beams = 0;      ///< truth no-return / ignored beams left out
  int64_t scored_with_score = 0;  ///< scored beams with a finite score (the ROC's samples)
  std::optional<RocCurve> roc;    ///< when at least one scored beam has a score
};

/// Scores predictions against truth.
class Evaluator {
 public:
  /// @param pred predictions. @param pred_file its path (for messages). @param truth the ground truth.
  /// @return BadInput naming both files when the beam counts differ, the scan counts differ, or a stamp of
  /// one
  ///   has no counterpart in the other (a dataset's truth need only be a subset of the predictions).
  static Expected<EvalResult> evaluate(const Predictions& pred, const std::string& pred_file,
                                       const TruthSet& truth);

  /// The obstacle height bins, by signed true height (negative = below the support surface).
  static const std::vector<HeightBin>& heightBins();
  /// The bins of own obstacle height in sigma_h units. The first holds obstacle beams at floor level (the
  /// floor beside a step the truth counts as obstacle: no per-beam feature can flag them); the last, at
  /// least 5 sigma_h, is where the SVDD issue's specificity target applies.
  static const std::vector<SigmaBin>& sigmaBins();
};

}  // namespace tread
