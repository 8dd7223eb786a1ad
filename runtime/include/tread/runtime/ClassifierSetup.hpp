#pragma once
/// @file ClassifierSetup.hpp
/// A Classifier made from the files a run names: robot, sensor, calibration, the feature, pipeline and
/// runtime configuration, and either the SVDD boundary store with a terrain or material map, or the
/// baseline's configuration. Loaded and checked the way `tread classify --bag` loads them, so that the ROS 2
/// node (which calls this with its parameters) classifies exactly as the command does.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <optional>

#include "tread/core/RobotModel.hpp"
#include "tread/core/SensorModel.hpp"
#include "tread/core/Status.hpp"
#include "tread/features/FeatureConfig.hpp"
#include "tread/io/CalibrationFile.hpp"
#include "tread/runtime/Classifier.hpp"
#include "tread/runtime/MaterialSource.hpp"
#include "tread/runtime/TerrainCloudInput.hpp"
#include "tread/runtime/SvddBeamClassifier.hpp"

namespace tread {

/// The files of a run ("" = not given) and the method.
struct ClassifierFiles {
  std::string method = "svdd";  ///< "svdd" (stored boundaries) or "baseline" (the conventional cascade)
  std::string robot;            ///< robot description YAML (required)
  std::string sensor;           ///< sensor description YAML ("": the one sensor the robot lists)
  std::string calib;            ///< CALIB.yaml of `tread calibrate`
  std::string features_config;  ///< features.yaml
  std::string pipeline_config;  ///< pipeline.yaml (IMU, stamp, de-skew policies)
  std::string runtime_config;   ///< runtime.yaml (levels, grid, drops)
  std::string baseline_config;  ///< baseline.yaml (baseline only)
  std::string store;            ///< boundary store folder (svdd only)
  std::string terrain;          ///< one material for the whole run (svdd: this or material_map)
  std::string material_map;     ///< material map YAML (svdd: this, terrain or terrain_forest)
  /// svdd on a mixed-sensor robot: the terrain forest of `tread terrain3d train`; the 3D lidar's terrain-class
  /// map then gives the material under each hit point (TerrainClassMaterialSource, materials named by the
  /// robot's terrain_materials)
  std::string terrain_forest;
  /// With terrain_forest: the safe / risky / obstacle forest of `tread terrain3d train --levels-out` (no camera
  /// channel); the clouds' risky points enter the grid as risky looks (TerrainCloudInput)
  std::string level_forest;
  /// terrain.yaml: the 3D obstacle detector's organizer, measures and grid and the class map's parameters
  /// (default: terrain/config/terrain.yaml's values with the rings read from the clouds' `ring` field)
  std::string terrain_config;
  /// The robot's sensors entry (by name) of the 3D lidar: its mount places the clouds. Alone: the 3D obstacle
  /// detector's cells enter the grid (either method); with terrain_forest the clouds build the class map too
  std::string cloud_sensor;
  std::string model = "auto";   ///< svdd: "auto", "moving" or "single_scan"
};

/// A ready classifier and what was loaded for it.
struct ClassifierSetup {
  std::unique_ptr<Classifier> classifier;  ///< calibrated when a calibration was given
  RobotModel robot;
  SensorModel sensor;
  std::string fallback_terrain;  ///< svdd: the boundary used for terrain without its own ("")
  std::vector<std::string> terrains_without_boundary;  ///< svdd: the materials that use the fallback
  /// svdd: the run's material source (for ClassifierSession::enableHealth); null for the baseline
  std::shared_ptr<const MaterialSource> material_source;
  /// With cloud_sensor: where the session sends the 3D clouds (ClassifierSession::setTerrainInput); with
  /// terrain_forest it keeps the map's worker and the forest alive.
  std::shared_ptr<TerrainCloudInput> terrain_input;
};

/// The SVDD beam classifier of a run: the store's boundaries for the run's materials, checked against the
/// run's beam table, feature configuration and calibration (a boundary of another calibration warns).
struct SvddRunClassifier {
  std::unique_ptr<SvddBeamClassifier> classifier;
  std::shared_ptr<const MaterialSource> source;        ///< `terrain` or `material_map`
  std::string fallback_terrain;                        ///< the boundary used for terrain without its own
  std::vector<std::string> terrains_without_boundary;  ///< the materials that use the fallback
};

/// The boundaries of `store` for `robot_name` and the sensor, for the materials of `source`. `tread classify`
/// and makeClassifier() both build their SVDD classifier here.
/// @return what BoundaryStore::open and loadRunBoundaries return.
[[nodiscard]] Expected<SvddRunClassifier> makeSvddRunClassifier(
    const std::string& store, std::shared_ptr<const MaterialSource> source, SvddModelChoice model,
    const std::string& robot_name, const SensorModel& sensor, const FeatureConfig& features,
    const std::optional<SensorCalibration>& calibration, const LevelParams& levels,
    const std::function<void(const std::string&)>& warn);
/// A run's material source, in the runtime issue's order of choice: the terrain-class map behind
/// `terrain_input` when there is one (its materials named by the robot's `terrain_materials`), else one
/// terrain or a material map (loadMaterialSource).
/// @return BadInput naming `robot_file` for a `terrain_materials` name that cannot name a boundary.
[[nodiscard]] Expected<std::shared_ptr<const MaterialSource>> runMaterialSource(
    const std::string& terrain, const std::string& material_map,
    const std::shared_ptr<TerrainCloudInput>& terrain_input, const RobotModel& robot,
    const std::string& robot_file);

/// The mount of the robot's sensors entry `cloud_sensor` (the 3D lidar). @return BadInput naming `robot_file`
/// when there is no such entry or it has no mount.
[[nodiscard]] Expected<MountPose> cloudSensorMount(const std::string& robot_file, const RobotModel& robot,
                                                   const std::string& cloud_sensor);

/// The 3D input of a mixed-sensor robot from its sensor entry `cloud_sensor`: the obstacle detector and, with a
/// forest file (validated on load), the terrain-class map's worker thread. @param forest_file "": the
/// detector alone. @param level_forest_file the safe / risky / obstacle forest ("": none; needs forest_file).
/// @return BadInput naming the file or the entry (no such sensors entry, or one without a mount; a level
/// forest without a terrain forest or with camera classes); the forest and terrain.yaml loaders' errors.
[[nodiscard]] Expected<std::shared_ptr<TerrainCloudInput>> makeTerrainCloudInput(
    const std::string& forest_file, const std::string& terrain_config, const std::string& robot_file,
    const RobotModel& robot, const std::string& cloud_sensor, const std::string& level_forest_file = "");

/// The grid's height test takes the robot's step limits (RobotModel::max_step_up / max_step_down).
void setRobotStepLimits(ClassifierParams& params, const RobotModel& robot);

/// Loads every file and builds the classifier. Warnings (a boundary trained with another calibration, a
/// material scored with the fallback boundary the first time it is met) go to `warn`, one line each.
/// @return BadInput naming the file and the problem (or the missing parameter: "robot", "store", "terrain or
///   material_map", the method), NotFound for a missing file; nothing is half-made.
[[nodiscard]] Expected<ClassifierSetup> makeClassifier(
    const ClassifierFiles& files, const std::function<void(const std::string&)>& warn = {});

}  // namespace tread
