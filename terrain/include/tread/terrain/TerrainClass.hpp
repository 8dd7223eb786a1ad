#pragma once
/// @file TerrainClass.hpp
/// The terrain classes of the terrain-class map (the terrain-adaptive obstacle detection paper, Sec. IV) and the
/// terrain-dependent obstacle thresholds (Table I). Label ids to classes: TerrainLabelMap.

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
