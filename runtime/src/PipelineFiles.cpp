#include "tread/runtime/PipelineFiles.hpp"

#include <utility>

#include "tread/features/FeatureConfigFile.hpp"
#include "tread/io/CalibrationFile.hpp"
#include "tread/io/DescriptionYaml.hpp"
#include "tread/runtime/ScanPipelineConfigFile.hpp"

namespace tread {

Expected<LoadedPipelineFiles> loadPipelineFiles(const PipelineFiles& files) {
  if (files.robot.empty() && files.sensor.empty())
    return Status::badInput("give a sensor description YAML or a robot description YAML");
  LoadedPipelineFiles out;
  if (!files.robot.empty()) {
    auto robot = loadRobotDescription(files.robot);
    if (!robot) return robot.status();
    out.robot = std::move(*robot);
  }
  auto sensor =
      files.sensor.empty() ? loadRobotSensor(files.robot, *out.robot) : loadSensorDescription(files.sensor);
  if (!sensor) return sensor.status();
  out.sensor = std::move(*sensor);
  out.mount_file = files.sensor.empty() ? robotSensorMountFile(files.robot, *out.robot) : files.sensor;
  if (!files.calib.empty()) {
    auto calib = loadCalibration(files.calib);
    if (!calib) return calib.status();
    if (Status s = checkCalibrationMatches(*calib, out.sensor, files.calib); !s) return s;
    out.calibration = std::move(*calib);
  }
  // The robot's features file for its sensor is the default (doc/descriptions.md); with a sensor file the
  // sensor is another one, whose features the robot does not name.
  out.features_file = !files.features_config.empty()        ? files.features_config
                      : (out.robot && files.sensor.empty()) ? robotFeaturesFile(files.robot, *out.robot)
                                                            : "";
  if (!out.features_file.empty()) {
    auto features = loadFeatureConfig(out.features_file);
    if (!features) return features.status();
    out.config.features = *features;
  }
  out.features_as_written = out.config.features;
  if (out.robot) applyRobotToFeatureConfig(out.config.features, out.robot->wheel_radius);
  if (!files.pipeline_config.empty()) {
    auto pipeline = loadScanPipelineConfig(files.pipeline_config, out.config);
    if (!pipeline) return pipeline.status();
    out.config = *pipeline;
  }
  return out;
}

}  // namespace tread
