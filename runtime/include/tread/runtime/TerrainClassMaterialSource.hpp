#pragma once
/// @file TerrainClassMaterialSource.hpp
/// The material source of a mixed-sensor robot (runtime issue, "Material at a hit point", choice 3): the 3D
/// lidar's terrain-class map (terrain/TerrainClassMap, updated on TerrainMapperThread's worker) tells the
/// material under each 2D hit point, as the terrain-adaptive paper uses its class map to pick what to apply.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tread/runtime/MaterialSource.hpp"
#include "tread/terrain/TerrainClassMap.hpp"

namespace tread {

/// Materials are the terrain classes (material index = TerrainClass), named by the robot YAML's
/// `terrain_materials` (terrainMaterialNamesOf), by default the class names ("street", "grass", "dirt",
/// "other": train the 2D boundary of each under that name, `tread train --terrain street`). The material at a
/// point is its cell's most likely
/// class, with the fused probability of that class, so a cell the map is unsure of makes its beams risky
/// (LevelParams::min_material_probability). A point outside the map's window, in a cell the map has not
/// classified yet, or without odometry (NaN) has no material (-1): the classifier scores it with the tightest
/// stored boundary and labels it at least risky, never with another class's boundary.
class TerrainClassMaterialSource final : public MaterialSource {
 public:
  /// The map as of its last finished update, nullptr before the first (TerrainMapperThread::map()).
  using MapProvider = std::function<std::shared_ptr<const TerrainClassMap>()>;

  /// @param names the boundary terrain name of each class (kTerrainClassCount of them); empty: the class
  ///   names. @throw std::invalid_argument for an empty provider or another number of names.
  explicit TerrainClassMaterialSource(MapProvider provider, std::vector<std::string> names = {});

  /// Reads the provider's current map (one lock in TerrainMapperThread): prefer scanView() per scan.
  MaterialEstimate materialAt(double x, double y) const override;
  const std::vector<std::string>& names() const override;
  /// The map of the last finished update, fixed for the scan (the worker never changes a snapshot).
  std::shared_ptr<const MaterialSource> scanView() const override;

  /// The estimate in one map: the cell's best class and its probability, -1 where it has none.
  static MaterialEstimate estimateIn(const TerrainClassMap* map, double x, double y);

 private:
  MapProvider provider_;
  std::shared_ptr<const std::vector<std::string>> names_;  ///< shared with the views, which may outlive this
};

}  // namespace tread
