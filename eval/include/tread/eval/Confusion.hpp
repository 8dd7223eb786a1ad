#pragma once
/// @file Confusion.hpp
/// Confusion matrix with traversable as the positive class, as in the SVDD paper's Tables 1-2.

#include <cstdint>

#include "tread/eval/TruthSet.hpp"
#include "tread/io/PredictionsFile.hpp"

namespace tread {

/// Counts of scored beams. Positive = traversable: TP traversable predicted traversable, FN traversable
/// predicted obstacle, FP obstacle predicted traversable (a missed obstacle), TN obstacle predicted obstacle.
/// Unknown predictions are counted apart and enter only the coverage figure. Ignored truth is not counted at
/// all. Labelled dataset points that no beam carries (lost to binning, doc/eval.md) are errors: a lost
/// traversable point counts as missed in the recall, a lost obstacle as undetected in the specificity.
struct Confusion {
  int64_t tp = 0;
  int64_t fn = 0;
  int64_t fp = 0;
  int64_t tn = 0;
  int64_t unknown_traversable = 0;  ///< truth traversable, predicted unknown
  int64_t unknown_obstacle = 0;     ///< truth obstacle, predicted unknown
  int64_t lost_traversable = 0;     ///< truth traversable, carried by no beam (an error)
  int64_t lost_obstacle = 0;        ///< truth obstacle, carried by no beam (an error)

  /// Adds one beam. Ignored truth is skipped.
  void add(TruthLabel truth, PredictedLabel predicted);
  /// Adds one labelled point that no beam carries. Ignored truth is skipped.
  void addLost(TruthLabel truth);
  Confusion& operator+=(const Confusion& o);

  /// Beams (and lost points) with a traversable or obstacle truth, whatever the prediction.
  int64_t scored() const {
    return tp + fn + fp + tn + unknown_traversable + unknown_obstacle + lost_traversable + lost_obstacle;
  }
  int64_t traversable() const { return tp + fn + unknown_traversable + lost_traversable; }
  int64_t obstacles() const { return fp + tn + unknown_obstacle + lost_obstacle; }

  /// TP / (TP + FP); NaN without traversable predictions.
  double precision() const;
  /// TP / (TP + FN + lost): traversable beams predicted traversable, among those with a known prediction
  /// and the lost points.
  double recall() const;
  /// TN / (TN + FP + lost): obstacles detected / all obstacles with a known prediction and the lost ones.
  double specificity() const;
  /// (TP + TN) / (known predictions + lost points).
  double accuracy() const;
  /// (recall + specificity) / 2.
  double balancedAccuracy() const;
  /// Known predictions / scored beams; NaN when nothing is scored.
  double coverage() const;
};

}  // namespace tread
