#pragma once
/// @file DescriptionYaml.hpp
/// Sensor and robot description files (doc/descriptions.md documents every key).

#include <string>

#include <yaml-cpp/yaml.h>

#include "tread/core/MountPose.hpp"
#include "tread/core/RobotModel.hpp"
#include "tread/core/SensorModel.hpp"
#include "tread/core/Status.hpp"
#include "tread/io/YamlFile.hpp"

namespace tread {

/// Loads a sensor description: a preset plus overrides and the nominal mount.
/// @return BadInput naming the file, line and key on any error.
Expected<SensorModel> loadSensorDescription(const std::string& path);
/// Same, from an already parsed node (`file` is used in messages).
Expected<SensorModel> parseSensorDescription(const YAML::Node& node, const std::string& file);
/// Loads a robot description. @return BadInput naming the file, line and key on any error.
Expected<RobotModel> loadRobotDescription(const std::string& path);
Expected<RobotModel> parseRobotDescription(const YAML::Node& node, const std::string& file);
/// The one sensor a robot description lists, loaded from its file (relative to the robot YAML) and placed at
/// the robot's mount for it when the robot gives one (else at the sensor file's own mount).
/// @param robot_path the robot YAML (for relative paths and messages). @param robot its parsed contents.
/// @return BadInput naming the robot file if it lists no sensor or several, or a sensor without a file; the
///   sensor file's own errors otherwise.
Expected<SensorModel> loadRobotSensor(const std::string& robot_path, const RobotModel& robot);

/// Reads `{x, y, z, roll, pitch, yaw}` (metres, radians); missing entries are 0.
MountPose readMountPose(YamlMapReader& reader);
/// Writes a mount pose as a flow map.
void emitMountPose(YAML::Emitter& out, const MountPose& pose);

}  // namespace tread
