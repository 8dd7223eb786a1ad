#pragma once
/// @file EvalReport.hpp
/// Text (side by side, one column per predictions file) and JSON renderings of evaluation results.

#include <string>
#include <vector>

#include "tread/eval/Evaluator.hpp"
#include "tread/eval/TruthSet.hpp"

namespace tread {

/// Renders EvalResults; both forms hold the same figures.
class EvalReport {
 public:
  /// @param truth the truth scored against. @param results one per predictions file, in column order.
  EvalReport(const TruthSet& truth, std::vector<EvalResult> results);

  /// Table with one column per predictions file: coverage, precision, recall, specificity, AUC, confusion,
  /// specificity per obstacle type and per obstacle height bin.
  std::string text() const;
  /// The same figures as a JSON document (doc/eval.md lists the keys).
  std::string json() const;

  const std::vector<EvalResult>& results() const { return results_; }

 private:
  const TruthSet* truth_;
  std::vector<EvalResult> results_;
};

}  // namespace tread
