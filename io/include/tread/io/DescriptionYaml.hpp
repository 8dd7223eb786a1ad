#pragma once
/// @file DescriptionYaml.hpp
/// Sensor and robot description files (doc/descriptions.md documents every key and its accepted range).

#include <string>
#include <utility>
#include <vector>

#include "tread/core/RobotModel.hpp"
#include "tread/core/SensorModel.hpp"
#include "tread/core/Status.hpp"

namespace tread {

/// Loads a sensor description: a preset plus overrides, the nominal mount and the optional self-body mask.
/// @return BadInput naming the file, line and key on any error (unknown key, wrong type or shape, value out
/// of
///   its documented range); NotFound if the file is absent.
Expected<SensorModel> loadSensorDescription(const std::string& path);
/// Loads a robot description (footprint a simple polygon, limits in their documented ranges).
/// @return BadInput naming the file, line and key on any error; NotFound if the file is absent.
Expected<RobotModel> loadRobotDescription(const std::string& path);
/// The robot's sensor: its one `sensors` entry with a sensor file (entries without one, such as a
/// mixed-sensor robot's 3D lidar, do not count), loaded from that file (relative to the robot YAML) and
/// placed at the robot's mount for it when the robot gives one (else at the sensor file's own mount).
/// @param robot_path the robot YAML (for relative paths and messages). @param robot its parsed contents.
/// @return BadInput naming the robot file if no entry or several entries have a sensor file; the sensor
/// file's
///   own errors otherwise.
Expected<SensorModel> loadRobotSensor(const std::string& robot_path, const RobotModel& robot);
/// The features.yaml named by the entry loadRobotSensor() takes (its `features`), resolved against the robot
/// YAML's folder; "" when there is no such single entry or it names none.
std::string robotFeaturesFile(const std::string& robot_path, const RobotModel& robot);
/// The training.yaml of that entry (its `training`), resolved the same way; "" as robotFeaturesFile.
std::string robotTrainingFile(const std::string& robot_path, const RobotModel& robot);
/// The sensor description loadRobotSensor() reads (its `sensor`, resolved against the robot file's folder);
/// "" when no entry applies.
std::string robotSensorFile(const std::string& robot_path, const RobotModel& robot);
/// What a robot YAML names beside itself, one entry per file: ("sensor file", path), ("features file", ...),
/// ("training file", ...) of every sensors entry, each resolved against the robot file's folder. These are
/// inputs as much as the robot file, so no output may be one of them.
std::vector<std::pair<std::string, std::string>> robotNamedFiles(const std::string& robot_path,
                                                                 const RobotModel& robot);
/// The file whose mount loadRobotSensor() takes: the robot file when the entry gives a pose, else the sensor
/// description it names (resolved against the robot file's folder); "" when no entry applies.
std::string robotSensorMountFile(const std::string& robot_path, const RobotModel& robot);

}  // namespace tread
