#include "tread/terrain/TerrainForest.hpp"

#include <algorithm>

#include "RTreesModel.hpp"

namespace tread {
namespace {

constexpr const char* kMagic = "TRDFRST1";
constexpr const char* kKind = "terrain forest";

const std::vector<std::string>& featureNames() {
  static const std::vector<std::string> names(kTerrainFeatureNames.begin(), kTerrainFeatureNames.end());
  return names;
}

std::optional<int> classIdOf(const std::string& name) {
  const auto c = terrainClassFromName(name);
  return c ? std::optional<int>(static_cast<int>(*c)) : std::nullopt;
}

}  // namespace

struct TerrainForest::Impl {
  detail::RTreesModel model;  ///< untrained (no features) until train() or load()
};

TerrainForest::TerrainForest() : impl_(std::make_unique<Impl>()) {}
TerrainForest::~TerrainForest() = default;
TerrainForest::TerrainForest(TerrainForest&&) noexcept = default;
TerrainForest& TerrainForest::operator=(TerrainForest&&) noexcept = default;

TerrainForest TerrainForest::fromModel(detail::RTreesModel&& model) {
  TerrainForest forest;
  for (int c : model.classes()) forest.in_use_[static_cast<size_t>(c)] = true;
  forest.impl_->model = std::move(model);
  return forest;
}

int TerrainForest::trees() const {
  return impl_->model.trees();
}

int TerrainForest::classCount() const {
  return static_cast<int>(std::count(in_use_.begin(), in_use_.end(), true));
}

int TerrainForest::depth() const {
  return impl_->model.depth();
}

Expected<TerrainForest> TerrainForest::train(std::span<const ForestSample> samples, const ForestParams& p) {
  std::vector<float> x;
  std::vector<int> y;
  x.reserve(samples.size() * kTerrainFeatureCount);
  y.reserve(samples.size());
  for (const ForestSample& s : samples) {
    x.insert(x.end(), s.f.begin(), s.f.end());
    y.push_back(static_cast<int>(s.label));
  }
  auto model = detail::RTreesModel::train(x, y, featureNames(), p, kKind);
  if (!model) return model.status();
  return fromModel(std::move(*model));
}

void TerrainForest::votes(std::span<const TerrainFeatureVector> f, std::vector<ForestVotes>& out) const {
  out.assign(f.size(), ForestVotes{});
  if (f.empty() || impl_->model.features() == 0) return;
  std::vector<int> v;
  impl_->model.votes(std::span<const float>(f.front().data(), f.size() * kTerrainFeatureCount),
                     kTerrainClassCount - 1, v);
  for (size_t i = 0; i < f.size(); ++i)
    std::copy_n(v.begin() + static_cast<std::ptrdiff_t>(i * kTerrainClassCount), kTerrainClassCount,
                out[i].begin());
}

ForestVotes TerrainForest::votes(const TerrainFeatureVector& f) const {
  std::vector<ForestVotes> out;
  votes(std::span<const TerrainFeatureVector>(&f, 1), out);
  return out.front();
}

Status TerrainForest::save(const std::string& path) const {
  if (impl_->model.features() == 0) return Status::internal(path + ": no trained forest to save");
  return impl_->model.save(path, kMagic,
                           [](int c) { return std::string(terrainClassName(static_cast<TerrainClass>(c))); });
}

Expected<TerrainForest> TerrainForest::load(const std::string& path) {
  auto model = detail::RTreesModel::load(path, kMagic, kKind, classIdOf, featureNames());
  if (!model) return model.status();
  return fromModel(std::move(*model));
}

}  // namespace tread
