#include "BoundaryInputs.hpp"

#include "tread/io/DescriptionYaml.hpp"

namespace tread::app {

void RobotSensorOptions::addOptions(CLI::App& sub) {
  sub.add_option("--robot", robot, "robot YAML (its `name` is the store's robot key)")->required();
  sub.add_option("--sensor", sensor, "sensor YAML (its `id` is the sensor key; default: the robot's sensor)");
}

Expected<RobotSensor> loadRobotSensorOptions(const RobotSensorOptions& o) {
  auto robot = loadRobotDescription(o.robot);
  if (!robot) return robot.status();
  auto sensor = o.sensor.empty() ? loadRobotSensor(o.robot, *robot) : loadSensorDescription(o.sensor);
  if (!sensor) return sensor.status();
  return RobotSensor{robot->name, std::move(*sensor)};
}

Expected<BoundaryKey> boundaryKeyOf(const RobotSensor& rs, const std::string& terrain) {
  BoundaryKey key{rs.robot_name, rs.sensor.id(), terrain};
  if (Status s = checkBoundaryKey(key); !s) return s;
  return key;
}

}  // namespace tread::app
