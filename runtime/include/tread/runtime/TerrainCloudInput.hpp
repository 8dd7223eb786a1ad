#pragma once
/// @file TerrainCloudInput.hpp
/// The 3D lidar of a mixed-sensor robot: each PointCloud2 is decoded, placed in the odometry frame at its
/// stamp (the 2D pipeline's odometry, the 3D sensor's mount on the base) and used twice, as the
/// terrain-adaptive paper uses it: the terrain-adaptive obstacle detector runs on it at once (step height and
/// incline against the limits of the terrain class under each cell), and it is queued on
/// TerrainMapperThread's worker for the terrain-class map. A robot without a terrain forest has the detector
/// alone (the limits for unknown terrain everywhere). The scan thread never waits on the terrain update: a
/// cloud the worker has no room for is dropped from the map and counted (the paper's two asynchronous
/// threads). With a safe / risky / obstacle forest (the geometric and visual paper's second forest) the
/// cloud's points also get levels, and the risky ones (the forest's risky, or its obstacle where the detector
/// sees none) go to the grid as risky looks.

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "tread/core/MountPose.hpp"
#include "tread/core/PoseTrack.hpp"
#include "tread/io/RosMessages.hpp"
#include "tread/runtime/Classifier.hpp"
#include "tread/terrain/AdaptiveObstacleDetector.hpp"
#include "tread/terrain/TerrainMapperThread.hpp"
#include "tread/terrain/TerrainParams.hpp"
#include "tread/terrain/TraversabilityFeatures.hpp"
#include "tread/terrain/TraversabilityForest.hpp"

namespace tread {

/// What became of the clouds given to a TerrainCloudInput.
struct TerrainCloudStats {
  int64_t placed = 0;           ///< decoded and placed by odometry (the detector ran on them)
  int64_t submitted = 0;        ///< queued on the worker
  int64_t busy = 0;             ///< dropped: the worker's queue was full
  int64_t no_pose = 0;          ///< dropped: odometry did not cover the cloud's stamp
  int64_t bad = 0;              ///< dropped: the cloud could not be decoded (pointsFromPointCloud2's refusal)
  int64_t obstacle_points = 0;  ///< points the obstacle detector marked obstacle, over all clouds
  int64_t risky_points = 0;     ///< points the level forest made risky, over all clouds
};

/// The 3D lidar input of a mixed-sensor robot: the detector now, the terrain-class map on a worker (file
/// comment).
class TerrainCloudInput {
 public:
  /// Odometry may end this long before a cloud's stamp and the pose is still predicted [ns]: a 3D turn and
  /// the odometry message describing its end arrive in either order.
  static constexpr int64_t kMaxPosePredictionNs = 100'000'000;

  /// @param mapper the terrain-class map's worker (shared with the material source that reads its map);
  ///   nullptr: no terrain-class map, the clouds feed the obstacle detector only.
  /// @param mount the 3D sensor's pose on the base frame.
  /// @param detector the organizer, measures and grid parameters of the obstacle detector (terrain.yaml),
  ///   and `thresholds` its limits per terrain class (the robot's, terrainThresholdsOf); nullptr: no
  ///   detector, the clouds feed the terrain-class map only.
  /// @param levels the safe / risky / obstacle forest (no camera channel), or nullptr; it needs the detector,
  ///   and reads the terrain-class map's probabilities (uniform without a mapper). Its features' ground
  ///   planes are the detector's (terrain.yaml's `ground`).
  /// @throw std::invalid_argument when there is neither a mapper nor a detector, a level forest without a
  ///   detector or with camera classes, or what AdaptiveObstacleDetector throws.
  TerrainCloudInput(std::shared_ptr<TerrainMapperThread> mapper, const MountPose& mount,
                    const TerrainParams* detector = nullptr, const TerrainThresholds& thresholds = {},
                    std::shared_ptr<const TraversabilityForest> levels = nullptr);

  /// The 3D sensor's pose in the odometry frame at `stamp_ns`: the planar odometry pose of the base
  /// (predicted up to kMaxPosePredictionNs past the track's end), lifted to 3D, times the mount. The one
  /// placement of clouds, for the runtime and for training from a bag. @return std::nullopt without a pose.
  static std::optional<Eigen::Isometry3d> sensorPoseAt(const PoseTrack& odometry, int64_t stamp_ns,
                                                       const MountPose& mount);

  /// Waits for the worker after each cloud, as if the terrain update always kept up. For replays of a log
  /// (`tread classify --bag`): they run faster than real time, and their output must not depend on how fast
  /// the machine is. A robot never sets it: its scan path must not wait.
  void setSynchronous(bool synchronous) { synchronous_ = synchronous; }

  /// Decodes one cloud, runs the obstacle detector on it with the map's latest classes, and queues it with
  /// the sensor's odometry-frame pose at the cloud's stamp (header stamp, or receive_time_ns when it is 0).
  /// Never throws and never blocks on the worker.
  /// @param obstacles when given, receives the odometry-frame positions of the cloud's obstacle points
  ///   (cleared first; empty without a detector, a pose or a readable cloud).
  /// @param risky when given, receives those of its risky points (cleared first; empty without a level
  ///   forest, or when `obstacles` is not given).
  /// @return the cloud's stamp [ns].
  int64_t onCloud(const PointCloud2Message& cloud, int64_t receive_time_ns, const PoseTrack& odometry,
                  std::vector<Eigen::Vector2d>* obstacles = nullptr,
                  std::vector<Eigen::Vector2d>* risky = nullptr);
  /// The same for a Classifier: placed by its pipeline's odometry, the obstacle and risky points into its
  /// grid (Classifier::onCloudLevels). What ClassifierSession::onPointCloud and `tread classify` call.
  void onCloud(const PointCloud2Message& cloud, int64_t receive_time_ns, Classifier& classifier);
  bool hasDetector() const { return detector_.has_value(); }
  bool hasLevelForest() const { return levels_ != nullptr; }

  const TerrainCloudStats& stats() const { return stats_; }
  /// The terrain-class map's worker, nullptr for a detector-only input.
  const std::shared_ptr<TerrainMapperThread>& mapper() const { return mapper_; }

 private:
  /// The detector's obstacle points of the cloud, in the odometry frame.
  /// @param map the terrain-class map's snapshot for this cloud (nullptr: none).
  void detectObstacles(const std::vector<DatasetPoint>& points, const Eigen::Isometry3d& sensor_to_odom,
                       const TerrainClassMap* map, std::vector<Eigen::Vector2d>& obstacles);
  /// The level forest's risky points of the cloud (after detectObstacles), in the odometry frame.
  void findRisky(const std::vector<DatasetPoint>& points, const Eigen::Isometry3d& sensor_to_odom,
                 const TerrainClassMap* map, std::vector<Eigen::Vector2d>& risky);

  std::shared_ptr<TerrainMapperThread> mapper_;
  MountPose mount_;
  std::optional<AdaptiveObstacleDetector> detector_;
  std::vector<PointObstacle> point_states_;  ///< detectObstacles' scratch
  std::vector<Eigen::Vector2d> obstacles_;   ///< the Classifier overload's obstacle points (reused)
  std::vector<Eigen::Vector2d> risky_;       ///< and its risky points
  std::shared_ptr<const TraversabilityForest> levels_;
  std::optional<TraversabilityFeatureExtractor> level_features_;
  TraversabilityFeatures features_;  ///< findRisky's scratch
  std::vector<TraversabilityLevel> point_levels_;
  TerrainClassMap no_classes_;  ///< the classes before the first terrain update: none
  TerrainCloudStats stats_;
  bool synchronous_ = false;
};

}  // namespace tread
