#pragma once
/// @file BagReplay.hpp
/// Drives a ScanPipeline from a ROS 2 bag: every LaserScan, Imu and Odometry message in log order, converted
/// by io's message converter, then a callback per processed scan. The ROS 2 node makes the same calls as
/// messages arrive.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "tread/core/Status.hpp"
#include "tread/io/SensorLog.hpp"
#include "tread/runtime/Classifier.hpp"
#include "tread/runtime/ScanPipeline.hpp"

namespace tread {

/// Replays one bag through a pipeline.
class BagReplay {
 public:
  /// Called per processed (not skipped) scan with the pipeline's result and the message it came from.
  using ScanCallback = std::function<Status(const ScanResult& result, const SensorLogEvent& event)>;
  /// Called per classified scan with the classifier's result and decisions.
  using ClassifiedCallback = std::function<Status(const ScanResult& result, const BeamDecisions& decisions,
                                                  const SensorLogEvent& event)>;
  /// Optional observers of the converted IMU and odometry samples (after the pipeline has seen them).
  using ImuCallback = std::function<void(const ImuSample&)>;
  using OdometryCallback = std::function<void(const OdometrySample&)>;
  /// The 3D lidar's clouds (SensorLogTopics::cloud), with their log time, in log order among the scans.
  using CloudCallback = std::function<void(const PointCloud2Message& cloud, int64_t log_time_ns)>;
  /// Called after each scan with (scans done, scans the bag declares).
  using ProgressCallback = std::function<void(int64_t done, int64_t total)>;
  /// Told once of the first scan the pipeline rejects (run(ScanPipeline&)); the rest are counted.
  using ProblemCallback = std::function<void(const PipelineProblem& problem)>;

  /// @return BadInput naming the bag when it cannot be opened or lacks the scan topic.
  static Expected<std::unique_ptr<BagReplay>> open(const std::string& bag_path,
                                                   const SensorLogTopics& topics);

  void onImu(ImuCallback cb) { imu_cb_ = std::move(cb); }
  void onOdometry(OdometryCallback cb) { odom_cb_ = std::move(cb); }
  void onCloud(CloudCallback cb) { cloud_cb_ = std::move(cb); }
  void onProgress(ProgressCallback cb) { progress_cb_ = std::move(cb); }
  void onProblem(ProblemCallback cb) { problem_cb_ = std::move(cb); }

  /// Feeds the whole bag to `pipeline`. A scan the pipeline cannot bin (another beam count or angle table, a
  /// non-finite angle_min) is a faulty scan in good data, as in the Classifier: it gets no callback, the
  /// pipeline counts it (PipelineStats::unbinnable_scans), and the first one is told to onProblem. Every
  /// scan refused is the wrong sensor description, not faulty data: BadInput naming the first.
  /// @return the first error: an undecodable message, a repeated stamp under RepeatedStamp::Error (BadInput
  ///   naming the bag, topic and message index), what `on_scan` returns, or BadInput when the bag holds no
  ///   message on the scan topic at all.
  [[nodiscard]] Status run(ScanPipeline& pipeline, const ScanCallback& on_scan);
  /// Feeds the whole bag to a Classifier, in the order the ROS 2 node makes the same calls; `on_scan` per
  /// classified scan. A scan the classifier rejects (another angle grid) is counted there, not an error,
  /// unless every scan of the bag is (BadInput, as in run(ScanPipeline&)).
  /// @return an undecodable message, a repeated stamp under RepeatedStamp::Error, what `on_scan` returns, or
  ///   BadInput when the bag holds no message on the scan topic.
  [[nodiscard]] Status run(Classifier& classifier, const ClassifiedCallback& on_scan);

  const std::string& path() const { return path_; }
  const SensorLogReader& reader() const { return *reader_; }
  int64_t scanCount() const { return reader_->scanCount(); }
  int64_t imuMessages() const { return imu_messages_; }
  int64_t odometryMessages() const { return odom_messages_; }

 private:
  /// The message loop: IMU and odometry to `sink`, each scan event to `on_scan`.
  template <typename Sink, typename OnScan>
  Status replay(Sink& sink, const OnScan& on_scan);
  /// The error of a run whose `refused` scans were all refused, `first` the first refusal.
  Status everyScanRefused(int64_t refused, const std::string& first) const;

  std::string path_;
  std::unique_ptr<SensorLogReader> reader_;
  ImuCallback imu_cb_;
  OdometryCallback odom_cb_;
  CloudCallback cloud_cb_;
  ProgressCallback progress_cb_;
  ProblemCallback problem_cb_;
  int64_t imu_messages_ = 0;
  bool rejection_told_ = false;
  int64_t odom_messages_ = 0;
};

}  // namespace tread
