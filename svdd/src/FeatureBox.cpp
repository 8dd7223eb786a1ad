#include "tread/svdd/FeatureBox.hpp"

#include <algorithm>
#include <cmath>

namespace tread {

namespace {

/// The q quantile of v by the nearest rank below (q in [0, 1]); v is reordered.
double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const auto rank = static_cast<size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(rank), v.end());
  return v[rank];
}

}  // namespace

FeatureBox FeatureBox::fromSamples(const Eigen::MatrixXd& scaled, const std::vector<uint8_t>& nonnegative,
                                   double quantile_level, double widen) {
  const Eigen::Index dims = scaled.cols();
  FeatureBox box;
  box.lower.resize(dims);
  box.upper.resize(dims);
  box.lower_is_face.assign(static_cast<size_t>(dims), 1);
  std::vector<double> column(static_cast<size_t>(scaled.rows()));
  for (Eigen::Index k = 0; k < dims; ++k) {
    for (Eigen::Index i = 0; i < scaled.rows(); ++i) column[static_cast<size_t>(i)] = scaled(i, k);
    const bool nonneg =
        static_cast<size_t>(k) < nonnegative.size() && nonnegative[static_cast<size_t>(k)] != 0;
    const double hi = quantile(column, quantile_level);
    const double lo = nonneg ? 0.0 : quantile(column, 1.0 - quantile_level);
    double span = hi - lo;
    if (!(span > 0.0)) span = 1.0;
    box.lower_is_face[static_cast<size_t>(k)] = nonneg ? 0 : 1;
    box.lower(k) = nonneg ? 0.0 : lo - widen * span;
    box.upper(k) = hi + widen * span;
  }
  return box;
}

bool FeatureBox::contains(const double* z) const {
  for (Eigen::Index k = 0; k < lower.size(); ++k)
    if (!(z[k] >= lower(k) && z[k] <= upper(k))) return false;
  return true;
}

double FeatureBox::volume() const {
  return (upper - lower).prod();
}

}  // namespace tread
