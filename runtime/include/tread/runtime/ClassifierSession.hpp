#pragma once
/// @file ClassifierSession.hpp
/// What the ROS 2 node does, without ROS (doc/ros.md): the messages its subscriptions receive (the io structs
/// of LaserScan, Imu, Odometry and PointCloud2) go in in arrival order, are converted by io's message
/// converter and drive a Classifier; per classified scan a labelled PointCloud2 comes out, and the rolling
/// obstacle grid as nav_msgs/OccupancyGrid at a fixed rate of scan time. `tread classify --map-out` writes
/// exactly what a session emits (its bag is ClassifiedBagWriter's), so a bag replay and the node publish the
/// same bytes.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "tread/core/OccupancyRaster.hpp"
#include "tread/core/Status.hpp"
#include "tread/io/RosMessages.hpp"
#include "tread/runtime/Classifier.hpp"
#include "tread/runtime/FootprintHealth.hpp"
#include "tread/runtime/TerrainCloudInput.hpp"

namespace tread {

/// When the grid is published and in which frame.
struct ClassifierSessionOptions {
  double grid_rate_hz = 5.0;      ///< OccupancyGrid messages per second of scan time (the planner's rate)
  std::string frame_id = "odom";  ///< frame of both outputs: the odometry frame the hit points are in
  /// Also publish right after a scan that turned a cell into an obstacle, not at the next tick of the rate:
  /// with a tilted lidar a low obstacle may be in view in time to stop for only one scan (doc/runtime.md,
  /// "Grid evaluation"), and a 5 Hz grid would miss that scan every second time.
  bool grid_on_new_obstacle = true;
  /// Those extra grids come at most this often [Hz of scan time]: a 50 Hz LMS-111 outdoors makes new obstacle
  /// cells in almost every scan, and a 400 x 400 grid per scan costs more than the scan itself. 20 Hz keeps
  /// every scan of a 10 Hz URG-04LX, and 1.2 m/s moves 6 cm between two grids.
  double grid_event_rate_hz = 20.0;
};

/// What a session has received and emitted.
struct ClassifierSessionStats {
  int64_t scans = 0;     ///< LaserScan messages received
  int64_t imu = 0;       ///< Imu messages received
  int64_t odometry = 0;  ///< Odometry messages received
  /// PointCloud2 messages received (given to the terrain input when there is one; its stats say what became
  /// of them)
  int64_t point_clouds = 0;
  int64_t clouds = 0;  ///< labelled PointCloud2 messages emitted (one per classified scan)
  int64_t grids = 0;   ///< OccupancyGrid messages emitted
};

/// The labelled points of one scan in the odometry frame: fields x, y, z, score (FLOAT32), label, level
/// (UINT8); one point per beam with a hit point (unorganised, height 1).
PointCloud2Message labelledPointCloud(const ScanResult& scan, const BeamDecisions& decisions,
                                      const std::string& frame_id);
/// nav_msgs/OccupancyGrid of a raster (origin = its lower-left corner, no rotation).
OccupancyGridMessage occupancyGridMessage(const OccupancyRaster& raster, int64_t stamp_ns,
                                          const std::string& frame_id);

/// The final-map files of a drive into `dir` (an existing folder): the nav2 map pair `map.pgm` + `map.yaml`
/// of the classifier's global map and `overview.png` with the trajectory (`tread classify --map-out`, and
/// ClassifierSession::saveMap). @return BadInput when no scan had odometry (no map); the writers' errors.
[[nodiscard]] Status writeGridMapFiles(const Classifier& classifier,
                                       const std::vector<Eigen::Vector2d>& trajectory,
                                       const std::string& dir);

/// One stream of messages through one Classifier. Not thread-safe: a node calls it from one callback group.
class ClassifierSession {
 public:
  /// Called with each output message; an error stops the caller's loop (a bag write that failed).
  using CloudCallback = std::function<Status(const PointCloud2Message& cloud)>;
  using GridCallback = std::function<Status(const OccupancyGridMessage& grid)>;
  /// Called when a material's recent rate of footprint beams labelled obstacle crosses the alarm rate.
  using HealthCallback = std::function<void(const HealthAlarm& alarm)>;

