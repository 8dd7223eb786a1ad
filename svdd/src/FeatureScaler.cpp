#include "tread/svdd/FeatureScaler.hpp"

#include "tread/core/NumberText.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <sstream>

namespace tread {

namespace {

/// 1 / Phi^-1(3/4): makes the MAD the standard deviation of normal data.
constexpr double kMadToSigma = 1.4826;
/// sqrt(pi / 2): makes the mean absolute deviation the standard deviation of normal data.
constexpr double kMeanAbsToSigma = 1.2533141373155001;

constexpr std::array<const char*, 5> kKnownFeatures = {"d", "r", "residual", "step", "score"};

double transformed(FeatureTransform transform, double x) {
  if (transform == FeatureTransform::Identity) return x;
  return x > 0.0 ? std::sqrt(x) : 0.0;  // a negative squared ratio is rounding
}

double median(std::vector<double> v) {
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(v.begin(), v.begin() + static_cast<long>(mid)));
}

/// Robust spread of one transformed column; 0 when the column is constant (tested exactly: the mean of a
/// constant column need not equal its value in floating point).
double robustScale(const std::vector<double>& y) {
  const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
  if (*lo == *hi) return 0.0;
  const double med = median(y);
  std::vector<double> dev(y.size());
  for (size_t i = 0; i < y.size(); ++i) dev[i] = std::abs(y[i] - med);
  const double mad = median(dev);
  if (mad > 0.0) return kMadToSigma * mad;
  // More than half the samples share one value (for example a step that is mostly 0): the MAD says nothing
  // about the rest, the mean absolute deviation does.
  double mean = 0.0;
  for (double v : y) mean += v;
  mean /= static_cast<double>(y.size());
  double mean_abs = 0.0;
  for (double v : y) mean_abs += std::abs(v - mean);
  return kMeanAbsToSigma * mean_abs / static_cast<double>(y.size());
}

Status checkNames(const std::vector<std::string>& names) {
  if (names.empty()) return Status::badInput("no feature names");
  std::set<std::string> seen;
  for (const auto& name : names) {
    if (!FeatureScaler::isKnownFeature(name))
      return Status::badInput("unknown feature '" + name + "' (known: d, r, residual, step, score)");
    if (!seen.insert(name).second) return Status::badInput("feature '" + name + "' appears twice");
  }
  return Status::ok();
}

Status checkFinite(const std::vector<std::string>& names, const Eigen::MatrixXd& raw) {
  for (Eigen::Index i = 0; i < raw.rows(); ++i)
    for (Eigen::Index k = 0; k < raw.cols(); ++k)
      if (!std::isfinite(raw(i, k)))
        return Status::badInput("feature '" + names[static_cast<size_t>(k)] + "' is " +
                                messageText(raw(i, k)) + " in sample row " + std::to_string(i));
  return Status::ok();
}

bool allRowsIdentical(const Eigen::MatrixXd& raw) {
  for (Eigen::Index i = 1; i < raw.rows(); ++i)
    if (raw.row(i) != raw.row(0)) return false;
  return true;
}

}  // namespace

bool FeatureScaler::isKnownFeature(const std::string& name) {
  return std::find(kKnownFeatures.begin(), kKnownFeatures.end(), name) != kKnownFeatures.end();
}

FeatureTransform FeatureScaler::transformFor(const std::string& name) {
  return (name == "d" || name == "r" || name == "step") ? FeatureTransform::Sqrt : FeatureTransform::Identity;
}

bool FeatureScaler::acceptsTransform(const std::string& name, FeatureTransform transform) {
  return transform == transformFor(name) || (name == "step" && transform == FeatureTransform::Identity);
}

bool FeatureScaler::isNonnegative(const std::string& name) {
  return name != "residual" && isKnownFeature(name);
}

bool FeatureScaler::isFoldedDeviation(const std::string& name) {
  return name == "d" || name == "r" || name == "score";
}

