#pragma once
/// @file PipelineInputs.hpp
/// The inputs every per-scan command shares (--bag, --robot, --sensor, --calib, --config, --pipeline,
/// --scan-topic), loaded the same way everywhere: the sensor comes from --sensor, else from the one sensor
/// the robot lists; the calibration must match the sensor.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "tread/core/RobotModel.hpp"
#include "tread/core/SensorCalibration.hpp"
#include "tread/core/SensorModel.hpp"
#include "tread/core/Status.hpp"
#include "tread/eval/DatasetScanLines.hpp"
#include "tread/io/OutputPath.hpp"
#include "tread/io/SensorLog.hpp"
#include "tread/runtime/PipelineFiles.hpp"
#include "tread/runtime/ScanPipeline.hpp"

namespace tread {
class DatasetReplay;
class BagReplay;
class JsonWriter;
}  // namespace tread

namespace tread::app {

/// Which of the shared options a command offers.
struct InputOptions {
  bool bag = true;              ///< --bag (the caller may make it required)
  bool features_config = true;  ///< --config features.yaml
  bool calibration = true;      ///< --calib CALIB.yaml
  bool robot_required = false;  ///< --robot must be given (shown as REQUIRED in --help)
  /// The options that may stand in for --bag ("--casia"), said in --bag's help; empty when none.
  std::string bag_alternatives;
};

/// The shared options as given on the command line.
struct PipelineInputs {
  std::string bag, robot, sensor, calib, features_config, pipeline_config;
  std::string scan_topic = "/scan";

  /// Declares the options on a command. @return the --bag option (so the caller can make it required).
  CLI::Option* addOptions(CLI::App& sub, const InputOptions& which = {});
  SensorLogTopics topics() const;
  /// Adds the given options to the command's input/output check (io/OutputPath.hpp).
  /// @param features_option the option features_config comes from ("--config"; classify:
  ///   "--features-config"), "" to leave it out (fit-gp, which may rewrite it).
  void addTo(PathCheck& check, const std::string& features_option = "--config") const;
};

/// The loaded inputs (runtime/PipelineFiles.hpp: the same loader as makeClassifier's).
using LoadedInputs = LoadedPipelineFiles;

/// Loads robot, sensor, calibration, feature and pipeline configuration.
/// @param command the command's name, for messages. @param robot_required whether --robot must be given.
/// @return BadInput naming the file and the problem, or naming the options when neither --sensor nor --robot
///   is given.
Expected<LoadedInputs> loadInputs(const PipelineInputs& in, const std::string& command, bool robot_required);

/// Warns on stderr when the mount in use (read from `mount_file`) is all zero: the placeholder of `tread
/// sensor init`, which puts a tilted lidar on the floor looking level. loadInputs calls it when no
/// calibration replaces the mount.
void warnIfPlaceholderMount(const SensorModel& sensor, const std::string& mount_file);

/// Adds the files the robot YAML implied (its sensor files, and its features file when --config did not
/// name one) to the input/output check, and runs the check again: an output must not overwrite them either.
[[nodiscard]] Status checkRobotFiles(PathCheck& check, const PipelineInputs& in, const LoadedInputs& loaded);

/// A pipeline on the loaded sensor with the calibration applied and problems printed as warnings on stderr.
std::unique_ptr<ScanPipeline> makePipeline(const LoadedInputs& inputs);

/// Prints one "warning:" line on stderr when frames of a dataset replay put no point on any scan line, and
/// one when points had a ring field that is no ring (both counted by the replay, neither fatal).
void warnDatasetFaults(const DatasetReplay& replay);

/// What warnDatasetFaults reports, kept for a command's --json summary.
struct DatasetFaultCounts {
  int64_t frames_without_points = 0;
  DatasetFrameFaults points;
};
DatasetFaultCounts datasetFaultCounts(const DatasetReplay& replay);
/// The counts as a "dataset_faults" object (every field, zeros included).
void writeDatasetFaults(JsonWriter& json, const DatasetFaultCounts& counts);

/// Opens a bag's replay as every command reads a bag: problems as "warning:" lines (printProblem, the first
/// rejected scan among them), and one warning when the bag has a topic of a servo that moves the lidar
/// (SensorLogReader::servoTopics), since every scan is projected at the description's fixed mount.
/// @return BagReplay::open's errors.
Expected<std::unique_ptr<BagReplay>> openBagReplay(const std::string& bag, const SensorLogTopics& topics);

/// Prints a pipeline problem as one "warning:" line on stderr.
void printProblem(const PipelineProblem& problem);

/// The counts of pipelineFaultsText() as a "faults" object (every field, zeros included; `imu_messages` is
/// the denominator of the IMU counts, not a fault).
void writePipelineFaults(JsonWriter& json, const PipelineStats& stats);

}  // namespace tread::app
