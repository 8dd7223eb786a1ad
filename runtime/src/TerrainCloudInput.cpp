#include "tread/runtime/TerrainCloudInput.hpp"

#include <stdexcept>
#include <utility>

#include "tread/terrain/PointCloudPoints.hpp"

namespace tread {

TerrainCloudInput::TerrainCloudInput(std::shared_ptr<TerrainMapperThread> mapper, const MountPose& mount)
    : mapper_(std::move(mapper)), base_to_sensor_(Eigen::Isometry3d::Identity()) {
  if (!mapper_) throw std::invalid_argument("TerrainCloudInput: no terrain mapper");
  base_to_sensor_.linear() = mount.rotation();
  base_to_sensor_.translation() = mount.translation();
}

void TerrainCloudInput::onCloud(const PointCloud2Message& cloud, int64_t receive_time_ns,
                                const PoseTrack& odometry) {
  const int64_t stamp_ns = cloud.stamp_ns != 0 ? cloud.stamp_ns : receive_time_ns;
  const std::optional<PlanarPose> pose = odometry.predict(stamp_ns, kMaxPosePredictionNs);
  if (!pose) {
    ++stats_.no_pose;
    return;
  }
  auto points = pointsFromPointCloud2(cloud);
  if (!points) {
    ++stats_.bad;
    return;
  }
  // The planar odometry pose of the base, lifted to 3D (the mount carries the height and tilt).
  Eigen::Isometry3d odom_to_base = Eigen::Isometry3d::Identity();
  odom_to_base.linear() = Eigen::AngleAxisd(pose->yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  odom_to_base.translation() = Eigen::Vector3d(pose->x, pose->y, 0.0);
  if (mapper_->submit(std::move(*points), odom_to_base * base_to_sensor_, 1e-9 * static_cast<double>(stamp_ns)))
    ++stats_.submitted;
  else
    ++stats_.busy;
  if (synchronous_) mapper_->drain();
}

}  // namespace tread
