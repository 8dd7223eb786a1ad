#pragma once
/// @file FeatureScaler.hpp
/// Per-feature transform and robust scale that put the beam features (d, r, residual, step, score) on a
/// common unit before the RBF kernel sees them (doc/svdd.md, "Features and scaling").

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tread/core/Status.hpp"

namespace tread {

/// Monotone transform applied to a raw feature before it is scaled.
enum class FeatureTransform : uint8_t { Identity, Sqrt };

/// How one feature maps to scaled units: y = t(x) / scale.
struct FeatureScale {
  std::string name;
  FeatureTransform transform = FeatureTransform::Identity;
  double scale = 1.0;        ///< robust spread of t(x) over the training samples (> 0)
  bool nonnegative = false;  ///< t(x) >= 0 by construction: 0 is a physical limit, not a boundary of the data
};

/// Maps raw feature vectors to scaled ones. No centering: the RBF kernel is translation invariant, and
/// keeping 0 at 0 keeps the box of FeatureBox simple (a nonnegative feature's lower edge stays 0).
class FeatureScaler {
 public:
  /// An empty scaler (dimension 0), for members filled later; fit and fromScales make real ones.
  FeatureScaler() = default;

  /// Known feature names (the features table's columns): "d", "r", "residual", "step", "score".
  static bool isKnownFeature(const std::string& name);
  /// The transform new boundaries use. d and r are squared ratios (Mahalanobis distance, GP residual over its
  /// sigma) and step the largest of many height differences: all heavy-tailed and >= 0, so Sqrt. residual
  /// (a signed height) and score (already a geometric mean, sqrt(|e| h)): Identity.
  static FeatureTransform transformFor(const std::string& name);
  /// Whether a stored boundary may use `transform` for `name`: transformFor's, or Identity for step (the
  /// boundaries trained before step took the square root keep scoring as they were trained).
  static bool acceptsTransform(const std::string& name, FeatureTransform transform);
  /// d, r, step, score are >= 0; residual is a signed height [m].
  static bool isNonnegative(const std::string& name);
  /// d, r and score are folded deviations: sqrt(d) = |z - mu| / s and sqrt(r) = |e - m| / s are magnitudes of
  /// one signed deviation whose distribution is centred on 0, and score = sqrt(|e| h) carries |e| as a
  /// factor. step, the largest of many height differences, is a range: even on a flat floor its values sit
  /// away from 0, so it has no mirror image. residual is signed already.
  static bool isFoldedDeviation(const std::string& name);

  /// Fits the scales. raw: rows = samples, cols = features in `names` order. scale = 1.4826 * MAD (about the
  /// median) of the transformed values; if a feature's MAD is 0 but it is not constant (more than half the
  /// samples share one value), 1.2533 * the mean absolute deviation about the mean (both factors make the
  /// scale the standard deviation for normal data).
  /// @return BadInput for an unknown or repeated name, empty names, a column count other than names.size(),
  ///   fewer than 2 rows, a NaN/inf value (naming the feature and the sample row), all samples identical, or
  ///   a feature constant over all samples.
  static Expected<FeatureScaler> fit(const std::vector<std::string>& names, const Eigen::MatrixXd& raw);
  /// From stored scales. `nonnegative` is a property of the name and is set from it.
  /// @return BadInput for empty scales, an unknown or repeated name, a scale that is not finite and > 0, or a
  ///   transform that is not the name's.
  static Expected<FeatureScaler> fromScales(std::vector<FeatureScale> scales);

  int dimension() const { return static_cast<int>(scales_.size()); }
  const std::vector<FeatureScale>& scales() const { return scales_; }
  std::vector<std::string> names() const;
  /// The nonnegative flags in feature order (what FeatureBox and selectSvdd take).
  std::vector<uint8_t> nonnegativeFlags() const;
  /// The isFoldedDeviation flags in feature order (what selectSvdd mirrors).
  std::vector<uint8_t> foldedDeviationFlags() const;

  /// y_k = t_k(x_k) / s_k for one sample of dimension() values. Sqrt of a negative (rounding) gives 0.
  void apply(const double* raw, double* scaled) const;
  /// Row-wise apply: rows = samples, cols = dimension().
  Eigen::MatrixXd apply(const Eigen::MatrixXd& raw) const;

 private:
  explicit FeatureScaler(std::vector<FeatureScale> scales) : scales_(std::move(scales)) {}

  std::vector<FeatureScale> scales_;
};

}  // namespace tread
