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
/// all.
struct Confusion {
  int64_t tp = 0;
  int64_t fn = 0;
  int64_t fp = 0;
  int64_t tn = 0;
  int64_t unknown_traversable = 0;  ///< truth traversable, predicted unknown
  int64_t unknown_obstacle = 0;     ///< truth obstacle, predicted unknown

  /// Adds one beam. Ignored truth is skipped.
  void add(TruthLabel truth, PredictedLabel predicted);
  Confusion& operator+=(const Confusion& o);

  /// Beams with a traversable or obstacle truth (known or unknown prediction).
  int64_t scored() const { return tp + fn + fp + tn + unknown_traversable + unknown_obstacle; }
  int64_t traversable() const { return tp + fn + unknown_traversable; }
  int64_t obstacles() const { return fp + tn + unknown_obstacle; }

  /// TP / (TP + FP); NaN without traversable predictions.
  double precision() const;
  /// TP / (TP + FN): traversable beams predicted traversable, among those with a known prediction.
  double recall() const;
  /// TN / (TN + FP): obstacles detected / all obstacles with a known prediction.
  double specificity() const;
  /// (TP + TN) / known predictions.
  double accuracy() const;
  /// (recall + specificity) / 2.
  double balancedAccuracy() const;
  /// Known predictions / scored beams; NaN when nothing is scored.
  double coverage() const;
};

}  // namespace tread
