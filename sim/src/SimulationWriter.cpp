// writeSimulation: a scene simulated into a ROS 2 bag plus its ground-truth folder (doc/simulator.md).
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>

#include <yaml-cpp/yaml.h>

#include "tread/io/AtomicFile.hpp"
#include "tread/io/BeamTableFile.hpp"
#include "tread/io/StagedFolder.hpp"
#include "tread/sim/Simulator.hpp"
#include "tread/sim/TruthObjects.hpp"
#include "tread/yaml/YamlMapReader.hpp"
#include "tread/yaml/YamlText.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

BeamTableHeader truthHeader(const Scene& scene, uint64_t seed, const Simulator& sim) {
  BeamTableHeader h;
  h.kind = "truth";
  h.beam_count = sim.sensor().beamCount();
  h.columns = {{"class", BeamColumnType::U8},    {"obstacle_type", BeamColumnType::U8},
               {"material", BeamColumnType::U8}, {"height", BeamColumnType::F32},
               {"hit_x", BeamColumnType::F32},   {"hit_y", BeamColumnType::F32},
               {"hit_z", BeamColumnType::F32},   {"obstacle_height", BeamColumnType::F32},
               {"mixed", BeamColumnType::U8}};
  h.meta["scene"] = scene.name;
  h.meta["seed"] = std::to_string(seed);
  h.meta["preset"] = sim.sensor().presetName();
  h.meta["sensor_serial"] = std::to_string(scene.sensor.serial);
  h.meta["robot"] = scene.robot.name;
  h.meta["frames"] = std::to_string(sim.frameCount());
  return h;
}

// truth/poses.tbt: one record per scan (its header stamp), one "beam": the true base pose and the odometry
// pose published with that scan, so that an evaluator can carry odometry-frame outputs into the world frame.
BeamTableHeader posesHeader(const Scene& scene, uint64_t seed, const Simulator& sim) {
  BeamTableHeader h;
  h.kind = "poses";
  h.beam_count = 1;
  for (const char* name : {"x", "y", "yaw", "odom_x", "odom_y", "odom_yaw"})
    h.columns.push_back({name, BeamColumnType::F32});
  h.meta["scene"] = scene.name;
  h.meta["seed"] = std::to_string(seed);
  h.meta["frames"] = std::to_string(sim.frameCount());
  return h;
}

void fillPoseRecord(const SimulatedFrame& f, BeamTableRecord& rec) {
  const auto& q = f.odom.orientation;  // x, y, z, w
  const double odom_yaw =
      std::atan2(2.0 * (q[3] * q[2] + q[0] * q[1]), 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]));
  rec.stamp_ns = f.scan.stamp_ns;
  rec.columns = {{static_cast<float>(f.true_pose.x)},      {static_cast<float>(f.true_pose.y)},
                 {static_cast<float>(f.true_pose.yaw)},    {static_cast<float>(f.odom.position[0])},
                 {static_cast<float>(f.odom.position[1])}, {static_cast<float>(odom_yaw)}};
}

void fillRecord(const SimulatedFrame& f, BeamTableRecord& rec) {
  const BeamTruth& t = f.truth;
  const size_t n = t.cls.size();
  rec.stamp_ns = f.scan.stamp_ns;
  rec.columns.resize(9);
  for (auto& c : rec.columns) c.resize(n);
  for (size_t i = 0; i < n; ++i) {
    rec.columns[0][i] = t.cls[i];
    rec.columns[1][i] = t.obstacle_type[i];
    rec.columns[2][i] = t.material[i];
    rec.columns[3][i] = t.height[i];
    rec.columns[4][i] = t.hit[i].x();
    rec.columns[5][i] = t.hit[i].y();
    rec.columns[6][i] = t.hit[i].z();
    rec.columns[7][i] = t.obstacle_height[i];
    rec.columns[8][i] = t.mixed[i];
  }
}