Expected<FeatureScaler> FeatureScaler::fit(const std::vector<std::string>& names,
                                           const Eigen::MatrixXd& raw) {
  if (Status s = checkNames(names); !s) return s;
  if (raw.cols() != static_cast<Eigen::Index>(names.size()))
    return Status::badInput(std::to_string(raw.cols()) + " feature columns for " +
                            std::to_string(names.size()) + " names");
  if (raw.rows() < 2)
    return Status::badInput("need at least 2 samples to fit the feature scales, got " +
                            std::to_string(raw.rows()));
  if (Status s = checkFinite(names, raw); !s) return s;
  if (allRowsIdentical(raw))
    return Status::badInput("all " + std::to_string(raw.rows()) + " samples are identical");
  std::vector<FeatureScale> scales;
  std::vector<double> y(static_cast<size_t>(raw.rows()));
  for (size_t k = 0; k < names.size(); ++k) {
    FeatureScale fs{names[k], transformFor(names[k]), 1.0, isNonnegative(names[k])};
    const auto col = static_cast<Eigen::Index>(k);
    for (Eigen::Index i = 0; i < raw.rows(); ++i)
      y[static_cast<size_t>(i)] = transformed(fs.transform, raw(i, col));
    fs.scale = robustScale(y);
    if (!(fs.scale > 0.0))
      return Status::badInput("feature '" + names[k] + "' is constant (" + messageText(raw(0, col)) +
                              ") over all " + std::to_string(raw.rows()) + " samples");
    scales.push_back(std::move(fs));
  }
  return FeatureScaler(std::move(scales));
}

Expected<FeatureScaler> FeatureScaler::fromScales(std::vector<FeatureScale> scales) {
  std::vector<std::string> names;
  for (const auto& s : scales) names.push_back(s.name);
  if (Status s = checkNames(names); !s) return s;
  for (auto& s : scales) {
    if (!std::isfinite(s.scale) || !(s.scale > 0.0))
      return Status::badInput("feature '" + s.name + "' has scale " + messageText(s.scale) +
                              ", expected a finite value > 0");
    if (!acceptsTransform(s.name, s.transform))
      return Status::badInput("feature '" + s.name + "' has transform " +
                              (s.transform == FeatureTransform::Sqrt ? "sqrt" : "identity") + ", expected " +
                              (transformFor(s.name) == FeatureTransform::Sqrt ? "sqrt" : "identity"));
    s.nonnegative = isNonnegative(s.name);
  }
  return FeatureScaler(std::move(scales));
}

std::vector<std::string> FeatureScaler::names() const {
  std::vector<std::string> out;
  for (const auto& s : scales_) out.push_back(s.name);
  return out;
}

std::vector<uint8_t> FeatureScaler::nonnegativeFlags() const {
  std::vector<uint8_t> out;
  for (const auto& s : scales_) out.push_back(s.nonnegative ? 1 : 0);
  return out;
}

std::vector<uint8_t> FeatureScaler::foldedDeviationFlags() const {
  std::vector<uint8_t> out;
  for (const auto& s : scales_) out.push_back(isFoldedDeviation(s.name) ? 1 : 0);
  return out;
}

void FeatureScaler::apply(const double* raw, double* scaled) const {
  for (size_t k = 0; k < scales_.size(); ++k)
    scaled[k] = transformed(scales_[k].transform, raw[k]) / scales_[k].scale;
}

Eigen::MatrixXd FeatureScaler::apply(const Eigen::MatrixXd& raw) const {
  Eigen::MatrixXd out(raw.rows(), raw.cols());
  for (Eigen::Index k = 0; k < raw.cols() && k < dimension(); ++k) {
    const auto& s = scales_[static_cast<size_t>(k)];
    for (Eigen::Index i = 0; i < raw.rows(); ++i) out(i, k) = transformed(s.transform, raw(i, k)) / s.scale;
  }
  return out;
}

}  // namespace tread
