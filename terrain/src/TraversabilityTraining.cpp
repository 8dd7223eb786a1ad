#include "tread/terrain/TraversabilityTraining.hpp"

#include <algorithm>
#include <optional>
#include <random>
#include <stdexcept>

#include "tread/terrain/TerrainClassMap.hpp"

namespace tread {

std::string LevelConfusion::text() const {
  std::array<const char*, kTraversabilityLevelCount> names{};
  for (int l = 0; l < kTraversabilityLevelCount; ++l)
    names[static_cast<size_t>(l)] = traversabilityLevelName(static_cast<TraversabilityLevel>(l));
  return table(names);
}

void appendTrainingPoints(const TraversabilityFeatures& features, std::span<const TraversabilityLevel> levels,
                          const std::vector<uint8_t>& take, TraversabilityTrainingSet& set) {
  const size_t n = features.valid.size();
  if (levels.size() != n || take.size() != n)
    throw std::invalid_argument("appendTrainingPoints: levels and take need one entry per point");
  const int semantic = features.columns - kGeometricTraversabilityFeatureCount - kTraversabilityTerrainColumns;
  if (!set.labels.empty() && semantic != set.semantic_classes)
    throw std::invalid_argument("appendTrainingPoints: rows of another width than the set's");
  set.semantic_classes = semantic;
  for (size_t i = 0; i < n; ++i) {
    if (!features.valid[i] || levels[i] == TraversabilityLevel::Unknown || !take[i]) continue;
    const auto r = features.row(i);
    set.rows.insert(set.rows.end(), r.begin(), r.end());
    set.labels.push_back(levels[i]);
  }
}

void subsampleTrainingSet(TraversabilityTrainingSet& set, size_t max_samples, uint64_t seed) {
  const size_t n = set.size();
  if (n <= max_samples || n == 0) return;
  const size_t cols = set.rows.size() / n;
  // A partial Fisher-Yates shuffle with the 64-bit Mersenne Twister, whose sequence the standard fixes (the
  // library's distributions and std::shuffle are not fixed across platforms).
  std::mt19937_64 rng(seed);
  std::vector<size_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = i;
  for (size_t i = 0; i < max_samples; ++i) std::swap(order[i], order[i + rng() % (n - i)]);
  order.resize(max_samples);
  std::sort(order.begin(), order.end());
  TraversabilityTrainingSet out;
  out.semantic_classes = set.semantic_classes;
  out.rows.reserve(max_samples * cols);
  for (size_t i : order) {
    out.rows.insert(out.rows.end(), set.rows.begin() + static_cast<std::ptrdiff_t>(i * cols),
                    set.rows.begin() + static_cast<std::ptrdiff_t>((i + 1) * cols));
    out.labels.push_back(set.labels[i]);
  }
  set = std::move(out);
}

Expected<TraversabilityCrossValidationResult> traversabilitySectorCrossValidation(
    const LabelledScan& scan, std::span<const LabelledCellFeature> terrain_features,
    const TraversabilityCrossValidationParams& p) {
  if (p.sectors < 2) return Status::badInput("sector cross-validation needs at least two sectors");
  TraversabilityCrossValidationResult r;
  auto truth = deriveTraversabilityLabels(scan.points, scan.pose, scan.labels, p.rule, scan.label_file);
  if (!truth) return truth.status();
  r.truth = std::move(*truth);
  const size_t n = scan.points.size();
  const Eigen::Vector2d origin = scan.pose.translation().head<2>();
  std::vector<int> sector(n, -1);
  for (size_t i = 0; i < n; ++i)
    if (scan.points[i].xyz.allFinite())
      sector[i] = azimuthSector((scan.pose * scan.points[i].xyz.cast<double>()).head<2>(), origin, p.sectors);
  std::vector<int> cell_sector(terrain_features.size());
  for (size_t i = 0; i < terrain_features.size(); ++i)
    cell_sector[i] = azimuthSector(
        (terrain_features[i].feature.cell.cast<double>().array() + 0.5) * p.map.resolution, origin, p.sectors);
  r.predicted.assign(n, TraversabilityLevel::Unknown);
  r.votes.assign(n, LevelVotes{});
  std::vector<LevelVotes> votes;
  r.train_points_min = SIZE_MAX;
  TraversabilityFeatureExtractor extractor(p.features);
  TraversabilityFeatures features;
  std::vector<TraversabilityLevel> predicted;
  for (int k = 0; k < p.sectors; ++k) {
    if (std::find(sector.begin(), sector.end(), k) == sector.end()) continue;
    const auto fail = [&](const Status& s) {
      return Status::badInput("fold " + std::to_string(k) + ": " + s.message());
    };
    std::optional<TerrainForest> terrain;
    if (!terrain_features.empty()) {
      std::vector<ForestSample> train;
      for (size_t i = 0; i < terrain_features.size(); ++i)
        if (cell_sector[i] != k) train.push_back({terrain_features[i].feature.f, terrain_features[i].label});
      auto forest = TerrainForest::train(train, p.forest);
      if (!forest) return fail(forest.status());
      terrain = std::move(*forest);
    }
    TerrainMapper mapper(p.map, terrain ? &*terrain : nullptr);
    mapper.addScan(scan.points, scan.pose, scan.stamp_s);
    if (Status s = extractor.compute(scan.points, scan.pose, terrain ? &mapper.map() : nullptr, {}, 0, features);
        !s)
      return fail(s);
    std::vector<uint8_t> take(n);
    for (size_t i = 0; i < n; ++i) take[i] = sector[i] >= 0 && sector[i] != k;
    TraversabilityTrainingSet set;
    appendTrainingPoints(features, r.truth.level, take, set);
    subsampleTrainingSet(set, p.max_training_points, p.seed + static_cast<uint64_t>(k));
    r.train_points_min = std::min(r.train_points_min, set.size());
    auto forest = TraversabilityForest::train(set.rows, 0, set.labels, p.forest);
    if (!forest) return fail(forest.status());
    if (Status s = forest->predict(features, predicted, &votes); !s) return fail(s);
    for (size_t i = 0; i < n; ++i)
      if (sector[i] == k) {
        r.predicted[i] = predicted[i];
        r.votes[i] = votes[i];
      }
  }
  for (size_t i = 0; i < n; ++i) {
    const TraversabilityLevel t = r.truth.level[i];
    if (t == TraversabilityLevel::Unknown) continue;
    if (r.predicted[i] == TraversabilityLevel::Unknown) {
      ++r.labelled_without_features;
      continue;
    }
    ++r.confusion.counts[static_cast<size_t>(t)][static_cast<size_t>(r.predicted[i])];
  }
  return r;
}

}  // namespace tread