std::string sensorYaml(const Scene& scene, const Simulator& sim) {
  const SensorModel& s = sim.sensor();
  YAML::Emitter out;
  out.SetDoublePrecision(10);
  out << YAML::BeginMap;
  out << YAML::Key << "preset" << YAML::Value << s.presetName();
  out << YAML::Key << "id" << YAML::Value << YamlText{s.id()};
  out << YAML::Key << "serial" << YAML::Value << scene.sensor.serial;
  out << YAML::Key << "frame_id" << YAML::Value << YamlText{scene.sensor.frame_id};
  out << YAML::Key << "beam_count" << YAML::Value << s.beamCount();
  out << YAML::Key << "angle_min" << YAML::Value << s.angleMin();
  out << YAML::Key << "angle_increment" << YAML::Value << s.angleIncrement();
  out << YAML::Key << "range_min" << YAML::Value << s.rangeMin();
  out << YAML::Key << "range_max" << YAML::Value << s.rangeMax();
  out << YAML::Key << "rate_hz" << YAML::Value << s.rateHz();
  out << YAML::Key << "time_increment" << YAML::Value << scene.sensor.time_increment;
  out << YAML::Key << "noise_sigma" << YAML::Value << s.rangeNoiseSigma();
  out << YAML::Key << "no_return" << YAML::Value << scene.sensor.no_return;
  out << YAML::Key << "mount" << YAML::Value;
  emitMountPose(out, s.mount());
  out << YAML::Key << "range_bias" << YAML::Value << YAML::Flow << sim.trueRangeBias();
  out << YAML::Key << "intrinsic_range_bias" << YAML::Value << YAML::Flow << sim.intrinsicRangeBias();
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

std::string classesYaml(const Simulator& sim) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "classes" << YAML::Value << YAML::Flow
      << std::vector<std::string>{"traversable", "obstacle", "no_return"};
  out << YAML::Key << "obstacle_types" << YAML::Value << YAML::Flow << sim.obstacleTypeNames();
  out << YAML::Key << "materials" << YAML::Value << YAML::Flow << sim.materialNames();
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

// truth/cloud_labels.tbt: one record per turn of the 3D lidar (its cloud's stamp), one value per beam of the
// turn (beam = column * rings + ring); the cloud holds the beams whose class is not no_return, in that order.
BeamTableHeader cloudTruthHeader(const Scene& scene, uint64_t seed, const Simulator& sim) {
  const RotatingLidar& l = *sim.lidar3d();
  BeamTableHeader h;
  h.kind = "cloud_truth";
  h.beam_count = l.beamCount();
  h.columns = {{"class", BeamColumnType::U8},    {"obstacle_type", BeamColumnType::U8},
               {"material", BeamColumnType::U8}, {"hit_x", BeamColumnType::F32},
               {"hit_y", BeamColumnType::F32},   {"hit_z", BeamColumnType::F32}};
  h.meta["scene"] = scene.name;
  h.meta["seed"] = std::to_string(seed);
  h.meta["preset"] = l.lidar().preset;
  h.meta["robot"] = scene.robot.name;
  h.meta["rings"] = std::to_string(l.rings());
  h.meta["columns"] = std::to_string(l.columns());
  h.meta["beam_order"] = "column * rings + ring";
  h.meta["topic"] = l.lidar().topic;
  h.meta["clouds"] = std::to_string(sim.cloudCount());
  return h;
}

void fillCloudRecord(const SimulatedCloud& c, BeamTableRecord& rec) {
  const CloudTruth& t = c.truth;
  const size_t n = t.cls.size();
  rec.stamp_ns = c.cloud.stamp_ns;
  rec.columns.resize(6);
  for (auto& col : rec.columns) col.resize(n);
  for (size_t i = 0; i < n; ++i) {
    rec.columns[0][i] = t.cls[i];
    rec.columns[1][i] = t.obstacle_type[i];
    rec.columns[2][i] = t.material[i];
    rec.columns[3][i] = t.hit[i].x();
    rec.columns[4][i] = t.hit[i].y();
    rec.columns[5][i] = t.hit[i].z();
  }
}

std::string lidar3dYaml(const RotatingLidar& l) {
  const SceneLidar3d& s = l.lidar();
  YAML::Emitter out;
  out.SetDoublePrecision(10);
  out << YAML::BeginMap;
  out << YAML::Key << "preset" << YAML::Value << s.preset;
  out << YAML::Key << "topic" << YAML::Value << YamlText{s.topic};
  out << YAML::Key << "frame_id" << YAML::Value << YamlText{s.frame_id};
  out << YAML::Key << "rings" << YAML::Value << l.rings();
  out << YAML::Key << "columns" << YAML::Value << l.columns();
  out << YAML::Key << "elevations" << YAML::Value << YAML::Flow << s.elevations;
  out << YAML::Key << "rate_hz" << YAML::Value << s.rate_hz;
  out << YAML::Key << "noise_sigma" << YAML::Value << s.noise_sigma;
  out << YAML::Key << "range_min" << YAML::Value << s.range_min;
  out << YAML::Key << "range_max" << YAML::Value << s.range_max;
  out << YAML::Key << "mount" << YAML::Value;
  emitMountPose(out, s.mount);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

TransformMessage transform(int64_t stamp, const std::string& parent, const std::string& child, double x,
                           double y, double z, const Eigen::Quaterniond& q) {
  TransformMessage t;
  t.stamp_ns = stamp;
  t.frame_id = parent;
  t.child_frame_id = child;
  t.translation = {x, y, z};
  t.rotation = {q.x(), q.y(), q.z(), q.w()};
  return t;
}

Status simulateInto(const Scene& scene, uint64_t seed, BagWriter& bag, const std::string& truth_dir) {
  Simulator sim(scene, seed);
  std::vector<std::pair<std::string, std::string>> topics = {{"/scan", ros_types::kLaserScan},
                                                             {"/odom", ros_types::kOdometry},
                                                             {"/imu", ros_types::kImu},
                                                             {"/tf", ros_types::kTf}};
  const RotatingLidar* lidar = sim.lidar3d();
  if (lidar) topics.emplace_back(lidar->lidar().topic, ros_types::kPointCloud2);
  for (const auto& [name, type] : topics) {
    BagTopic t;
    t.name = name;
    t.type = type;
    if (Status s = bag.addTopic(t); !s.isOk()) return s;
  }
  auto writer =
      BeamTableWriter::create((fs::path(truth_dir) / "labels.tbt").string(), truthHeader(scene, seed, sim));
  if (!writer) return writer.status();
  if (Status s = writeFileAtomic((fs::path(truth_dir) / "sensor.yaml").string(), sensorYaml(scene, sim)); !s)
    return s;
  if (Status s = writeFileAtomic((fs::path(truth_dir) / "classes.yaml").string(), classesYaml(sim)); !s)
    return s;
  if (Status s = writeFileAtomic((fs::path(truth_dir) / "objects.yaml").string(),
                                 truthObjectsYaml(scene, truthObjects(scene, sim.geometry())));
      !s)
    return s;
  auto poses =
      BeamTableWriter::create((fs::path(truth_dir) / "poses.tbt").string(), posesHeader(scene, seed, sim));
  if (!poses) return poses.status();
  std::optional<BeamTableWriter> cloud_writer;
  if (lidar) {
    auto w = BeamTableWriter::create((fs::path(truth_dir) / "cloud_labels.tbt").string(),
                                     cloudTruthHeader(scene, seed, sim));
    if (!w) return w.status();
    cloud_writer.emplace(std::move(*w));
    if (Status s = writeFileAtomic((fs::path(truth_dir) / "lidar3d.yaml").string(), lidar3dYaml(*lidar)); !s)
      return s;
  }

  const MountPose& mount = sim.sensor().mount();
  const Eigen::Quaterniond mount_q(mount.rotation());
  const MountPose mount3d = lidar ? lidar->lidar().mount : MountPose{};
  const Eigen::Quaterniond mount3d_q(mount3d.rotation());
  SimulatedFrame f;
  SimulatedCloud cloud;
  bool have_cloud = lidar && sim.nextCloud(cloud);
  BeamTableRecord rec, pose_rec, cloud_rec;
  BagMessage msg;
  // The 2D messages go out exactly as they did before there was a 3D lidar; each turn of the 3D lidar is
  // written (with its truth record) just before the first 2D message logged after it, so the bag is in
  // log-time order with it (a driver publishes a turn when it is complete: log time = stamp + one period).
  // Writes the pending turns logged at or before `until_ns`.
  auto writeClouds = [&](int64_t until_ns) -> Status {
    for (; have_cloud && cloud.log_time_ns <= until_ns; have_cloud = sim.nextCloud(cloud)) {
      if (Status s = bag.write({lidar->lidar().topic, cloud.log_time_ns, encodePointCloud2(cloud.cloud)}); !s)
        return s;
      fillCloudRecord(cloud, cloud_rec);
      if (Status s = cloud_writer->append(cloud_rec); !s.isOk()) return s;
    }
    return Status::ok();
  };
  auto write = [&](const BagMessage& m) -> Status {
    if (Status s = writeClouds(m.log_time_ns); !s.isOk()) return s;
    return bag.write(m);
  };
  while (sim.next(f)) {
    const int64_t t = f.scan.stamp_ns;
    TfMessage tf;
    const Eigen::Quaterniond oq(f.odom.orientation[3], f.odom.orientation[0], f.odom.orientation[1],
                                f.odom.orientation[2]);
    tf.transforms.push_back(
        transform(t, "odom", "base_link", f.odom.position[0], f.odom.position[1], 0.0, oq));
    tf.transforms.push_back(
        transform(t, "base_link", scene.sensor.frame_id, mount.x, mount.y, mount.z, mount_q));
    if (lidar)
      tf.transforms.push_back(
          transform(t, "base_link", lidar->lidar().frame_id, mount3d.x, mount3d.y, mount3d.z, mount3d_q));
    const std::pair<const char*, std::vector<uint8_t>> out[] = {
        {"/odom", encodeOdometry(f.odom)}, {"/imu", encodeImu(f.imu)}, {"/tf", encodeTf(tf)}};
    for (const auto& [topic, data] : out) {
      msg.topic = topic;
      msg.log_time_ns = t;
      msg.data = data;
      if (Status s = write(msg); !s.isOk()) return s;
    }
    // A driver publishes the scan when its sweep is complete.
    msg.topic = "/scan";
    msg.log_time_ns = t + static_cast<int64_t>(std::llround(f.scan.scan_time * 1e9));
    msg.data = encodeLaserScan(f.scan);
    if (Status s = write(msg); !s.isOk()) return s;
    fillRecord(f, rec);
    if (Status s = writer->append(rec); !s.isOk()) return s;
    fillPoseRecord(f, pose_rec);
    if (Status s = poses->append(pose_rec); !s.isOk()) return s;
  }
  // Turns that end after the last scan's message.
  if (Status s = writeClouds(std::numeric_limits<int64_t>::max()); !s.isOk()) return s;
  if (cloud_writer)
    if (Status s = cloud_writer->close(); !s.isOk()) return s;
  if (Status s = poses->close(); !s.isOk()) return s;
  return writer->close();
}

}  // namespace

Status writeSimulation(const Scene& scene, uint64_t seed, const std::string& bag_path, BagStorage storage) {
  if (Status s = validateScene(scene); !s.isOk()) return s;
  std::error_code ec;
  if (fs::exists(bag_path, ec)) return Status::badInput(bag_path + ": output already exists");
  const fs::path target = withoutTrailingSeparator(bag_path);
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  if (!fs::is_directory(parent, ec)) return Status::badInput(bag_path + ": parent folder does not exist");
  // Staged as the bag is (io/StagedFolder): one left by a killed run is removed by the next of that name.
  const std::string truth_name = target.filename().string() + ".truth";
  const fs::path truth_tmp = parent / ("." + truth_name + ".partial-" + std::to_string(::getpid()));
  removeStaleStagingFolders(parent.string(), truth_name);
  fs::remove_all(truth_tmp, ec);
  if (!fs::create_directory(truth_tmp, ec))
    return Status::ioError(truth_tmp.string() + ": cannot create folder");
  auto cleanup = [&] { fs::remove_all(truth_tmp, ec); };
  auto bag = BagWriter::create(bag_path, storage);
  if (!bag) {
    cleanup();
    return bag.status();
  }
  Status s;
  try {
    s = simulateInto(scene, seed, **bag, truth_tmp.string());
  } catch (const std::exception& e) {
    s = Status::internal(bag_path + ": simulation failed: " + e.what());
  }
  if (s.isOk()) s = (*bag)->close();
  bag->reset();  // an unclosed writer removes its partial folder
  if (s.isOk()) {
    fs::rename(truth_tmp, target / "truth", ec);
    if (ec) {
      s = Status::ioError((target / "truth").string() +
                          ": cannot move the truth folder into place: " + ec.message());
      fs::remove_all(target, ec);
    }
  }
  cleanup();
  return s;
}

}  // namespace tread
