#pragma once
/// @file RocCurve.hpp
/// ROC curve and AUC of per-beam scores (positive = traversable, larger = more traversable).

#include <string>
#include <utility>
#include <vector>

#include "tread/core/Status.hpp"

namespace tread {

/// A ROC curve: false positive rate (1 - specificity) against true positive rate (recall) as the score
/// threshold falls from +inf to -inf. Tied scores move along a diagonal, so the AUC equals the Mann-Whitney
/// statistic P(score of a traversable beam > score of an obstacle) + 0.5 P(equal).
class RocCurve {
 public:
  /// @param samples (score, truth is traversable) pairs; NaN scores must be removed by the caller.
  /// @return the curve; empty (auc NaN) unless both classes occur.
  static RocCurve compute(std::vector<std::pair<float, bool>> samples);

  /// Points (fpr, tpr) from (0, 0) to (1, 1).
  const std::vector<std::pair<double, double>>& points() const { return points_; }
  /// Area under the curve; NaN when a class is missing.
  double auc() const { return auc_; }
  int64_t positives() const { return positives_; }
  int64_t negatives() const { return negatives_; }

 private:
  std::vector<std::pair<double, double>> points_;
  double auc_ = 0.0;
  int64_t positives_ = 0;
  int64_t negatives_ = 0;
};

/// Draws one or more ROC curves with a legend (name and AUC) into a PNG (OpenCV), written atomically.
/// @param path target PNG. @param curves the curves. @param names one legend entry per curve.
/// @return IoError naming the file when it cannot be written; BadInput if the sizes differ.
Status writeRocPng(const std::string& path, const std::vector<RocCurve>& curves,
                   const std::vector<std::string>& names);

}  // namespace tread
