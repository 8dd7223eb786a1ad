#include "tread/runtime/ClassifierSetup.hpp"

#include <algorithm>
#include <optional>
#include <stdexcept>

#include "tread/baseline/CascadeConfigFile.hpp"
#include "tread/features/FeatureConfigFile.hpp"
#include "tread/io/CalibrationFile.hpp"
#include "tread/runtime/BaselineBeamClassifier.hpp"
#include "tread/runtime/ClassifierConfigFile.hpp"
#include "tread/runtime/MaterialMap.hpp"
#include "tread/runtime/PipelineFiles.hpp"
#include "tread/runtime/RunBoundaries.hpp"
#include "tread/runtime/SvddBeamClassifier.hpp"
#include "tread/runtime/TerrainClassMaterialSource.hpp"
#include "tread/svdd/BoundaryStore.hpp"
#include "tread/terrain/TerrainConfigFile.hpp"
#include "tread/terrain/TerrainForest.hpp"

namespace tread {
namespace {

/// The SVDD classifier of the run's files, telling `warn` once per material that borrows a boundary.
Expected<std::unique_ptr<BeamClassifier>> svddClassifier(const ClassifierFiles& files,
                                                         const ScanPipelineConfig& config,
                                                         const std::optional<SensorCalibration>& calibration,
                                                         const LevelParams& levels,
                                                         const std::function<void(const std::string&)>& warn,
                                                         ClassifierSetup& setup) {
  auto choice = parseSvddModelChoice(files.model);
  if (!choice) return choice.status();
  auto source =
      runMaterialSource(files.terrain, files.material_map, setup.terrain_input, setup.robot, files.robot);
  if (!source) return source.status();
  auto run = makeSvddRunClassifier(files.store, *source, *choice, setup.robot.name, setup.sensor,
                                   config.features, calibration, levels, warn);
  if (!run) return run.status();
  setup.fallback_terrain = run->fallback_terrain;
  setup.terrains_without_boundary = run->terrains_without_boundary;
  setup.material_source = run->source;
  run->classifier->setNoticeCallback(
      [warn, names = run->source->names(), fallback = run->fallback_terrain](int material) {
        if (!warn) return;
        const std::string what = material < 0 ? "hit points without a material"
                                              : "terrain '" + names[static_cast<size_t>(material)] + "'";
        warn(what + " has no boundary of its own: scored with the tightest stored boundary ('" + fallback +
             "') and labelled at least risky");
      });
  return std::unique_ptr<BeamClassifier>(std::move(run->classifier));
}

}  // namespace

Expected<std::shared_ptr<const MaterialSource>> runMaterialSource(
    const std::string& terrain, const std::string& material_map,
    const std::shared_ptr<TerrainCloudInput>& terrain_input, const RobotModel& robot,
    const std::string& robot_file) {
  if (!terrain_input || !terrain_input->mapper()) return loadMaterialSource(terrain, material_map);
  std::vector<std::string> names = terrainMaterialNamesOf(robot);
  for (const auto& [cls, name] : robot.terrain_materials)
    if (Status s = checkBoundaryKeyPart(name, "terrain"); !s)
      return Status::badInput(robot_file + ": terrain_materials." + cls + ": " + s.message());
  return std::shared_ptr<const MaterialSource>(std::make_shared<TerrainClassMaterialSource>(
      [mapper = terrain_input->mapper()] { return mapper->map(); }, std::move(names)));
}

Expected<SvddRunClassifier> makeSvddRunClassifier(const std::string& store,
                                                  std::shared_ptr<const MaterialSource> source,
                                                  SvddModelChoice model, const std::string& robot_name,
                                                  const SensorModel& sensor, const FeatureConfig& features,
                                                  const std::optional<SensorCalibration>& calibration,
                                                  const LevelParams& levels,
                                                  const std::function<void(const std::string&)>& warn) {
  if (!source) return Status::badInput("no material source");
  auto opened = BoundaryStore::open(store, false);
  if (!opened) return opened.status();
  BoundaryExpectations expect;
  expect.beam_count = sensor.beamCount();
  expect.angle_min = sensor.angleMin();
  expect.angle_increment = sensor.angleIncrement();
  expect.feature_config_hash = featureConfigHash(features);
  expect.calibration_hash = calibration ? calibrationHash(*calibration) : "";
  expect.warn = [warn](const std::string& w) {
    if (warn) warn(w);
  };
  auto run = loadRunBoundaries(*opened, robot_name, sensor.id(), source->names(), expect,
                               source->pointsWithoutMaterialAreUnknownTerrain());
  if (!run) return run.status();
  SvddRunClassifier made;
  made.source = source;
  made.fallback_terrain = run->fallback_terrain;
  made.terrains_without_boundary = run->missing;
  made.classifier = std::make_unique<SvddBeamClassifier>(std::move(run->set), source, model, levels);
  return made;
}

namespace {

/// The forest and the worker that reads it, destroyed in that order's reverse (the worker first).
struct TerrainMapping {
  TerrainMapping(TerrainForest f, const ClassMapParams& params)
      : forest(std::move(f)), thread(params, forest) {}
  TerrainForest forest;
  TerrainMapperThread thread;
};

}  // namespace

Expected<MountPose> cloudSensorMount(const std::string& robot_file, const RobotModel& robot,
                                     const std::string& cloud_sensor) {
  const auto entry = std::find_if(robot.sensors.begin(), robot.sensors.end(),
                                  [&](const SensorMount& m) { return m.name == cloud_sensor; });
  if (entry == robot.sensors.end())
    return Status::badInput(robot_file + ": no sensors entry named '" + cloud_sensor +
                            "' (cloud_sensor: the 3D lidar whose mount places the clouds)");
  if (!entry->has_pose)
    return Status::badInput(robot_file + ": sensors entry '" + cloud_sensor +
                            "' has no mount: the 3D clouds cannot be placed on the robot");
  return entry->pose;
}

Expected<std::shared_ptr<TerrainCloudInput>> makeTerrainCloudInput(
    const std::string& forest_file, const std::string& terrain_config, const std::string& robot_file,
    const RobotModel& robot, const std::string& cloud_sensor, const std::string& level_forest_file) {
  auto mount = cloudSensorMount(robot_file, robot, cloud_sensor);
  if (!mount) return mount.status();
  std::shared_ptr<const TraversabilityForest> levels;
  if (!level_forest_file.empty()) {
    // The level forest reads the terrain-class map's probabilities, as it was trained.
    if (forest_file.empty())
      return Status::badInput(level_forest_file +
                              ": a level forest needs the terrain forest (its inputs hold "
                              "the terrain-class probabilities)");
    auto loaded = TraversabilityForest::load(level_forest_file);
    if (!loaded) return loaded.status();
    if (loaded->semanticClasses() != 0)
      return Status::badInput(level_forest_file + ": the level forest takes " +
                              std::to_string(loaded->semanticClasses()) +
                              " camera class probabilities per point; the runtime has no camera channel");
    levels = std::make_shared<const TraversabilityForest>(std::move(*loaded));
  }
  TerrainParams params;
  // Without a terrain.yaml: a robot's lidar driver publishes each point's ring (the Velodyne and Ouster
  // drivers do), so the organizer takes it from the field; the built-in firing-order recovery is KITTI's.
  params.organizer.ring_source = RingSource::Field;
  if (!terrain_config.empty()) {
    auto loaded = loadTerrainConfig(terrain_config);
    if (!loaded) return loaded.status();
    params = *loaded;
  }
  // On a robot the mount knows the lidar's height over the floor (the base frame's origin is on the floor);
  // the ground planes' seed floor scales with it.
  if (const double height = mount->translation().z(); height > 0.0) params.ground.sensor_height = height;
  std::shared_ptr<TerrainMapperThread> worker;
  if (!forest_file.empty()) {
    auto forest = TerrainForest::load(forest_file);
    if (!forest) return forest.status();
    std::shared_ptr<TerrainMapping> mapping;
    try {
      mapping = std::make_shared<TerrainMapping>(std::move(*forest), params.class_map);
    } catch (const std::invalid_argument& e) {
      return Status::badInput((terrain_config.empty() ? std::string("terrain parameters") : terrain_config) +
                              ": " + e.what());
    }
    // The input owns the whole mapping through an aliasing pointer to its worker.
    worker = std::shared_ptr<TerrainMapperThread>(mapping, &mapping->thread);
  }
  try {
    return std::make_shared<TerrainCloudInput>(std::move(worker), *mount, &params, terrainThresholdsOf(robot),
                                               std::move(levels));
  } catch (const std::invalid_argument& e) {
    return Status::badInput((terrain_config.empty() ? std::string("terrain parameters") : terrain_config) +
                            ": " + e.what());
  }
}

void setRobotStepLimits(ClassifierParams& params, const RobotModel& robot) {
  params.grid.max_step_up = robot.max_step_up;
  params.grid.max_step_down = robot.max_step_down;
}

Expected<ClassifierSetup> makeClassifier(const ClassifierFiles& files,
                                         const std::function<void(const std::string&)>& warn) {
  const bool svdd = files.method == "svdd";
  if (!svdd && files.method != "baseline")
    return Status::badInput("method: unknown method '" + files.method + "' (known: svdd, baseline)");
  if (files.robot.empty()) return Status::badInput("robot: a robot description YAML is required");
  const int material_choices =
      !files.terrain.empty() + !files.material_map.empty() + !files.terrain_forest.empty();
  if (svdd && (files.store.empty() || material_choices != 1))
    return Status::badInput("method svdd: needs a store and one of terrain, material_map or terrain_forest");
  if (!files.level_forest.empty() && files.terrain_forest.empty())
    return Status::badInput("level_forest needs terrain_forest (the level forest reads the terrain classes)");
  if (!files.terrain_forest.empty() && files.cloud_sensor.empty())
    return Status::badInput(
        "terrain_forest needs cloud_sensor (the 3D lidar's entry, whose mount places the clouds)");
  if (!svdd && !files.terrain_forest.empty())
    return Status::badInput(
        "terrain_forest: applies to method svdd only (it picks the boundary per material)");
  if (!files.terrain_config.empty() && files.cloud_sensor.empty())
    return Status::badInput("terrain_config: applies with cloud_sensor only");
  if (!svdd && !files.store.empty()) return Status::badInput("store: applies to method svdd only");
  ClassifierSetup setup;
  // As every command loads them (runtime/PipelineFiles.hpp): the robot is required here, so it is loaded.
  auto pipeline_files = loadPipelineFiles(
      {files.robot, files.sensor, files.calib, files.features_config, files.pipeline_config});
  if (!pipeline_files) return pipeline_files.status();
  setup.robot = std::move(*pipeline_files->robot);
  setup.sensor = std::move(pipeline_files->sensor);
  const std::optional<SensorCalibration>& calibration = pipeline_files->calibration;
  const ScanPipelineConfig& config = pipeline_files->config;
  ClassifierParams params;
  if (!files.runtime_config.empty()) {
    auto runtime = loadClassifierConfig(files.runtime_config);
    if (!runtime) return runtime.status();
    params = *runtime;
  }
  setRobotStepLimits(params, setup.robot);
  if (!files.cloud_sensor.empty()) {
    auto input = makeTerrainCloudInput(files.terrain_forest, files.terrain_config, files.robot, setup.robot,
                                       files.cloud_sensor, files.level_forest);
    if (!input) return input.status();
    setup.terrain_input = std::move(*input);
  }
  std::unique_ptr<BeamClassifier> beams;
  if (svdd) {
    auto made = svddClassifier(files, config, calibration, params.levels, warn, setup);
    if (!made) return made.status();
    beams = std::move(*made);
  } else {
    CascadeParams cascade;
    if (!files.baseline_config.empty()) {
      auto loaded = loadCascadeConfig(files.baseline_config);
      if (!loaded) return loaded.status();
      cascade = *loaded;
    }
    beams = std::make_unique<BaselineBeamClassifier>(setup.robot, cascade, setup.sensor.rangeNoiseSigma());
  }
  // The Classifier sets compute_features from the beam classifier's needs (the baseline reads heights only).
  try {
    setup.classifier = std::make_unique<Classifier>(setup.sensor, config, std::move(beams), params);
  } catch (const std::invalid_argument& e) {
    // The configuration readers check their ranges; this is what they cannot see (combinations).
    return Status::badInput(
        (files.runtime_config.empty() ? std::string("configuration") : files.runtime_config) + ": " +
        e.what());
  }
  if (calibration)
    if (Status s = setup.classifier->setCalibration(calibration->mount, calibration->range_bias); !s)
      return s;
  return setup;
}

}  // namespace tread
