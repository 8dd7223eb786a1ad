#include "tread/terrain/TerrainClass.hpp"

#include <algorithm>

namespace tread {
namespace {

constexpr std::array<const char*, kTerrainClassCount> kNames{"street", "grass", "dirt", "other"};
// Every class id of SemanticKITTI (data/label_maps/semantickitti.yaml `names`).
constexpr std::array<uint32_t, 34> kSemanticKittiIds{0,  1,  10,  11,  13,  15,  16,  18,  20,  30, 31, 32,
                                                     40, 44, 48,  49,  50,  51,  52,  60,  70,  71, 72, 80,
                                                     81, 99, 252, 253, 254, 255, 256, 257, 258, 259};

}  // namespace

const char* terrainClassName(TerrainClass c) {
  return kNames[static_cast<size_t>(c)];
}

std::optional<TerrainClass> terrainClassFromName(const std::string& name) {
  for (size_t k = 0; k < kNames.size(); ++k)
    if (name == kNames[k]) return static_cast<TerrainClass>(k);
  return std::nullopt;
}

Expected<std::optional<TerrainClass>> semanticKittiTerrainClass(uint32_t label) {
  const uint32_t id = label & 0xFFFFu;
  if (std::find(kSemanticKittiIds.begin(), kSemanticKittiIds.end(), id) == kSemanticKittiIds.end())
    return Status::badInput("SemanticKITTI label " + std::to_string(id) + " is not a SemanticKITTI class");
  switch (id) {
    case 0:
    case 1:
      return std::optional<TerrainClass>{};
    case 40:
    case 44:
    case 48:
    case 60:
      return std::optional<TerrainClass>{TerrainClass::Street};
    case 72:
      return std::optional<TerrainClass>{TerrainClass::Grass};
    default:
      return std::optional<TerrainClass>{TerrainClass::Other};
  }
}

Expected<std::vector<std::optional<TerrainClass>>> semanticKittiTerrainClasses(
    std::span<const int32_t> labels, const std::string& file) {
  std::vector<std::optional<TerrainClass>> out(labels.size());
  for (size_t i = 0; i < labels.size(); ++i) {
    auto c = semanticKittiTerrainClass(static_cast<uint32_t>(labels[i]));
    if (!c) return Status::badInput(file + ": point " + std::to_string(i) + ": " + c.status().message());
    out[i] = *c;
  }
  return out;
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
