#pragma once
/// @file TerrainLabelMap.hpp
/// Which dataset label ids are which terrain class (street, grass, dirt, other) or none: the terrain-class
/// label map (data/label_maps/semantickitti_terrain.yaml; doc/terrain3d.md, "SemanticKITTI: labels, training,
/// commands"). The built-in map is SemanticKITTI's; a data set with other ids (or with dirt) ships its own
/// file.

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "tread/core/Status.hpp"
#include "tread/terrain/TerrainClass.hpp"

namespace tread {

class TerrainLabelMap {
 public:
  /// SemanticKITTI's: street = road 40, parking 44, sidewalk 48, lane-marking 60; grass = terrain 72; dirt
  /// none (sequence 00 holds none); other = every other SemanticKITTI class; none = unlabeled 0, outlier 1.
  /// Equal to the shipped data/label_maps/semantickitti_terrain.yaml (tested).
  static const TerrainLabelMap& semanticKitti();

  /// Reads a terrain-class label map: keys `dataset` (a name), `street`, `grass`, `dirt`, `other` and `none`,
  /// each a list of label ids in [0, 65535]; every id at most once, and at least one id with a class.
  /// @return BadInput naming the file (and line and key) for an unknown key, a bad or repeated id; NotFound.
  [[nodiscard]] static Expected<TerrainLabelMap> load(const std::string& path);

  /// The class of a label (its lower 16 bits are the id): std::nullopt for an id listed under `none`.
  /// @return BadInput naming the id when the map does not list it.
  Expected<std::optional<TerrainClass>> classOf(uint32_t label) const;
  /// The classes of a frame's labels. @param file the label file (for the message).
  /// @return BadInput naming the file, the point and the id for an id the map does not list.
  Expected<std::vector<std::optional<TerrainClass>>> classesOf(std::span<const int32_t> labels,
                                                               const std::string& file) const;

  const std::string& dataset() const { return dataset_; }
  /// The ids of a class (TerrainClass order; index kTerrainClassCount: none), sorted.
  std::vector<uint32_t> idsOf(std::optional<TerrainClass> c) const;
  /// Where the map came from: its file, or "built-in SemanticKITTI" (for messages).
  const std::string& source() const { return source_; }

 private:
  std::string dataset_;
  std::string source_;
  std::map<uint32_t, std::optional<TerrainClass>> classes_;
};

}  // namespace tread
