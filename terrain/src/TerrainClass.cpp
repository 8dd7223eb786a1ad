#include "tread/terrain/TerrainClass.hpp"

#include <algorithm>

namespace tread {
namespace {

constexpr std::array<const char*, kTerrainClassCount> kNames{"street", "grass", "dirt", "other"};

}  // namespace

const char* terrainClassName(TerrainClass c) {
  return kNames[static_cast<size_t>(c)];
}

std::optional<TerrainClass> terrainClassFromName(const std::string& name) {
  for (size_t k = 0; k < kNames.size(); ++k)
    if (name == kNames[k]) return static_cast<TerrainClass>(k);
  return std::nullopt;
}

TerrainThresholds terrainThresholdsOf(const RobotModel& robot) {
  TerrainThresholds t;
  for (const auto& [name, lim] : robot.terrain_thresholds)
    if (const auto c = terrainClassFromName(name))
      t.by_class[static_cast<size_t>(*c)] = ObstacleThreshold{lim.max_step_height, lim.max_incline};
  return t;
}

std::vector<std::string> terrainMaterialNamesOf(const RobotModel& robot) {
  std::vector<std::string> names;
  for (int c = 0; c < kTerrainClassCount; ++c) {
    const std::string cls = terrainClassName(static_cast<TerrainClass>(c));
    const auto it = robot.terrain_materials.find(cls);
    names.push_back(it == robot.terrain_materials.end() ? cls : it->second);
  }
  return names;
}

}  // namespace tread
