#pragma once
/// @file MaterialMap.hpp
/// Terrain materials as polygons in the odometry frame (`tread collect --material-map`, doc/collect.md): one
/// drive over several surfaces gives samples of each, labelled by where they lie.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tread/core/Status.hpp"
#include "tread/runtime/MaterialSource.hpp"

namespace tread {

/// One polygon of a material.
struct MaterialRegion {
  int material = 0;                      ///< index into MaterialMap::names()
  std::vector<Eigen::Vector2d> polygon;  ///< odometry frame [m], either orientation
};

/// Polygons of materials; later polygons win where they overlap. A MaterialSource with certainty 1.
class MaterialMap final : public MaterialSource {
 public:
  /// Loads `{default: NAME (optional), materials: [{name, frame: odom, polygon: [[x, y], ...]}, ...]}`.
  /// @return BadInput naming the file, line and key: unknown keys, a frame other than odom, a polygon of
  /// fewer
  ///   than three points, more than 256 materials; NotFound when the file is missing.
  [[nodiscard]] static Expected<MaterialMap> load(const std::string& path);

  /// Adds a polygon (later ones win). @return the material's index (names are merged).
  int add(const std::string& name, std::vector<Eigen::Vector2d> polygon);
  /// Sets the material of points outside every polygon (none by default: such samples are dropped).
  void setDefault(const std::string& name);

  /// Material at an odometry-frame point: the last polygon containing it, the default outside all polygons,
  /// else -1; probability 1.
  MaterialEstimate materialAt(double x, double y) const override;
  /// Distinct material names, in order of first appearance (the default's included).
  const std::vector<std::string>& names() const override { return names_; }
  const std::vector<MaterialRegion>& regions() const { return regions_; }
  std::optional<int> defaultMaterial() const { return default_; }
  /// Outside every polygon of a map without default is unknown terrain.
  bool pointsWithoutMaterialAreUnknownTerrain() const override { return !default_.has_value(); }

 private:
  int indexOf(const std::string& name);

  std::vector<std::string> names_;
  std::vector<MaterialRegion> regions_;
  std::optional<int> default_;
};

/// The run's material source from the command line: `terrain` (one material) or the map file at
/// `material_map_path` (exactly one of the two is non-empty).
/// @return MaterialMap::load's errors for the map; BadInput when both or neither are given.
[[nodiscard]] Expected<std::shared_ptr<const MaterialSource>> loadMaterialSource(
    const std::string& terrain, const std::string& material_map_path);

}  // namespace tread
