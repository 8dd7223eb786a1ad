#include "tread/terrain/TerrainFeatureGrid.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace tread {

TerrainFeatureGrid::TerrainFeatureGrid(const ClassMapParams& params)
    : params_(params), grid_(params.resolution, params.size) {
  if (params_.min_points < 3)
    throw std::invalid_argument("TerrainFeatureGrid: min_points must be at least 3");
}

size_t TerrainFeatureGrid::add(std::span<const DatasetPoint> points, const Eigen::Isometry3d& sensor_to_grid,
                               std::span<const std::optional<TerrainClass>> labels) {
  size_t added = 0;
  const double res = grid_.resolution();
  const bool with_labels = labels.size() == points.size();
  for (size_t i = 0; i < points.size(); ++i) {
    const DatasetPoint& p = points[i];
    if (!p.xyz.allFinite() || !std::isfinite(p.intensity)) continue;
    const Eigen::Vector3d q = sensor_to_grid * p.xyz.cast<double>();
    const auto g = grid_.globalIndex(q.x(), q.y());
    if (!g || !grid_.inWindow(*g)) continue;
    FeatureCellSums& c = grid_.at(*g);
    // Relative to the cell's corner: the sums of squares stay small, the covariance exact in double.
    const Eigen::Vector3d d(q.x() - g->x() * res, q.y() - g->y() * res, q.z());
    c.n += 1;
    c.max_r = c.n == 1 ? p.intensity : std::max(c.max_r, p.intensity);
    c.sum_r += p.intensity;
    c.sum_r2 += static_cast<double>(p.intensity) * p.intensity;
    c.s += d;
    c.ss.noalias() += d * d.transpose();
    if (with_labels && labels[i]) ++c.labels[static_cast<size_t>(*labels[i])];
    ++added;
  }
  return added;
}

std::optional<TerrainFeatureVector> featureOf(const FeatureCellSums& c) {
  if (c.n < 3) return std::nullopt;
  const double n = c.n;
  const double mean_r = c.sum_r / n;
  const double var_r = std::max(0.0, c.sum_r2 / n - mean_r * mean_r);
  const Eigen::Vector3d mean = c.s / n;
  Eigen::Matrix3d cov = c.ss / n - mean * mean.transpose();
  cov = 0.5 * (cov + cov.transpose());
  // Eigenvalues in increasing order: the first is the roughness, its eigenvector the normal.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  const double roughness = std::max(0.0, es.eigenvalues()(0));
  const Eigen::Vector3d normal = es.eigenvectors().col(0);
  const double slope = std::acos(std::min(1.0, std::abs(normal.z()) / std::max(normal.norm(), 1e-300)));
  return TerrainFeatureVector{c.max_r, static_cast<float>(mean_r), static_cast<float>(std::sqrt(var_r)),
                              static_cast<float>(roughness), static_cast<float>(slope)};
}

std::optional<TerrainClass> cellLabel(const std::array<uint32_t, kTerrainClassCount>& counts, double purity) {
  uint32_t total = 0, top = 0;
  size_t best = 0;
  for (size_t c = 0; c < counts.size(); ++c) {
    total += counts[c];
    if (counts[c] > top) top = counts[c], best = c;
  }
  if (total < kMinLabelledPoints || top < purity * total) return std::nullopt;
  return static_cast<TerrainClass>(best);
}

void TerrainFeatureGrid::computeFeatures(std::vector<CellFeature>& out) {
  out.clear();
  const auto min_points = static_cast<uint32_t>(params_.min_points);
  grid_.forEach([&](const Eigen::Vector2i& g, FeatureCellSums& c) {
    if (c.n < min_points) return;
    if (const auto f = featureOf(c)) {
      CellFeature cf;
      cf.cell = g;
      cf.f = *f;
      cf.points = c.n;
      cf.label_counts = c.labels;
      out.push_back(cf);
    }
    c = FeatureCellSums{};
  });
}

}  // namespace tread
