#include "tread/terrain/TraversabilityForest.hpp"

#include <algorithm>
#include <optional>

#include "RTreesModel.hpp"

namespace tread {
namespace {

constexpr const char* kMagic = "TRDLEVL1";
constexpr const char* kKind = "safe / risky / obstacle forest";
constexpr int kFixedColumns = kGeometricTraversabilityFeatureCount + kTraversabilityTerrainColumns;

std::optional<int> levelIdOf(const std::string& name) {
  for (int l = 0; l < kTraversabilityLevelCount; ++l)
    if (name == traversabilityLevelName(static_cast<TraversabilityLevel>(l))) return l;
  return std::nullopt;
}

}  // namespace

const char* traversabilityLevelName(TraversabilityLevel l) {
  switch (l) {
    case TraversabilityLevel::Safe: return "safe";
    case TraversabilityLevel::Risky: return "risky";
    case TraversabilityLevel::Obstacle: return "obstacle";
    case TraversabilityLevel::Unknown: break;
  }
  return "unknown";
}

TraversabilityLevel mostVotedLevel(const LevelVotes& votes) {
  int best = 0;
  for (int l = 1; l < kTraversabilityLevelCount; ++l)
    if (votes[static_cast<size_t>(l)] >= votes[static_cast<size_t>(best)]) best = l;  // >=: ties go up
  return static_cast<TraversabilityLevel>(best);
}

struct TraversabilityForest::Impl {
  detail::RTreesModel model;
};

TraversabilityForest::TraversabilityForest() : impl_(std::make_unique<Impl>()) {}
TraversabilityForest::~TraversabilityForest() = default;
TraversabilityForest::TraversabilityForest(TraversabilityForest&&) noexcept = default;
TraversabilityForest& TraversabilityForest::operator=(TraversabilityForest&&) noexcept = default;

int TraversabilityForest::trees() const {
  return impl_->model.trees();
}
int TraversabilityForest::semanticClasses() const {
  return std::max(0, columns() - kFixedColumns);
}
int TraversabilityForest::columns() const {
  return impl_->model.features();
}
int TraversabilityForest::depth() const {
  return impl_->model.depth();
}

Expected<TraversabilityForest> TraversabilityForest::train(std::span<const float> rows, int semantic_classes,
                                                           std::span<const TraversabilityLevel> labels,
                                                           const ForestParams& params) {
  if (semantic_classes < 0) return Status::badInput(std::string(kKind) + ": negative semantic class count");
  const auto names = traversabilityFeatureNames(semantic_classes);
  if (rows.size() != labels.size() * names.size())
    return Status::badInput(std::string(kKind) + ": " + std::to_string(rows.size()) + " feature values for " +
                            std::to_string(labels.size()) + " labels of " + std::to_string(names.size()) +
                            " features");
  std::vector<int> y(labels.size());
  for (size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] == TraversabilityLevel::Unknown)
      return Status::badInput(std::string(kKind) + ": sample " + std::to_string(i) + " has no level");
    y[i] = static_cast<int>(labels[i]);
  }
  auto model = detail::RTreesModel::train(rows, y, names, params, kKind);
  if (!model) return model.status();
  TraversabilityForest forest;
  forest.impl_->model = std::move(*model);
  return forest;
}

Status TraversabilityForest::predict(const TraversabilityFeatures& features, std::vector<TraversabilityLevel>& out,
                                     std::vector<LevelVotes>* votes) const {
  if (features.columns != columns())
    return Status::badInput(std::string(kKind) + ": the features have " + std::to_string(features.columns) +
                            " columns, the forest " + std::to_string(columns()));
  const size_t n = features.valid.size();
  out.assign(n, TraversabilityLevel::Unknown);
  if (votes) votes->assign(n, LevelVotes{});
  // Only the rows with features go to OpenCV.
  std::vector<float> x;
  std::vector<size_t> index;
  x.reserve(features.validCount() * static_cast<size_t>(columns()));
  for (size_t i = 0; i < n; ++i)
    if (features.valid[i]) {
      const auto r = features.row(i);
      x.insert(x.end(), r.begin(), r.end());
      index.push_back(i);
    }
  std::vector<int> v;
  impl_->model.votes(x, kTraversabilityLevelCount - 1, v);
  for (size_t k = 0; k < index.size(); ++k) {
    LevelVotes lv{};
    for (int l = 0; l < kTraversabilityLevelCount; ++l)
      lv[static_cast<size_t>(l)] = v[k * kTraversabilityLevelCount + static_cast<size_t>(l)];
    out[index[k]] = mostVotedLevel(lv);
    if (votes) (*votes)[index[k]] = lv;
  }
  return Status::ok();
}

Status TraversabilityForest::save(const std::string& path) const {
  if (columns() == 0) return Status::internal(path + ": no trained forest to save");
  return impl_->model.save(path, kMagic, [](int l) {
    return std::string(traversabilityLevelName(static_cast<TraversabilityLevel>(l)));
  });
}

Expected<TraversabilityForest> TraversabilityForest::load(const std::string& path) {
  auto model = detail::RTreesModel::load(path, kMagic, kKind, levelIdOf, {});
  if (!model) return model.status();
  const int semantic = model->features() - kFixedColumns;
  if (semantic < 0 || model->featureNames() != traversabilityFeatureNames(semantic))
    return Status::badInput(path + ": the model's features are not those of tread's safe / risky / obstacle "
                            "features (" + std::to_string(model->features()) + " columns)");
  TraversabilityForest forest;
  forest.impl_->model = std::move(*model);
  return forest;
}

}  // namespace tread
