#pragma once
/// @file TerrainClass.hpp
/// The terrain classes of the terrain-class map (the terrain-adaptive obstacle detection paper, Sec. IV), the
/// SemanticKITTI label mapping (doc/terrain3d.md) and the terrain-dependent obstacle thresholds (Table I).

#include <array>
#include <cstdint>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "tread/core/RobotModel.hpp"
#include "tread/core/Status.hpp"

namespace tread {

/// The paper's four classes; the values index probability and vote arrays.
enum class TerrainClass : uint8_t { Street = 0, Grass = 1, Dirt = 2, Other = 3 };
inline constexpr int kTerrainClassCount = 4;
/// Written where a point or cell has no class (files, predictions).
inline constexpr uint8_t kNoTerrainClass = 255;

/// "street", "grass", "dirt", "other".
const char* terrainClassName(TerrainClass c);
/// The class of a name above, or std::nullopt.
std::optional<TerrainClass> terrainClassFromName(const std::string& name);

/// The terrain class of a SemanticKITTI label (the lower 16 bits are the class id): street = road (40),
/// parking (44), sidewalk (48), lane-marking (60); grass = terrain (72); other = every other SemanticKITTI
/// class; unlabeled (0) and outlier (1) have none. KITTI sequence 00 holds no dirt.
/// @return std::nullopt for 0 and 1 (no class); BadInput naming the id for an id that is not a SemanticKITTI
///   class (the 34 ids of data/label_maps/semantickitti.yaml).
Expected<std::optional<TerrainClass>> semanticKittiTerrainClass(uint32_t label);

/// The terrain classes of a frame's SemanticKITTI labels. @param file the label file (for the message).
/// @return BadInput naming the file and the id for an id that is not a SemanticKITTI class.
Expected<std::vector<std::optional<TerrainClass>>> semanticKittiTerrainClasses(
    std::span<const int32_t> labels, const std::string& file);

/// maxStepHeight and maxIncline of one terrain class.
struct ObstacleThreshold {
  double max_step_height = 0.05;                         ///< [m]
  double max_incline = 20.5 * std::numbers::pi / 180.0;  ///< [rad]
};

/// The thresholds per terrain class, indexed by TerrainClass, and for cells without a class. Defaults: the
/// paper's Table I (street 0.05 m, grass 0.50 m, dirt 0.25 m, other 0.05 m, all 20.5 deg); a cell the
/// terrain map has not classified takes the street values (the basic detector's).
struct TerrainThresholds {
  std::array<ObstacleThreshold, kTerrainClassCount> by_class{
      ObstacleThreshold{0.05}, ObstacleThreshold{0.50}, ObstacleThreshold{0.25}, ObstacleThreshold{0.05}};
  ObstacleThreshold unknown{0.05};

  const ObstacleThreshold& of(std::optional<TerrainClass> c) const {
    return c ? by_class[static_cast<size_t>(*c)] : unknown;
  }
};

/// A robot's thresholds: Table I, with the classes its YAML lists (`terrain_thresholds`) replaced.
TerrainThresholds terrainThresholdsOf(const RobotModel& robot);

/// The boundary terrain name of each class (indexed by TerrainClass): the robot YAML's `terrain_materials`,
/// the class name where it lists none.
std::vector<std::string> terrainMaterialNamesOf(const RobotModel& robot);

}  // namespace tread
