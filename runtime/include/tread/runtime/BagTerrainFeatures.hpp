#pragma once
/// @file BagTerrainFeatures.hpp
/// Training data for the terrain forest from a mixed-sensor robot's own bag (doc/terrain3d.md, "Training from
/// a bag"): the 3D clouds placed as the runtime places them (the bag's odometry and the 3D lidar's mount,
/// TerrainCloudInput::sensorPoseAt), registered into the terrain map's grid, and each point labelled with the
/// terrain class of the material a material map gives under it: the hand-labelled areas of the
/// terrain-adaptive paper, in the polygon format of `tread collect --material-map`.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tread/core/MountPose.hpp"
#include "tread/core/Status.hpp"
#include "tread/io/SensorLog.hpp"
#include "tread/runtime/MaterialSource.hpp"
#include "tread/terrain/TerrainClass.hpp"
#include "tread/terrain/TerrainFeatureGrid.hpp"

namespace tread {

/// The cell features of every terrain update of one bag, with per-class counts of their labelled points.
struct BagTerrainFeatures {
  std::vector<std::vector<CellFeature>> updates;
  int64_t clouds = 0;           ///< clouds on the topic
  int64_t placed = 0;           ///< with a pose and readable
  int64_t labelled_points = 0;  ///< points with a terrain class
  int64_t unlabelled_points = 0;  ///< placed points outside every polygon, or of a material with no class
};

/// Reads the bag's odometry and clouds in log order (its scans are not read) and runs them through a
/// TerrainMapper without a forest.
/// @param class_of_material the terrain class of each of `materials`' names (std::nullopt: its points are
///   not labelled). @return BadInput naming the bag (no such cloud topic, no odometry, an undecodable message),
///   or when no cloud could be placed.
Expected<BagTerrainFeatures> collectBagTerrainFeatures(const std::string& bag, const SensorLogTopics& topics,
                                                       const MountPose& mount, const ClassMapParams& params,
                                                       const MaterialSource& materials,
                                                       const std::vector<std::optional<TerrainClass>>& class_of_material);

/// The terrain class each material name stands for: the class whose boundary name it is (the robot's
/// `terrain_materials`, terrainMaterialNamesOf), std::nullopt for a name no class has.
/// @return BadInput naming `robot_file` when two classes share a name that the materials use (the label would
///   be ambiguous).
Expected<std::vector<std::optional<TerrainClass>>> terrainClassesOfMaterials(
    const std::vector<std::string>& material_names, const RobotModel& robot, const std::string& robot_file);

}  // namespace tread
