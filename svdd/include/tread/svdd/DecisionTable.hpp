#pragma once
/// @file DecisionTable.hpp
/// The per-beam decision at scan rate: R^2 - F tabulated on a regular grid over the feature box, with a guard
/// band around the boundary where the model is evaluated exactly (doc/svdd.md, "Decision table").

#include <memory>
#include <vector>

#include "tread/svdd/FeatureBox.hpp"
#include "tread/svdd/SvddModel.hpp"

namespace tread {

/// Bilinear (2-D) or linear (1-D) interpolation of SvddModel::score. Interpolation never flips a label: each
/// cell keeps a bound of its interpolation error, and a value within that bound of 0 is recomputed exactly.
class DecisionTable {
 public:
  /// An empty table without a model: score() is NaN until a built table is assigned.
  DecisionTable() = default;

  /// Tabulates model->score over box, `resolution` nodes per axis (clamped to 2 .. 2048). For more than 2
  /// dimensions, or a box whose dimension is not the model's, the table is empty and score() is exact.
  /// The guard of a cell is twice the largest interpolation error measured at its centre and edge midpoints.
  static DecisionTable build(std::shared_ptr<const SvddModel> model, const FeatureBox& box,
                             int resolution = 256);

  /// R^2 - F at a scaled feature vector (the model's dimension): interpolated inside the box, exact outside
  /// it or where |interpolated| <= the cell's guard. Its sign is the model's label.
  double score(const double* scaled) const;
  /// Whether score() interpolates (1-D or 2-D model) rather than always evaluating exactly.
  bool tabulated() const { return !values_.empty(); }
  /// The largest guard over all cells (0 when not tabulated): the widest band evaluated exactly.
  double maxGuard() const { return max_guard_; }
  const std::shared_ptr<const SvddModel>& model() const { return model_; }

 private:
  void build2d();
  double score1d(double y) const;
  double score2d(const double* y) const;

  std::shared_ptr<const SvddModel> model_;
  int dims_ = 0, nodes_ = 0;
  double lower_[2] = {0, 0}, step_[2] = {1, 1}, inv_step_[2] = {1, 1}, upper_[2] = {0, 0};
  std::vector<double> values_;  ///< node values, x fastest: values_[j * nodes_ + i]
  std::vector<float> guards_;   ///< per cell: guards_[j * (nodes_ - 1) + i]
  double max_guard_ = 0.0;
};

}  // namespace tread
