#include "tread/runtime/TerrainCloudInput.hpp"

#include <stdexcept>
#include <utility>

#include "tread/terrain/PointCloudPoints.hpp"

namespace tread {
namespace {

/// A one-cell map that classifies nothing: before the first terrain update every cell takes the detector's
/// thresholds for unknown terrain.
ClassMapParams noClassesParams() {
  ClassMapParams p;
  p.size = 1;
  return p;
}

}  // namespace

TerrainCloudInput::TerrainCloudInput(std::shared_ptr<TerrainMapperThread> mapper, const MountPose& mount,
                                     const TerrainParams* detector, const TerrainThresholds& thresholds,
                                     std::shared_ptr<const TraversabilityForest> levels)
    : mapper_(std::move(mapper)),
      mount_(mount),
      levels_(std::move(levels)),
      no_classes_(noClassesParams()) {
  if (!mapper_ && !detector) throw std::invalid_argument("TerrainCloudInput: neither a terrain mapper nor a detector");
  if (levels_ && !detector)
    throw std::invalid_argument("TerrainCloudInput: the level forest needs the obstacle detector");
  if (levels_ && levels_->semanticClasses() != 0)
    throw std::invalid_argument("TerrainCloudInput: the level forest takes " +
                                std::to_string(levels_->semanticClasses()) +
                                " camera class probabilities; the runtime has no camera channel");
  if (detector) detector_.emplace(*detector, thresholds);
  if (levels_) {
    TraversabilityParams p;
    p.ground = detector->ground;  // the detector's planes (the sensor height from the mount)
    level_features_.emplace(p);
  }
}

void TerrainCloudInput::detectObstacles(const std::vector<DatasetPoint>& points,
                                        const Eigen::Isometry3d& sensor_to_odom, const TerrainClassMap* map,
                                        std::vector<Eigen::Vector2d>& obstacles) {
  // The detector takes the sensor frame levelled by the mount's roll and pitch (the robot is taken as level,
  // as the 2D grid takes it), and the levelled frame's yaw and position in the grid (odometry) frame.
  const Attitude tilt{mount_.roll, mount_.pitch};
  Eigen::Isometry3d levelled_to_odom = Eigen::Isometry3d::Identity();
  levelled_to_odom.linear() = sensor_to_odom.linear() * tilt.rotation().transpose();
  levelled_to_odom.translation() = sensor_to_odom.translation();
  const Eigen::Isometry3f levelled_to_grid = levelled_to_odom.cast<float>();
  detector_->process(points, tilt, levelled_to_grid);
  detector_->pointObstacles(levelled_to_grid, map ? *map : no_classes_, point_states_);
  for (size_t i = 0; i < points.size() && i < point_states_.size(); ++i) {
    if (point_states_[i] != PointObstacle::Obstacle) continue;
    const Eigen::Vector3d p = sensor_to_odom * points[i].xyz.cast<double>();
    obstacles.emplace_back(p.x(), p.y());
  }
  stats_.obstacle_points += static_cast<int64_t>(obstacles.size());
}

void TerrainCloudInput::findRisky(const std::vector<DatasetPoint>& points, const Eigen::Isometry3d& sensor_to_odom,
                                  const TerrainClassMap* map, std::vector<Eigen::Vector2d>& risky) {
  // The odometry frame is z up, as the level features' grid frame must be; the map is in it too. The planes
  // are the detector's: the odometry is planar, so the pose's roll and pitch are the mount's, its levelling.
  if (!level_features_->compute(points, sensor_to_odom, map, {}, 0, features_, detector_->basic().groundHeights()))
    return;
  if (!levels_->predict(features_, point_levels_)) return;
  // Fusion: the detector's obstacle points stay obstacle evidence; what the forest calls risky, or obstacle
  // where the detector sees none, is a risky look.
  for (size_t i = 0; i < points.size() && i < point_levels_.size(); ++i) {
    const TraversabilityLevel l = point_levels_[i];
    if (l != TraversabilityLevel::Risky && l != TraversabilityLevel::Obstacle) continue;
    if (i < point_states_.size() && point_states_[i] == PointObstacle::Obstacle) continue;
    const Eigen::Vector3d p = sensor_to_odom * points[i].xyz.cast<double>();
    risky.emplace_back(p.x(), p.y());
  }
  stats_.risky_points += static_cast<int64_t>(risky.size());
}

std::optional<Eigen::Isometry3d> TerrainCloudInput::sensorPoseAt(const PoseTrack& odometry, int64_t stamp_ns,
                                                                 const MountPose& mount) {
  const std::optional<PlanarPose> pose = odometry.predict(stamp_ns, kMaxPosePredictionNs);
  if (!pose) return std::nullopt;
  // The planar odometry pose of the base, lifted to 3D (the mount carries the height and tilt).
  Eigen::Isometry3d odom_to_base = Eigen::Isometry3d::Identity();
  odom_to_base.linear() = Eigen::AngleAxisd(pose->yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  odom_to_base.translation() = Eigen::Vector3d(pose->x, pose->y, 0.0);
  Eigen::Isometry3d base_to_sensor = Eigen::Isometry3d::Identity();
  base_to_sensor.linear() = mount.rotation();
  base_to_sensor.translation() = mount.translation();
  return odom_to_base * base_to_sensor;
}

int64_t TerrainCloudInput::onCloud(const PointCloud2Message& cloud, int64_t receive_time_ns,
                                   const PoseTrack& odometry, std::vector<Eigen::Vector2d>* obstacles,
                                   std::vector<Eigen::Vector2d>* risky) {
  if (obstacles) obstacles->clear();
  if (risky) risky->clear();
  const int64_t stamp_ns = cloud.stamp_ns != 0 ? cloud.stamp_ns : receive_time_ns;
  const std::optional<Eigen::Isometry3d> sensor_to_odom = sensorPoseAt(odometry, stamp_ns, mount_);
  if (!sensor_to_odom) {
    ++stats_.no_pose;
    return stamp_ns;
  }
  auto points = pointsFromPointCloud2(cloud);
  if (!points) {
    ++stats_.bad;
    return stamp_ns;
  }
  ++stats_.placed;
  if (detector_ && obstacles) {
    // One map snapshot for both: the detector's limits and the level features' classes.
    const std::shared_ptr<const TerrainClassMap> map = mapper_ ? mapper_->map() : nullptr;
    detectObstacles(*points, *sensor_to_odom, map.get(), *obstacles);
    if (levels_ && risky) findRisky(*points, *sensor_to_odom, map.get(), *risky);
  }
  if (!mapper_) return stamp_ns;
  if (mapper_->submit(std::move(*points), *sensor_to_odom, 1e-9 * static_cast<double>(stamp_ns)))
    ++stats_.submitted;
  else
    ++stats_.busy;
  if (synchronous_) mapper_->drain();
  return stamp_ns;
}

void TerrainCloudInput::onCloud(const PointCloud2Message& cloud, int64_t receive_time_ns, Classifier& classifier) {
  const int64_t stamp_ns = onCloud(cloud, receive_time_ns, classifier.pipeline().odometry(), &obstacles_, &risky_);
  classifier.onCloudLevels(stamp_ns, obstacles_, risky_);
}

}  // namespace tread
