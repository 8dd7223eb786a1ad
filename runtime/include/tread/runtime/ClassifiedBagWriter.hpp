#pragma once
/// @file ClassifiedBagWriter.hpp
/// The classifier's output as a ROS 2 bag (doc/runtime.md, "Outputs"): a labelled PointCloud2 per scan and
/// the rolling obstacle grid as nav_msgs/OccupancyGrid at a fixed rate, with message definitions, so the bag
/// opens in Foxglove or RViz next to the input.

#include <cstdint>
#include <memory>
#include <string>

#include "tread/core/OccupancyRaster.hpp"
#include "tread/core/Status.hpp"
#include "tread/io/Bag.hpp"
#include "tread/io/RosMessages.hpp"
#include "tread/runtime/BeamClassifier.hpp"
#include "tread/runtime/ObstacleGrid.hpp"

namespace tread {

struct ClassifiedBagOptions {
  BagStorage storage = BagStorage::Mcap;
  double grid_rate_hz = 5.0;  ///< OccupancyGrid messages per second of scan time (the planner's rate)
  std::string frame_id = "odom";
  std::string grid_topic = "/tread/grid";
  std::string cloud_topic = "/tread/classified_points";
};

/// The labelled points of one scan in the odometry frame: fields x, y, z (FLOAT32), label, level (UINT8),
/// score (FLOAT32); one point per beam with a hit point (unorganised, height 1).
PointCloud2Message labelledPointCloud(const ScanResult& scan, const BeamDecisions& decisions,
                                      const std::string& frame_id);
/// nav_msgs/OccupancyGrid of a raster (origin = its lower-left corner, no rotation).
OccupancyGridMessage occupancyGridMessage(const OccupancyRaster& raster, int64_t stamp_ns,
                                          const std::string& frame_id);

class ClassifiedBagWriter {
 public:
  /// @param path the bag folder (must not exist). @return BadInput for a rate outside (0, 100] Hz; what
  ///   BagWriter::create returns.
  static Expected<std::unique_ptr<ClassifiedBagWriter>> create(const std::string& path,
                                                               const ClassifiedBagOptions& options = {});

  /// Writes the scan's labelled cloud, and the grid when a grid period has passed since the last one.
  [[nodiscard]] Status addScan(const ScanResult& scan, const BeamDecisions& decisions,
                               const ObstacleGrid& grid);
  /// Writes a last grid and moves the bag into place. Dropping the writer without close() leaves nothing.
  [[nodiscard]] Status close(const ObstacleGrid& grid);

  int64_t gridMessages() const { return grids_; }
  int64_t cloudMessages() const { return clouds_; }

 private:
  ClassifiedBagWriter() = default;
  Status writeGrid(const ObstacleGrid& grid, int64_t stamp_ns);

  ClassifiedBagOptions options_;
  std::unique_ptr<BagWriter> bag_;
  int64_t period_ns_ = 0;
  int64_t last_grid_ns_ = 0;
  int64_t last_stamp_ns_ = 0;
  int64_t grids_ = 0, clouds_ = 0;
};

}  // namespace tread
