#include "tread/terrain/TerrainTraining.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>

#include "tread/terrain/TerrainClassMap.hpp"

namespace tread {
namespace {

using CellKey = std::pair<int, int>;

CellKey key(const CellFeature& f) {
  return {f.cell.x(), f.cell.y()};
}

}  // namespace

std::vector<LabelledCellFeature> labelCellFeatures(std::span<const std::vector<CellFeature>> updates,
                                                   double purity) {
  std::map<CellKey, std::array<uint32_t, kTerrainClassCount>> counts;
  for (const auto& u : updates)
    for (const CellFeature& f : u) {
      auto& c = counts[key(f)];
      for (size_t k = 0; k < c.size(); ++k) c[k] += f.label_counts[k];
    }
  std::vector<LabelledCellFeature> out;
  for (size_t u = 0; u < updates.size(); ++u)
    for (const CellFeature& f : updates[u])
      if (const auto label = cellLabel(counts[key(f)], purity)) out.push_back({f, *label, u});
  return out;
}

std::string TerrainConfusion::text() const {
  std::array<const char*, kTerrainClassCount> names{};
  for (int c = 0; c < kTerrainClassCount; ++c) names[static_cast<size_t>(c)] = terrainClassName(static_cast<TerrainClass>(c));
  return table(names);
}

int azimuthSector(const Eigen::Vector2d& xy, const Eigen::Vector2d& origin, int sectors) {
  if (sectors < 1 || !xy.allFinite() || !origin.allFinite()) return 0;
  const double az = std::atan2(xy.y() - origin.y(), xy.x() - origin.x());
  return std::clamp(static_cast<int>((az + std::numbers::pi) / (2 * std::numbers::pi) * sectors), 0, sectors - 1);
}

Expected<CrossValidationResult> sectorCrossValidation(std::span<const LabelledCellFeature> features,
                                                      const Eigen::Vector2d& origin, int sectors,
                                                      const ForestParams& forest_params,
                                                      const ClassMapParams& map_params) {
  if (sectors < 2) return Status::badInput("sector cross-validation needs at least two sectors");
  const double res = map_params.resolution;
  std::vector<int> sector(features.size());
  for (size_t i = 0; i < features.size(); ++i) {
    const Eigen::Vector2d c = (features[i].feature.cell.cast<double>().array() + 0.5) * res;
    sector[i] = azimuthSector(c, origin, sectors);
  }
  CrossValidationResult r;
  r.sectors = sectors;
  r.train_features_min = SIZE_MAX;
  for (int k = 0; k < sectors; ++k) {
    std::vector<ForestSample> train;
    for (size_t i = 0; i < features.size(); ++i)
      if (sector[i] != k) train.push_back({features[i].feature.f, features[i].label});
    bool any_test = false;
    for (size_t i = 0; i < features.size() && !any_test; ++i) any_test = sector[i] == k;
    if (!any_test) continue;
    auto forest = TerrainForest::train(train, forest_params);
    if (!forest) return Status::badInput("fold " + std::to_string(k) + ": " + forest.status().message());
    r.train_features_min = std::min(r.train_features_min, train.size());
    // Per feature, and fused per cell in update order (a map large enough that nothing rolls out).
    std::map<CellKey, std::pair<ClassCell, TerrainClass>> cells;
    ClassMapParams one = map_params;
    one.size = 1;
    TerrainClassMap fuse_map(one);
    for (size_t i = 0; i < features.size(); ++i) {
      if (sector[i] != k) continue;
      const LabelledCellFeature& f = features[i];
      const ForestVotes v = forest->votes(f.feature.f);
      const auto best = static_cast<int>(std::max_element(v.begin(), v.end()) - v.begin());
      ++r.per_feature.counts[static_cast<size_t>(f.label)][static_cast<size_t>(best)];
      // Fuse through a one-cell map: load the cell's state, fuse, store it back.
      auto& [state, label] = cells[key(f.feature)];
      label = f.label;
      fuse_map.moveTo(Eigen::Vector2d(0.5 * res, 0.5 * res));
      const Eigen::Vector2i g(0, 0);
      fuse_map.setCell(g, state);
      fuse_map.fuse(g, TerrainClassMap::smoothedVotes(v, forest->trees(), forest->classesInUse()));
      state = *fuse_map.cellAt(0.5 * res, 0.5 * res);
    }
    for (const auto& [cell, sl] : cells)
      if (const auto best = TerrainClassMap::best(sl.first))
        ++r.integrated.counts[static_cast<size_t>(sl.second)][static_cast<size_t>(*best)];
  }
  return r;
}

}  // namespace tread
