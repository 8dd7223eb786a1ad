#include "BoundaryInputs.hpp"

#include <cmath>

#include "tread/core/NumberText.hpp"
#include "tread/io/DescriptionYaml.hpp"
#include "tread/io/JsonWriter.hpp"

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
  // The name and the id are store keys: a file whose name cannot be one is named in the refusal.
  if (Status s = checkBoundaryKeyPart(robot->name, "robot"); !s) return s.withContext(o.robot + ": name");
  if (Status s = checkBoundaryKeyPart(sensor->id(), "sensor"); !s)
    return s.withContext((o.sensor.empty() ? "the sensor --robot " + o.robot + " names" : o.sensor) + ": id");
  return RobotSensor{robot->name, std::move(*sensor), robotTrainingFile(o.robot, *robot),
                     robotNamedFiles(o.robot, *robot)};
}

Status checkRobotNamedFiles(PathCheck& check, const RobotSensorOptions& options, const RobotSensor& rs) {
  for (const auto& [what, file] : rs.named_files)
    check.impliedInput(what + " (named by --robot " + options.robot + ")", file);
  return check.check();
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
  const bool same_table = h.sensor_id == sensor.id() &&
                          BinTable{h.beam_count, h.angle_min, h.angle_increment}.sameAs(sensor.table());
  if (!same_table) {
    // The same id and count on another table (a cropped or offset driver): the angles are the difference.
    const auto table = [&](int count, double angle_min, double increment) {
      std::string t = std::to_string(count) + " beams";
      if (h.sensor_id == sensor.id() && h.beam_count == sensor.beamCount())
        t += " from angle_min " + messageText(angle_min) + " rad every " + messageText(increment) + " rad";
      return t;
    };
    return Status::badInput(files + ": samples of sensor '" + h.sensor_id + "' (" +
                            table(h.beam_count, h.angle_min, h.angle_increment) + "), not of '" +
                            sensor.id() + "' (" +
                            table(sensor.beamCount(), sensor.angleMin(), sensor.angleIncrement()) + ")");
  }
  return Status::ok();
}

void boundaryModelJson(JsonWriter& j, const BoundaryModelEntry& e, bool with_cv) {
  j.beginObject().field("present", e.present).field("samples_available", e.samples_available);
  if (!e.present) {
    j.field("absent_reason", e.absent_reason).endObject();
    return;
  }
  j.key("features").beginArray();
  for (const FeatureScale& s : e.scales) j.value(s.name);
  j.endArray();
  j.field("gamma", e.gamma).field("nu", e.nu).field("radius_squared", e.radius_squared);
  j.field("support_vectors", e.support_vectors).field("samples_used", e.samples_used);
  j.field("criterion_met", e.criterion_met).field("mirror_deviations", e.mirror_deviations);
  if (with_cv) {
    j.key("cv").beginArray();
    for (const SvddCvCell& c : e.cv) {
      j.beginObject().field("gamma", c.gamma).field("nu", c.nu).field("acceptance", c.acceptance);
      j.field("heldout", c.heldout).field("volume", c.volume).field("volume_se", c.volume_se);
      j.field("folds", c.folds_evaluated).field("accepts_face", c.accepts_face);
      j.field("support_vectors", c.support_vectors);
      j.field("eligible", c.eligible).field("chosen", c.gamma == e.gamma && c.nu == e.nu).endObject();
    }
    j.endArray();
  }
  j.endObject();
}

}  // namespace tread::app
