#pragma once
/// @file TerrainMapperThread.hpp
/// The terrain-class map off the scan thread (the paper, Sec. V: "two asynchronous threads, one that computes
/// the geometric measures and one that does the terrain analysis", with two independent maps): a worker
/// thread owns a TerrainMapper; the scan thread hands it scans and reads the map of the last finished update,
/// never waiting on an update.

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include <Eigen/Geometry>

#include "tread/io/PointDatasets.hpp"
#include "tread/terrain/TerrainClassMap.hpp"

namespace tread {

class TerrainMapperThread {
 public:
  /// Starts the worker. @param forest not owned; must outlive this object. @param max_queued scans waiting
  /// for the worker beyond which submit() drops (the worker is behind: the scan path must not wait).
  /// @throw std::invalid_argument for parameters out of range or max_queued 0.
  TerrainMapperThread(const ClassMapParams& params, const TerrainForest& forest, size_t max_queued = 4);
  /// Stops the worker after the scan it is on (queued scans are dropped) and joins it.
  ~TerrainMapperThread();
  TerrainMapperThread(const TerrainMapperThread&) = delete;
  TerrainMapperThread& operator=(const TerrainMapperThread&) = delete;

  /// Scan thread: queues one scan for registration (and the update it may trigger). Takes a short lock on the
  /// queue only, never one an update holds. @return false when the queue is full: the scan is dropped
  /// (counted).
  bool submit(std::vector<DatasetPoint> points, const Eigen::Isometry3d& sensor_to_grid, double stamp_s);
  /// The map as of the last finished update (a snapshot the worker never changes); nullptr before the first.
  std::shared_ptr<const TerrainClassMap> map() const;
  /// Waits until every queued scan is processed (the end of a run, tests).
  void drain();

  size_t dropped() const;
  size_t processed() const;
  size_t updates() const;

 private:
  struct Job {
    std::vector<DatasetPoint> points;
    Eigen::Isometry3d pose;
    double stamp_s = 0.0;
  };
  void run();

  TerrainMapper mapper_;  // the worker's only
  size_t max_queued_;
  mutable std::mutex queue_mutex_;
  std::condition_variable wake_, idle_;
  std::deque<Job> queue_;
  bool busy_ = false, stop_ = false;
  size_t dropped_ = 0, processed_ = 0, updates_ = 0;
  mutable std::mutex map_mutex_;  // guards only the snapshot pointer
  std::shared_ptr<const TerrainClassMap> snapshot_;
  std::thread worker_;
};

}  // namespace tread
