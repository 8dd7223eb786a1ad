#pragma once
/// @file DatasetReplay.hpp
/// Drives scan pipelines from a labelled 3D lidar folder (CASIA, SemanticKITTI) seen as tilted 2D scan lines:
/// one pipeline per ring, since each ring is its own scan line with its own rolling window.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tread/core/MountPose.hpp"
#include "tread/core/Status.hpp"
#include "tread/eval/DatasetScanLines.hpp"
#include "tread/runtime/ScanPipeline.hpp"

namespace tread {

/// OK when `sensor` describes the bin table `grid` of a dataset folder of `kind` (beam count, first angle and
/// step); else BadInput naming both tables, since samples, boundaries and truth of the folder are on `grid`.
[[nodiscard]] Status checkDescribesDatasetGrid(const SensorModel& sensor, const SensorModel& grid,
                                               const std::string& kind);

/// Replays every frame of a dataset folder, ring by ring.
class DatasetReplay {
 public:
  /// Called per processed scan line with the ring's pipeline result and the line (labels included when
  /// asked for).
  using LineCallback = std::function<Status(const ScanResult& result, const DatasetScanLine& line)>;
  using ProgressCallback = std::function<void(int64_t frames_done, int64_t frames_total)>;

  /// @param dir the folder. @param kind "casia" or "semantickitti".
  /// @param sensor the sensor description: its mount is the sensor's pose above the road (the dataset's
  ///   points are in the sensor frame), and its table must be the folder's (DatasetScanLines::gridOf).
  /// @param config pipeline policies and feature parameters, the same for every ring.
  /// @return BadInput naming the folder when it holds no frames or the kind is unknown; BadInput when the
  ///   description's table is another (checkDescribesDatasetGrid).
  static Expected<std::unique_ptr<DatasetReplay>> open(const std::string& dir, const std::string& kind,
                                                       const SensorModel& sensor,
                                                       const ScanPipelineConfig& config);

  void onProgress(ProgressCallback cb) { progress_cb_ = std::move(cb); }
  /// Feeds every frame. @param with_labels also read the label files.
  /// @return the first error: a malformed frame (BadInput naming the file), or what `on_line` returns.
  [[nodiscard]] Status run(const LineCallback& on_line, bool with_labels);

  const DatasetScanLines& dataset() const { return dataset_; }
  /// Frames of the last run() that put no point on any scan line (a 0-byte file, or every point out of
  /// range): replayed as scans without returns, like an empty LaserScan, and counted here so that a command
  /// can say so.
  int64_t framesWithoutPoints() const { return frames_without_points_; }
  /// The faulty points of the last run(), summed over its frames (DatasetFrameFaults: a ring field that is no
  /// ring, no valid return on a scan line's ring), so that a command can say so, and in how many frames the
  /// ring fields were faulty.
  const DatasetFrameFaults& faults() const { return faults_; }
  int64_t framesWithFaultyRings() const { return frames_with_faulty_rings_; }
  /// The bin table of every ring's pipeline (the dataset grid at the given mount).
  const SensorModel& sensor() const { return pipelines_.front()->sensor(); }

 private:
  explicit DatasetReplay(DatasetScanLines dataset) : dataset_(std::move(dataset)) {}

  DatasetScanLines dataset_;
  std::vector<std::unique_ptr<ScanPipeline>> pipelines_;  ///< one per ring
  ProgressCallback progress_cb_;
  int64_t frames_without_points_ = 0;
  DatasetFrameFaults faults_;
  int64_t frames_with_faulty_rings_ = 0;
};

}  // namespace tread
