#include "tread/runtime/TerrainClassMaterialSource.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>

#include <gtest/gtest.h>

namespace tread {
namespace {

/// A 10 x 10 m class map with a street cell at (1.1, 0.1) (p = 0.95), a grass cell at (3.1, 0.1) (p = 0.6)
/// and every other cell never updated.
std::shared_ptr<const TerrainClassMap> twoCellMap() {
  ClassMapParams params;
  params.size = 50;
  auto map = std::make_shared<TerrainClassMap>(params);
  ClassCell street;
  street.p = {0.95f, 0.03f, 0.01f, 0.01f};
  street.views = 3;
  ClassCell grass;
  grass.p = {0.2f, 0.6f, 0.1f, 0.1f};
  grass.views = 1;
  EXPECT_TRUE(map->setCell({5, 0}, street));
  EXPECT_TRUE(map->setCell({15, 0}, grass));
  return map;
}

TEST(TerrainClassMaterialSource, TheMaterialIsTheCellsBestClassWithItsProbability) {
  const auto map = twoCellMap();
  const TerrainClassMaterialSource source([map] { return map; });
  ASSERT_EQ(source.names(), (std::vector<std::string>{"street", "grass", "dirt", "other"}));
  const MaterialEstimate street = source.materialAt(1.1, 0.1);
  EXPECT_EQ(street.material, 0);
  EXPECT_FLOAT_EQ(street.probability, 0.95f);
  const MaterialEstimate grass = source.materialAt(3.1, 0.1);
  EXPECT_EQ(grass.material, 1);
  EXPECT_FLOAT_EQ(grass.probability, 0.6f) << "an unsure cell passes its doubt on (the levels make it risky)";
  // Never classified, outside the window, without odometry: no material, never another class's.
  EXPECT_EQ(source.materialAt(2.1, 0.1).material, -1);
  EXPECT_EQ(source.materialAt(40.0, 0.0).material, -1);
  EXPECT_EQ(source.materialAt(std::nan(""), 0.0).material, -1);
  EXPECT_EQ(source.materialAt(1.1, std::nan("")).material, -1);
}

TEST(TerrainClassMaterialSource, BeforeTheFirstUpdateNothingHasAMaterial) {
  const TerrainClassMaterialSource source([] { return std::shared_ptr<const TerrainClassMap>(); });
  EXPECT_EQ(source.materialAt(1.1, 0.1).material, -1);
  const auto view = source.scanView();
  ASSERT_NE(view, nullptr);
  EXPECT_EQ(view->materialAt(1.1, 0.1).material, -1);
  EXPECT_THROW(TerrainClassMaterialSource(TerrainClassMaterialSource::MapProvider{}), std::invalid_argument);
}

TEST(TerrainClassMaterialSource, AScanViewKeepsTheMapItWasTakenFrom) {
  // The worker publishes a new snapshot while a scan is being classified: the scan keeps reading its own.
  std::shared_ptr<const TerrainClassMap> current = twoCellMap();
  const TerrainClassMaterialSource source([&current] { return current; });
  const auto view = source.scanView();
  ASSERT_NE(view, nullptr);
  EXPECT_EQ(view->names(), source.names());
  current = std::make_shared<TerrainClassMap>();  // a later update: nothing classified
  EXPECT_EQ(source.materialAt(1.1, 0.1).material, -1);
  EXPECT_EQ(view->materialAt(1.1, 0.1).material, 0);
  EXPECT_EQ(view->materialAt(3.1, 0.1).material, 1);
}

}  // namespace
}  // namespace tread
