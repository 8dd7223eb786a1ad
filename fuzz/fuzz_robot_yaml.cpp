// Harness: the robot description YAML (loadRobotDescription, then loadRobotSensor for the sensor it lists;
// io/DescriptionYaml.hpp). The input sits in <scratch>/robots/ beside a copy of data/sensors/, so the shipped
// robots' `../sensors/*.yaml` resolve.
// Promise (doc/descriptions.md): a robot or a refusal (BadInput, NotFound) naming the file, never an
// exception; an accepted robot has a footprint of at least 3 finite points, a positive wheel radius and
// finite non-negative limits; loadRobotSensor returns a sensor or a refusal.
#include <cmath>

#include "FuzzSupport.hpp"
#include "tread/io/DescriptionYaml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tread;
  static const bool provided = (fuzz::provideData("sensors"), true);
  (void)provided;
  const std::string path = fuzz::writeInput({data, size}, "robots/input.yaml");
  auto robot = loadRobotDescription(path);
  if (!robot) {
    fuzz::checkRefusal(robot.status(), "loadRobotDescription", path);
    return 0;
  }
  const RobotModel& r = *robot;
  if (r.footprint.size() < 3) fuzz::fail("loadRobotDescription: a footprint of fewer than 3 points");
  for (const auto& p : r.footprint)
    if (!p.allFinite()) fuzz::fail("loadRobotDescription: a footprint point is not finite");
  if (!(r.wheel_radius > 0.0) || !std::isfinite(r.wheel_radius))
    fuzz::fail("loadRobotDescription: wheel_radius");
  for (double v : {r.max_step_up, r.max_step_down, r.max_slope})
    if (!(v >= 0.0) || !std::isfinite(v))
      fuzz::fail("loadRobotDescription: a limit is negative or not finite");
  (void)r.footprintContains({0.0, 0.0});
  auto sensor = loadRobotSensor(path, r);
  if (!sensor) fuzz::checkRefusal(sensor.status(), "loadRobotSensor");
  return 0;
}
