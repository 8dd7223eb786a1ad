#pragma once
/// @file FeatureBox.hpp
/// The box B of scaled feature space in which a boundary's volume is measured and its decision table is built
/// (doc/svdd.md, "Choosing gamma and nu").

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace tread {

/// An axis-aligned box in scaled units. A side is a "face" when a candidate boundary must not reach it: an
/// accepted point on a face means the boundary is open toward data never seen in training.
struct FeatureBox {
  Eigen::VectorXd lower, upper;
  /// 0 for a nonnegative feature (its lower edge 0 is the physical limit, not a face), 1 for a signed one.
  /// Upper sides are always faces.
  std::vector<uint8_t> lower_is_face;

  /// B: each scaled feature from 0 (nonnegative features) or its (1 - quantile) quantile (signed) to its
  /// `quantile` quantile over `scaled` (rows = samples), widened by `widen` (0.5 = 50 %) of that span on each
  /// side that is a face. A zero span is taken as 1 so the box never collapses. The same box serves every
  /// (gamma, nu) cell, so their volumes compare.
  static FeatureBox fromSamples(const Eigen::MatrixXd& scaled, const std::vector<uint8_t>& nonnegative,
                                double quantile = 0.999, double widen = 0.5);

  int dimension() const { return static_cast<int>(lower.size()); }
  /// True when every coordinate of z (dimension() values) lies in [lower, upper].
  bool contains(const double* z) const;
  /// Product of the side lengths, in scaled units^dimension.
  double volume() const;
};

}  // namespace tread
