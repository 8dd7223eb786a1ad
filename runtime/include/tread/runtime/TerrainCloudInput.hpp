#pragma once
/// @file TerrainCloudInput.hpp
/// The 3D lidar's way into the terrain-class map of a mixed-sensor robot: each PointCloud2 is decoded, placed
/// in the odometry frame at its stamp (the 2D pipeline's odometry, the 3D sensor's mount on the base) and
/// queued on TerrainMapperThread's worker. The scan thread never waits on the terrain update: a cloud the
/// worker has no room for is dropped and counted (the terrain-adaptive paper's two asynchronous threads).

#include <cstdint>
#include <memory>

#include "tread/core/MountPose.hpp"
#include "tread/core/PoseTrack.hpp"
#include "tread/io/RosMessages.hpp"
#include "tread/terrain/TerrainMapperThread.hpp"

namespace tread {

/// What became of the clouds given to a TerrainCloudInput.
struct TerrainCloudStats {
  int64_t submitted = 0;  ///< queued on the worker
  int64_t busy = 0;       ///< dropped: the worker's queue was full
  int64_t no_pose = 0;    ///< dropped: odometry did not cover the cloud's stamp
  int64_t bad = 0;        ///< dropped: the cloud could not be decoded (pointsFromPointCloud2's refusal)
};

class TerrainCloudInput {
 public:
  /// Odometry may end this long before a cloud's stamp and the pose is still predicted [ns]: a 3D turn and
  /// the odometry message describing its end arrive in either order.
  static constexpr int64_t kMaxPosePredictionNs = 100'000'000;

  /// @param mapper the terrain-class map's worker (shared with the material source that reads its map).
  /// @param mount the 3D sensor's pose on the base frame. @throw std::invalid_argument for a null mapper.
  TerrainCloudInput(std::shared_ptr<TerrainMapperThread> mapper, const MountPose& mount);

  /// Waits for the worker after each cloud, as if the terrain update always kept up. For replays of a log
  /// (`tread classify --bag`): they run faster than real time, and their output must not depend on how fast
  /// the machine is. A robot never sets it: its scan path must not wait.
  void setSynchronous(bool synchronous) { synchronous_ = synchronous; }

  /// Decodes one cloud and queues it with the sensor's odometry-frame pose at the cloud's stamp (header
  /// stamp, or receive_time_ns when it is 0). Never throws and never blocks on the worker.
  void onCloud(const PointCloud2Message& cloud, int64_t receive_time_ns, const PoseTrack& odometry);

  const TerrainCloudStats& stats() const { return stats_; }
  const std::shared_ptr<TerrainMapperThread>& mapper() const { return mapper_; }

 private:
  std::shared_ptr<TerrainMapperThread> mapper_;
  Eigen::Isometry3d base_to_sensor_;  ///< sensor frame -> base frame
  TerrainCloudStats stats_;
  bool synchronous_ = false;
};

}  // namespace tread
