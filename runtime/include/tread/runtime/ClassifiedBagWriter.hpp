#pragma once
/// @file ClassifiedBagWriter.hpp
/// The classifier's output as a ROS 2 bag (doc/runtime.md, "Outputs"): the labelled PointCloud2 and
/// nav_msgs/OccupancyGrid messages a ClassifierSession emits, with message definitions, so the bag opens in
/// Foxglove or RViz next to the input. What is written when is the session's: the writer only writes.

#include <cstdint>
#include <memory>
#include <string>

#include "tread/core/Status.hpp"
#include "tread/io/Bag.hpp"
#include "tread/io/RosMessages.hpp"

namespace tread {

/// Topics and storage of the output bag.
struct ClassifiedBagOptions {
  BagStorage storage = BagStorage::Mcap;
  std::string grid_topic = "/tread/grid";
  std::string cloud_topic = "/tread/classified_points";
  /// metadata.yaml's custom_data: `tread classify` records the bag it classified (`tread.input`) and the
  /// method (`tread.method`), so `tread eval --grid` can tell a grid of another drive (doc/eval.md).
  BagCustomData custom_data;
};

/// Writes the session's messages into a new ROS 2 bag folder, whole or not at all (file comment).
class ClassifiedBagWriter {
 public:
  /// @param path the bag folder (must not exist). @return what BagWriter::create returns.
  [[nodiscard]] static Expected<std::unique_ptr<ClassifiedBagWriter>> create(
      const std::string& path, const ClassifiedBagOptions& options = {});

  /// Writes a labelled cloud on the cloud topic, logged at its header stamp.
  [[nodiscard]] Status writeCloud(const PointCloud2Message& cloud);
  /// Writes a grid on the grid topic, logged at its header stamp.
  [[nodiscard]] Status writeGrid(const OccupancyGridMessage& grid);
  /// Moves the bag into place. Dropping the writer without close() leaves nothing.
  [[nodiscard]] Status close();

  int64_t gridMessages() const { return grids_; }
  int64_t cloudMessages() const { return clouds_; }

 private:
  ClassifiedBagWriter() = default;

  ClassifiedBagOptions options_;
  std::unique_ptr<BagWriter> bag_;
  int64_t grids_ = 0, clouds_ = 0;
};

}  // namespace tread
