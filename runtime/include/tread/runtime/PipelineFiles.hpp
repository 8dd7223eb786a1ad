#pragma once
/// @file PipelineFiles.hpp
/// The files every per-scan path reads (the robot, its sensor, the calibration, the features and pipeline
/// configuration), loaded one way for the `tread` commands (apps/PipelineInputs) and for the runtime's
/// makeClassifier (ClassifierSetup.hpp), and so for the ROS 2 node.

#include <optional>
#include <string>

#include "tread/core/RobotModel.hpp"
#include "tread/core/SensorCalibration.hpp"
#include "tread/core/SensorModel.hpp"
#include "tread/core/Status.hpp"
#include "tread/features/FeatureConfig.hpp"
#include "tread/runtime/ScanPipelineConfig.hpp"

namespace tread {

/// The paths, "" where not given.
struct PipelineFiles {
  std::string robot;   ///< robot description YAML
  std::string sensor;  ///< sensor description YAML; "" = the one sensor the robot lists, at its mount
  std::string calib;   ///< CALIB.yaml of `tread calibrate`
  std::string
      features_config;  ///< features.yaml; "" = the one the robot's sensor entry names (with no sensor)
  std::string pipeline_config;  ///< pipeline.yaml
};

/// What they hold.
struct LoadedPipelineFiles {
  std::optional<RobotModel> robot;  ///< empty when no robot file was given
  SensorModel sensor;
  /// The file the sensor's mount comes from: the sensor description given, or the robot file's entry (its
  /// pose, else the sensor file it names). What a message about the mount names.
  std::string mount_file;
  std::optional<SensorCalibration> calibration;
  /// The pipeline configuration with the features file's values, `step.radius: wheel_radius` resolved by the
  /// robot's wheel radius.
  ScanPipelineConfig config;
  /// The features.yaml loaded: features_config, else the one the robot's sensor entry names, else ""
  /// (defaults).
  std::string features_file;
  /// The feature parameters as the file says them, before the robot resolved them: what `features fit-gp`
  /// writes back.
  FeatureConfig features_as_written;
};

/// Loads the files: the sensor from `sensor`, else from the robot's one sensor; a calibration that matches
/// the sensor; the features file (the robot's for its sensor by default), resolved by the robot; then the
/// pipeline file over that configuration.
/// @return BadInput naming the file and the problem; BadInput when neither robot nor sensor is given.
[[nodiscard]] Expected<LoadedPipelineFiles> loadPipelineFiles(const PipelineFiles& files);

}  // namespace tread
