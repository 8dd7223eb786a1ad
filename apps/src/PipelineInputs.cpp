#include "PipelineInputs.hpp"

#include <filesystem>
#include <iostream>

#include "tread/core/JoinedText.hpp"
#include "tread/io/JsonWriter.hpp"
#include "tread/runtime/BagReplay.hpp"
#include "tread/runtime/DatasetReplay.hpp"

namespace tread::app {

CLI::Option* PipelineInputs::addOptions(CLI::App& sub, const InputOptions& which) {
  CLI::Option* bag_opt = nullptr;
  std::string bag_help = "ROS 2 bag (folder, .db3 or .mcap) with LaserScan, Odometry, Imu";
  if (!which.bag_alternatives.empty()) bag_help += " (required unless " + which.bag_alternatives + ")";
  if (which.bag) bag_opt = sub.add_option("--bag", bag, bag_help);
  CLI::Option* robot_opt =
      sub.add_option("--robot", robot, "Robot description YAML (footprint, limits, its sensor and mount)");
  if (which.robot_required) robot_opt->required();
  sub.add_option("--sensor", sensor,
                 std::string("Sensor description YAML (default: the one sensor --robot lists, at the robot's "
                             "mount)") +
                     (which.robot_required ? "" : "; this or --robot is required"));
  if (which.calibration)
    sub.add_option("--calib", calib, "CALIB.yaml from `tread calibrate` (mount and per-beam range bias)");
  if (which.features_config)
    sub.add_option("--config", features_config,
                   "features.yaml (default: features/config/features.yaml values)");
  sub.add_option(
      "--pipeline", pipeline_config,
      "pipeline.yaml: IMU, stamp and de-skew policies (default: runtime/config/pipeline.yaml values)");
  if (which.bag) sub.add_option("--scan-topic", scan_topic, "LaserScan topic")->capture_default_str();
  return bag_opt;
}

SensorLogTopics PipelineInputs::topics() const {
  SensorLogTopics t;
  t.scan = scan_topic;
  return t;
}

void PipelineInputs::addTo(PathCheck& check, const std::string& features_option) const {
  check.input("--bag", bag, InputKind::FileOrBag)
      .input("--robot", robot)
      .input("--sensor", sensor)
      .input("--calib", calib)
      .input("--pipeline", pipeline_config);
  if (!features_option.empty()) check.input(features_option, features_config);
}

Status checkRobotFiles(PathCheck& check, const PipelineInputs& in, const LoadedInputs& loaded) {
  if (!loaded.robot) return Status::ok();
  for (const auto& [what, file] : robotNamedFiles(in.robot, *loaded.robot))
    check.impliedInput(what + " (named by --robot " + in.robot + ")", file);
  return check.check();
}

Expected<LoadedInputs> loadInputs(const PipelineInputs& in, const std::string& command, bool robot_required) {
  if (robot_required && in.robot.empty())
    return Status::badInput(command + ": --robot ROBOT.yaml is required");
  if (in.sensor.empty() && in.robot.empty())
    return Status::badInput(command + ": give --sensor SENSOR.yaml or --robot ROBOT.yaml");
  auto loaded = loadPipelineFiles({in.robot, in.sensor, in.calib, in.features_config, in.pipeline_config});
  if (loaded && !loaded->calibration) warnIfPlaceholderMount(loaded->sensor, loaded->mount_file);
  return loaded;
}

void warnIfPlaceholderMount(const SensorModel& sensor, const std::string& mount_file) {
  const MountPose& m = sensor.mount();
  if (m.x != 0.0 || m.y != 0.0 || m.z != 0.0 || m.roll != 0.0 || m.pitch != 0.0 || m.yaw != 0.0) return;
  std::cerr
      << "warning: " << mount_file
      << ": the sensor's mount is all zero (on the floor, looking level: the placeholder `tread sensor "
         "init` writes), so no beam meets the floor where it is; measure the mount into the file, or "
         "name the file in the robot's sensors entry, whose mount replaces it, and leave --sensor out\n";
}

std::unique_ptr<ScanPipeline> makePipeline(const LoadedInputs& inputs) {
  auto p = std::make_unique<ScanPipeline>(inputs.sensor, inputs.config);
  if (inputs.calibration) {
    // The sizes were checked against the sensor by checkCalibrationMatches.
    if (Status s = p->setCalibration(inputs.calibration->mount, inputs.calibration->range_bias); !s)
      throw StatusError(s);
  }
  p->setProblemCallback(printProblem);
  return p;
}

void warnDatasetFaults(const DatasetReplay& replay) {
  if (const int64_t n = replay.framesWithoutPoints(); n > 0)
    std::cerr << "warning: " << replay.dataset().dir() << ": " << n << " of "
              << replay.dataset().frames().size()
              << " frames put no point on the scan lines (an empty file, or every point out of range or "
                 "without a valid ring): read as scans without returns\n";
  if (const int64_t n = replay.faults().points_without_ring; n > 0)
    std::cerr << "warning: " << replay.dataset().dir() << ": " << n << " points in "
              << replay.framesWithFaultyRings() << " of " << replay.dataset().frames().size()
              << " frames have a ring field that is no ring of the sensor (not a number, or outside 0..15): "
                 "left off the scan lines (a labelled one is scored as an error)\n";
  if (const int64_t n = replay.faults().points_without_return; n > 0)
    std::cerr << "note: " << replay.dataset().dir() << ": " << n
              << " points on the scan lines' rings have no valid return (a coordinate not finite, or a range "
                 "outside the ring preset's limits): their bins stay unknown\n";
}

Expected<std::unique_ptr<BagReplay>> openBagReplay(const std::string& bag, const SensorLogTopics& topics) {
  auto replay = BagReplay::open(bag, topics);
  if (!replay) return replay.status();
  (*replay)->onProblem(printProblem);
  for (const std::string& note : (*replay)->reader().bagNotes()) std::cerr << "warning: " << note << "\n";
  if (const std::vector<std::string>& servos = (*replay)->reader().servoTopics(); !servos.empty())
    std::cerr
        << "warning: " << bag << ": " << joinedText(servos)
        << " looks like a servo that moves the lidar; every scan is projected at the description's fixed "
           "mount, so a nodding scan plane reads as sloping floor (README, \"What it does not do\")\n";
  return replay;
}

DatasetFaultCounts datasetFaultCounts(const DatasetReplay& replay) {
  return {replay.framesWithoutPoints(), replay.faults()};
}

void writeDatasetFaults(JsonWriter& j, const DatasetFaultCounts& c) {
  j.key("dataset_faults")
      .beginObject()
      .field("frames_without_points", c.frames_without_points)
      .field("points_without_ring", c.points.points_without_ring)
      .field("points_without_return", c.points.points_without_return)
      .field("labelled_off_the_lines", c.points.labelled_off_the_lines)
      .endObject();
}

void printProblem(const PipelineProblem& problem) {
  std::cerr << "warning: " << problem.message << "\n";
}

void writePipelineFaults(JsonWriter& j, const PipelineStats& p) {
  const BeamFaultCounts& f = p.faults;
  j.key("faults")
      .beginObject()
      .field("nan", f.nan)
      .field("inf", f.inf)
      .field("negative", f.negative)
      .field("below_min", f.below_min)
      .field("above_max", f.above_max)
      .field("unbinned", f.unbinned)
      .field("unbinnable_scans", p.unbinnable_scans)
      .field("self_mask", f.self_mask)
      .field("scans_without_pose", p.scans_without_pose)
      .field("scans_without_attitude", p.scans_without_attitude)
      .field("imu_messages", p.imu_messages)
      .field("imu_without_orientation", p.imu_without_orientation)
      .field("imu_rate_not_finite", p.imu_rate_not_finite)
      .field("odometry_not_finite", p.odometry_not_finite)
      .field("odometry_out_of_order", p.odometry_out_of_order)
      .field("restarts", p.restarts)
      .endObject();
}

}  // namespace tread::app
