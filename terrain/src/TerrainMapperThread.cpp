#include "tread/terrain/TerrainMapperThread.hpp"

#include <stdexcept>

namespace tread {

TerrainMapperThread::TerrainMapperThread(const ClassMapParams& params, const TerrainForest& forest,
                                         size_t max_queued)
    : mapper_(params, &forest), max_queued_(max_queued) {
  if (max_queued == 0) throw std::invalid_argument("TerrainMapperThread: max_queued must be at least 1");
  worker_ = std::thread([this] { run(); });
}

TerrainMapperThread::~TerrainMapperThread() {
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

bool TerrainMapperThread::submit(std::vector<DatasetPoint> points, const Eigen::Isometry3d& sensor_to_grid,
                                 double stamp_s) {
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    if (queue_.size() >= max_queued_) {
      ++dropped_;
      return false;
    }
    queue_.push_back(Job{std::move(points), sensor_to_grid, stamp_s});
  }
  wake_.notify_one();
  return true;
}

std::shared_ptr<const TerrainClassMap> TerrainMapperThread::map() const {
  std::lock_guard<std::mutex> lock(map_mutex_);
  return snapshot_;
}

void TerrainMapperThread::drain() {
  std::unique_lock<std::mutex> lock(queue_mutex_);
  idle_.wait(lock, [this] { return (queue_.empty() && !busy_) || stop_; });
}

size_t TerrainMapperThread::dropped() const {
  std::lock_guard<std::mutex> lock(queue_mutex_);
  return dropped_;
}

size_t TerrainMapperThread::processed() const {
  std::lock_guard<std::mutex> lock(queue_mutex_);
  return processed_;
}

size_t TerrainMapperThread::updates() const {
  std::lock_guard<std::mutex> lock(queue_mutex_);
  return updates_;
}

void TerrainMapperThread::run() {
  for (;;) {
    Job job;
    {
      std::unique_lock<std::mutex> lock(queue_mutex_);
      wake_.wait(lock, [this] { return stop_ || !queue_.empty(); });
      if (stop_) break;
      job = std::move(queue_.front());
      queue_.pop_front();
      busy_ = true;
    }
    // Outside every lock: registration, and every d of travel the update (features, forest, fusion).
    const bool updated = mapper_.addScan(job.points, job.pose, job.stamp_s);
    if (updated) {
      auto snapshot = std::make_shared<const TerrainClassMap>(mapper_.map());
      std::lock_guard<std::mutex> lock(map_mutex_);
      snapshot_ = std::move(snapshot);
    }
    {
      std::lock_guard<std::mutex> lock(queue_mutex_);
      busy_ = false;
      ++processed_;
      updates_ += updated;
    }
    idle_.notify_all();
  }
  idle_.notify_all();
}

}  // namespace tread
