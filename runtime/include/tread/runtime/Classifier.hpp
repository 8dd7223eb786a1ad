#pragma once
/// @file Classifier.hpp
/// What the robot runs (doc/runtime.md): the per-scan pipeline, a beam classifier (SVDD or the baseline),
/// the safe / risky / obstacle levels, negative-obstacle detection and the obstacle grid, behind the
/// streaming calls the ROS 2 node makes (onImu, onOdometry, onScan). Results come out by callback or by
/// pull. No global state: classifiers in different threads are independent.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "tread/core/Status.hpp"
#include "tread/runtime/BeamClassifier.hpp"
#include "tread/runtime/DropDetector.hpp"
#include "tread/runtime/MaterialFloorOffsets.hpp"
#include "tread/runtime/ObstacleGrid.hpp"
#include "tread/runtime/ScanLineGround.hpp"
#include "tread/runtime/ScanPipeline.hpp"
#include "tread/runtime/TraversabilityLevels.hpp"

namespace tread {

/// Parameters of everything after the pipeline (runtime/config/runtime.yaml).
struct ClassifierParams {
  LevelParams levels;
  ObstacleGridParams grid;
  DropParams drops;
};

/// Run totals.
struct ClassifierStats {
  int64_t scans = 0;           ///< scans classified
  int64_t rejected_scans = 0;  ///< scans the pipeline could not bin (another beam count or angle grid):
                               ///< every beam unknown, the run goes on
  int64_t beams = 0;
  int64_t traversable = 0, obstacle = 0, unknown = 0;  ///< by label
  int64_t safe = 0, risky = 0, obstacle_level = 0;     ///< by level (unknown beams have none)
  int64_t drops = 0;                                   ///< negative-obstacle points given to the grid
};

/// The streaming classifier: pipeline, beam classifier, levels, drops and grid (file comment).
class Classifier {
 public:
  /// Called per classified scan, before onScan returns.
  using ResultCallback = std::function<void(const ScanResult& scan, const BeamDecisions& decisions)>;
  using ProblemCallback = std::function<void(const PipelineProblem& problem)>;

  /// @param sensor the sensor model (beam table, nominal mount, noise). @param config pipeline policies;
  ///   compute_features is set from the classifier's needs. @param classifier the beam classifier.
  /// @param params levels, grid and drops. @throw std::invalid_argument for invalid grid or level
  ///   parameters, a null classifier, or what ScanPipeline throws.
  Classifier(SensorModel sensor, ScanPipelineConfig config, std::unique_ptr<BeamClassifier> classifier,
             ClassifierParams params = {});
  Classifier(const Classifier&) = delete;
  Classifier& operator=(const Classifier&) = delete;

  /// The calibrated mount and range bias (ScanPipeline::setCalibration); drops use the mount too.
  [[nodiscard]] Status setCalibration(const MountPose& mount, std::vector<double> range_bias);
  void setResultCallback(ResultCallback callback) { on_result_ = std::move(callback); }
  /// Non-fatal problems: the pipeline's, and scans rejected here (kind AngleGridOffset, every time).
  void setProblemCallback(ProblemCallback callback);

  void onImu(const ImuSample& imu) { pipeline_->onImu(imu); }
  void onOdometry(const OdometrySample& odometry) { pipeline_->onOdometry(odometry); }
  /// Classifies one scan and updates the grid. A scan that cannot be binned is not an error: its beams are
  /// all unknown, it is counted and reported, and the run goes on.
  /// @return BadInput only for a repeated stamp under RepeatedStamp::Error.
  [[nodiscard]] Status onScan(const LaserScan& scan, int64_t log_time_ns = 0);
  /// The 3D lidar's obstacle points of one cloud (odometry frame) into the grid
  /// (ObstacleGrid::addCloudObstacles).
  void onCloudObstacles(int64_t stamp_ns, std::span<const Eigen::Vector2d> points) {
    grid_.addCloudObstacles(stamp_ns, points);
  }
  /// The same, and the cloud's risky points (ObstacleGrid::addCloudRisky).
  void onCloudLevels(int64_t stamp_ns, std::span<const Eigen::Vector2d> obstacles,
                     std::span<const Eigen::Vector2d> risky) {
    grid_.addCloudObstacles(stamp_ns, obstacles);
    grid_.addCloudRisky(stamp_ns, risky);
  }
  /// A scan line given as sensor-frame points (ScanPipeline::onSensorPoints: dataset rings).
  [[nodiscard]] Status onSensorPoints(int64_t stamp_ns, std::span<const Eigen::Vector3f> points,
                                      std::span<const uint8_t> valid);

  /// The last scan's pipeline result and decisions (pull interface; valid until the next scan).
  const ScanResult& lastScan() const { return result_; }
  const BeamDecisions& lastDecisions() const { return decisions_; }
  /// Whether the last onScan produced a result (false after a skipped or rejected scan).
  bool lastScanClassified() const { return last_classified_; }
  const ObstacleGrid& grid() const { return grid_; }
  const ScanPipeline& pipeline() const { return *pipeline_; }
  BeamClassifier& beamClassifier() { return *classifier_; }
  const ClassifierStats& stats() const { return stats_; }
  const ClassifierParams& params() const { return params_; }

 private:
  void classifyResult();
  /// The grid's height test: the last scan's heights above its floor line and their spreads.
  void addHeightsToGrid();
  void rejectScan(const LaserScan& scan, const Status& why, int64_t log_time_ns);

  ClassifierParams params_;
  std::unique_ptr<BeamClassifier> classifier_;
  std::unique_ptr<ScanPipeline> pipeline_;
  DropDetector drops_;
  ObstacleGrid grid_;
  ScanResult result_;
  BeamDecisions decisions_;
  std::vector<Eigen::Vector2d> drop_points_;
  ScanLineGround scan_line_;
  MaterialFloorOffsets floor_offsets_;
  std::vector<float> beam_offsets_;      ///< per beam, its material's floor offset (reused buffer)
  std::vector<float> heights_, sigmas_;  ///< per beam, for the grid's height test (reused buffers)
  ResultCallback on_result_;
  ProblemCallback on_problem_;
  ClassifierStats stats_;
  int64_t pipeline_restarts_ = 0;  ///< ScanPipeline restarts the grid has followed (clearWindow)
  bool last_classified_ = false;
};

}  // namespace tread
