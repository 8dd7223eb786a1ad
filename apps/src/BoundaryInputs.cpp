#include "BoundaryInputs.hpp"

#include <cmath>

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
  return RobotSensor{robot->name, std::move(*sensor), robotTrainingFile(o.robot, *robot)};
}

Expected<BoundaryKey> boundaryKeyOf(const RobotSensor& rs, const std::string& terrain) {
  BoundaryKey key{rs.robot_name, rs.sensor.id(), terrain};
  if (Status s = checkBoundaryKey(key); !s) return s;
  return key;
}

Status checkSamplesMatch(const SamplesHeader& h, const BoundaryKey& key, const SensorModel& sensor,
                         const std::string& files) {
  if (h.robot != key.robot)
    return Status::badInput(files + ": samples of robot '" + h.robot + "', not of '" + key.robot + "'");
  const bool same_table = h.sensor_id == sensor.id() && h.beam_count == sensor.beamCount() &&
                          std::abs(h.angle_min - sensor.angleMin()) < 1e-6 &&
                          std::abs(h.angle_increment - sensor.angleIncrement()) < 1e-9;
  if (!same_table)
    return Status::badInput(files + ": samples of sensor '" + h.sensor_id + "' (" +
                            std::to_string(h.beam_count) + " beams), not of '" + sensor.id() + "' (" +
                            std::to_string(sensor.beamCount()) + " beams)");
  return Status::ok();
}

}  // namespace tread::app
