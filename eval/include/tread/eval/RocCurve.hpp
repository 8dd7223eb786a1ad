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

/// One legend entry of a ROC PNG, in pixels.
struct RocLegendEntry {
  std::string text;      ///< what is drawn (the label, shortened with "..." only if even the smallest font
                         ///< cannot fit it)
  int swatch_x = 0;      ///< left end of the colour swatch (20 px long)
  int text_x = 0;        ///< left edge of the text
  int baseline = 0;      ///< text baseline (the swatch is drawn at the text's mid-height)
  int text_width = 0;    ///< measured with cv::getTextSize at font_scale
  int text_ascent = 0;   ///< pixels above the baseline
  int text_descent = 0;  ///< pixels below the baseline
};

/// Where the legend of a ROC PNG goes: a box in the lower right of the plot (where ROC curves do not run),
/// sized to its longest label as OpenCV measures it, and moved left, set in a smaller font or, as a last
/// resort, its labels shortened so that every label lies inside the image.
struct RocLegendLayout {
  int left = 0, top = 0, width = 0, height = 0;  ///< the legend's box [px]
  double font_scale = 0.45;                      ///< cv::FONT_HERSHEY_SIMPLEX scale of every entry
  std::vector<RocLegendEntry> entries;
};

/// The legend layout of writeRocPng for these labels on an image of the given size [px].
RocLegendLayout rocLegendLayout(const std::vector<std::string>& labels, int image_width, int image_height);

/// Draws one or more ROC curves with a legend (name and AUC) into a PNG (OpenCV), written atomically.
/// @param path target PNG. @param curves the curves. @param names one legend entry per curve (drawn as
///   "NAME  AUC 0.1234", laid out by rocLegendLayout).
/// @return IoError naming the file when it cannot be written; BadInput if the sizes differ.
Status writeRocPng(const std::string& path, const std::vector<RocCurve>& curves,
                   const std::vector<std::string>& names);

}  // namespace tread