  /// @param classifier driven by this session (it must outlive the session).
  /// @return BadInput for a grid rate outside (0, 100] Hz or an empty frame id.
  [[nodiscard]] static Expected<std::unique_ptr<ClassifierSession>> create(
      Classifier& classifier, const ClassifierSessionOptions& options = {});

  void setCloudCallback(CloudCallback callback) { on_cloud_ = std::move(callback); }
  void setGridCallback(GridCallback callback) { on_grid_ = std::move(callback); }
  /// A mixed-sensor robot's 3D lidar: its clouds feed this input (and the terrain-class map behind it, which
  /// the classifier's TerrainClassMaterialSource reads). Without one, clouds are only counted.
  void setTerrainInput(std::shared_ptr<TerrainCloudInput> input) { terrain_ = std::move(input); }
  const TerrainCloudInput* terrainInput() const { return terrain_.get(); }
  /// Health while driving (FootprintHealth, as `tread classify` reports it): the footprint beams labelled
  /// obstacle, per material of `material` (the classifier's source), counted as the run goes; alarms go to
  /// `alarm`. @throw std::invalid_argument as FootprintHealth.
  void enableHealth(const FootprintHealthParams& params, std::shared_ptr<const MaterialSource> material,
                    HealthCallback alarm = {});
  /// Saves the drive's map so far (the node's save_map service): a new folder `folder` holding what
  /// writeGridMapFiles writes, with the positions of every scan emitted so far as the trajectory. The folder
  /// appears whole or not at all (io/StagedFolder). @return BadInput naming the folder when it exists or
  /// there is no map yet; the writers' errors.
  [[nodiscard]] Status saveMap(const std::string& folder) const;
  /// The position of every emitted scan that had a pose (the map overview's trajectory).
  const std::vector<Eigen::Vector2d>& trajectory() const { return trajectory_; }
  /// The health figures; nullptr unless enableHealth was called.
  const FootprintHealth* health() const { return health_ ? &*health_ : nullptr; }

  // The subscription callbacks. receive_time_ns is the message's arrival time (a node's clock, a bag's log
  // time): the stamp of messages whose header stamp is 0.
  void onImu(const ImuMessage& imu, int64_t receive_time_ns);
  void onOdometry(const OdometryMessage& odometry, int64_t receive_time_ns);
  /// Classifies the scan and emits its outputs. @return what Classifier::onScan returns (a repeated stamp
  ///   under RepeatedStamp::Error), or the first error of an output callback.
  [[nodiscard]] Status onScan(const LaserScan& scan, int64_t receive_time_ns);
  /// Hands the cloud to the terrain input, placed by the classifier's odometry (counted either way), and its
  /// 3D obstacle points to the classifier's grid. Never waits on the terrain update.
  void onPointCloud(const PointCloud2Message& cloud, int64_t receive_time_ns);

  /// Emits the outputs of a scan the classifier has just classified: the labelled cloud, and the grid when no
  /// grid was emitted yet or a grid period of scan time has passed since the last one. onScan calls it; a
  /// driver that feeds the Classifier itself (BagReplay in `tread classify`) calls it per classified scan.
  [[nodiscard]] Status emitScan(const ScanResult& scan, const BeamDecisions& decisions);
  /// End of the stream (the end of a bag): emits a last grid at the last scan's stamp unless one was emitted
  /// there already. A live node never ends its stream, so it does not call this.
  [[nodiscard]] Status finish();

  const ClassifierSessionStats& stats() const { return stats_; }
  const ClassifierSessionOptions& options() const { return options_; }

 private:
  ClassifierSession(Classifier& classifier, const ClassifierSessionOptions& options);
  Status emitGrid(int64_t stamp_ns);

  Classifier& classifier_;
  ClassifierSessionOptions options_;
  int64_t period_ns_ = 0;
  int64_t event_period_ns_ = 0;
  int64_t last_grid_ns_ = 0;
  int64_t onsets_published_ = 0;  ///< the grid's obstacleOnsets() at the last grid emitted
  int64_t last_scan_ns_ = 0;
  CloudCallback on_cloud_;
  GridCallback on_grid_;
  std::shared_ptr<TerrainCloudInput> terrain_;
  std::optional<FootprintHealth> health_;
  std::vector<Eigen::Vector2d> trajectory_;  ///< the pose of every emitted scan that had one
  HealthCallback on_alarm_;
  ClassifierSessionStats stats_;
};

}  // namespace tread
