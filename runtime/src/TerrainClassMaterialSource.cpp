#include "tread/runtime/TerrainClassMaterialSource.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "tread/terrain/TerrainClass.hpp"

namespace tread {
namespace {

std::vector<std::string> terrainClassNames() {
  std::vector<std::string> n;
  for (int c = 0; c < kTerrainClassCount; ++c) n.emplace_back(terrainClassName(static_cast<TerrainClass>(c)));
  return n;
}

/// One map snapshot, answering without locks for as long as a scan holds it.
class TerrainClassMapView final : public MaterialSource {
 public:
  TerrainClassMapView(std::shared_ptr<const TerrainClassMap> map, std::shared_ptr<const std::vector<std::string>> names)
      : map_(std::move(map)), names_(std::move(names)) {}
  MaterialEstimate materialAt(double x, double y) const override {
    return TerrainClassMaterialSource::estimateIn(map_.get(), x, y);
  }
  const std::vector<std::string>& names() const override { return *names_; }

 private:
  std::shared_ptr<const TerrainClassMap> map_;
  std::shared_ptr<const std::vector<std::string>> names_;
};

}  // namespace

TerrainClassMaterialSource::TerrainClassMaterialSource(MapProvider provider, std::vector<std::string> names)
    : provider_(std::move(provider)) {
  if (!provider_) throw std::invalid_argument("TerrainClassMaterialSource: no map provider");
  if (names.empty()) names = terrainClassNames();
  if (names.size() != static_cast<size_t>(kTerrainClassCount))
    throw std::invalid_argument("TerrainClassMaterialSource: one name per terrain class expected");
  names_ = std::make_shared<const std::vector<std::string>>(std::move(names));
}

MaterialEstimate TerrainClassMaterialSource::estimateIn(const TerrainClassMap* map, double x, double y) {
  if (!map || !std::isfinite(x) || !std::isfinite(y)) return {-1, 0.0f};
  const ClassCell* cell = map->cellAt(x, y);
  if (!cell) return {-1, 0.0f};
  const std::optional<TerrainClass> best = TerrainClassMap::best(*cell);
  if (!best) return {-1, 0.0f};
  const auto c = static_cast<int>(*best);
  return {c, cell->p[static_cast<size_t>(c)]};
}

const std::vector<std::string>& TerrainClassMaterialSource::names() const {
  return *names_;
}

MaterialEstimate TerrainClassMaterialSource::materialAt(double x, double y) const {
  const std::shared_ptr<const TerrainClassMap> map = provider_();
  return estimateIn(map.get(), x, y);
}

std::shared_ptr<const MaterialSource> TerrainClassMaterialSource::scanView() const {
  return std::make_shared<const TerrainClassMapView>(provider_(), names_);
}

}  // namespace tread
