#pragma once
/// @file BoundaryInputs.hpp
/// The options that name a boundary the way every other command names a robot and sensor: --robot ROBOT.yaml
/// [--sensor S.yaml] and a terrain. The store keys are the robot YAML's `name`, the sensor description's `id`
/// and the terrain name (doc/svdd.md).

#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "tread/core/SensorModel.hpp"
#include "tread/core/Status.hpp"
#include "tread/io/JsonWriter.hpp"
#include "tread/io/OutputPath.hpp"
#include "tread/io/SamplesFile.hpp"
#include "tread/svdd/BoundaryManifest.hpp"
#include "tread/svdd/BoundaryStore.hpp"

namespace tread::app {

/// --robot and --sensor as given.
struct RobotSensorOptions {
  std::string robot, sensor;

  /// Declares --robot (required) and --sensor.
  void addOptions(CLI::App& sub);
};

/// The robot's name and the sensor's model, loaded from the options.
struct RobotSensor {
  std::string robot_name;
  SensorModel sensor;
  /// The training.yaml the robot names for its sensor (robotTrainingFile), "" for none.
  std::string training_file;
  /// Every file the robot YAML names (robotNamedFiles: what it is, its path): inputs as much as --robot.
  std::vector<std::pair<std::string, std::string>> named_files;
};

/// Adds the robot's named files to `check` as implied inputs and runs it: for a command whose outputs were
/// checked before the robot was read. @return the check's status.
[[nodiscard]] Status checkRobotNamedFiles(PathCheck& check, const RobotSensorOptions& options,
                                          const RobotSensor& rs);

/// Loads the robot YAML and the sensor (--sensor, else the robot's one sensor). @return BadInput naming the
/// file.
Expected<RobotSensor> loadRobotSensorOptions(const RobotSensorOptions& options);
/// The store key of a robot, sensor and terrain. @return BadInput when a part cannot name a folder.
Expected<BoundaryKey> boundaryKeyOf(const RobotSensor& rs, const std::string& terrain);
/// Samples are of the key's robot and of this sensor's beam table (train, plot-boundary).
/// @param files the samples file or files, for the message. @return BadInput naming them and both sides.
[[nodiscard]] Status checkSamplesMatch(const SamplesHeader& header, const BoundaryKey& key,
                                       const SensorModel& sensor, const std::string& files);

/// One model of a boundary as a JSON object (train --json, boundaries list/show --json): present, the
/// features, gamma, nu, R^2, support vectors, samples, the criterion; the absent reason when not trained;
/// with `with_cv` the whole CV table, each cell with its acceptance, volume, eligibility and whether it was
/// chosen.
void boundaryModelJson(JsonWriter& j, const BoundaryModelEntry& e, bool with_cv);

}  // namespace tread::app
