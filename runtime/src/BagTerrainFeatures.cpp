#include "tread/runtime/BagTerrainFeatures.hpp"

#include "tread/core/PoseTrack.hpp"
#include "tread/io/MessageConversion.hpp"
#include "tread/runtime/TerrainCloudInput.hpp"
#include "tread/terrain/PointCloudPoints.hpp"
#include "tread/terrain/TerrainClassMap.hpp"

namespace tread {

Expected<std::vector<std::optional<TerrainClass>>> terrainClassesOfMaterials(
    const std::vector<std::string>& material_names, const RobotModel& robot, const std::string& robot_file) {
  const std::vector<std::string> class_names = terrainMaterialNamesOf(robot);
  std::vector<std::optional<TerrainClass>> out;
  for (const std::string& m : material_names) {
    std::optional<TerrainClass> cls;
    for (int c = 0; c < kTerrainClassCount; ++c) {
      if (class_names[static_cast<size_t>(c)] != m) continue;
      if (cls)
        return Status::badInput(robot_file + ": terrain_materials gives '" + m + "' to two classes (" +
                                terrainClassName(*cls) + ", " + terrainClassName(static_cast<TerrainClass>(c)) +
                                "): its points cannot be labelled");
      cls = static_cast<TerrainClass>(c);
    }
    out.push_back(cls);
  }
  return out;
}

Expected<BagTerrainFeatures> collectBagTerrainFeatures(const std::string& bag, const SensorLogTopics& topics,
                                                       const MountPose& mount, const ClassMapParams& params,
                                                       const MaterialSource& materials,
                                                       const std::vector<std::optional<TerrainClass>>& class_of_material) {
  if (topics.cloud.empty()) return Status::badInput(bag + ": no cloud topic given");
  // The clouds and the odometry only: the 2D scans play no part in the terrain map.
  SensorLogTopics clouds_only = topics;
  clouds_only.scan.clear();
  auto reader = SensorLogReader::open(bag, clouds_only);
  if (!reader) return reader.status();
  if ((*reader)->odomTopic().empty())
    return Status::badInput(bag + ": no odometry topic: the clouds cannot be placed");
  BagTerrainFeatures out;
  TerrainMapper mapper(params, nullptr);
  PoseTrack odometry = PoseTrack::unbounded();
  std::vector<std::optional<TerrainClass>> labels;
  SensorLogEvent ev;
  while (true) {
    auto more = (*reader)->next(ev);
    if (!more) return more.status();
    if (!*more) break;
    if (ev.kind == SensorLogEvent::Kind::Odometry) {
      odometry.add(toOdometrySample(ev.odom, ev.log_time_ns).pose);
      continue;
    }
    if (ev.kind != SensorLogEvent::Kind::Cloud) continue;
    ++out.clouds;
    const int64_t stamp = ev.cloud.stamp_ns != 0 ? ev.cloud.stamp_ns : ev.log_time_ns;
    const auto pose = TerrainCloudInput::sensorPoseAt(odometry, stamp, mount);
    auto points = pointsFromPointCloud2(ev.cloud);
    if (!pose || !points) continue;
    ++out.placed;
    labels.assign(points->size(), std::nullopt);
    for (size_t i = 0; i < points->size(); ++i) {
      const Eigen::Vector3d q = *pose * (*points)[i].xyz.cast<double>();
      const MaterialEstimate m = materials.materialAt(q.x(), q.y());
      if (m.material >= 0 && static_cast<size_t>(m.material) < class_of_material.size())
        labels[i] = class_of_material[static_cast<size_t>(m.material)];
      (labels[i] ? out.labelled_points : out.unlabelled_points) += 1;
    }
    if (mapper.addScan(*points, *pose, 1e-9 * static_cast<double>(stamp), labels))
      out.updates.push_back(mapper.lastFeatures());
  }
  if (out.placed == 0)
    return Status::badInput(bag + ": no cloud on '" + topics.cloud + "' could be placed (" +
                            std::to_string(out.clouds) + " clouds; none readable with odometry at its stamp)");
  mapper.update(0.0);  // the cells still short of min_points stay unused
  out.updates.push_back(mapper.lastFeatures());
  return out;
}

}  // namespace tread
