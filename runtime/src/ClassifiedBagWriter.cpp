#include "tread/runtime/ClassifiedBagWriter.hpp"

#include <tuple>

#include "tread/io/RosMessageDefinitions.hpp"

namespace tread {

Expected<std::unique_ptr<ClassifiedBagWriter>> ClassifiedBagWriter::create(
    const std::string& path, const ClassifiedBagOptions& options) {
  auto bag = BagWriter::create(path, options.storage);
  if (!bag) return bag.status();
  auto w = std::unique_ptr<ClassifiedBagWriter>(new ClassifiedBagWriter());
  w->options_ = options;
  w->bag_ = std::move(*bag);
  w->bag_->setCustomData(options.custom_data);
  for (const auto& [name, type, definition] :
       {std::tuple{options.grid_topic, ros_types::kOccupancyGrid, &occupancyGridDefinition()},
        std::tuple{options.cloud_topic, ros_types::kPointCloud2, &pointCloud2Definition()}}) {
    BagTopic t;
    t.name = name;
    t.type = type;
    t.message_definition = *definition;
    t.definition_encoding = "ros2msg";
    if (Status s = w->bag_->addTopic(t); !s) return s;
  }
  return w;
}

Status ClassifiedBagWriter::writeGrid(const OccupancyGridMessage& grid) {
  BagMessage msg;
  msg.topic = options_.grid_topic;
  msg.log_time_ns = grid.stamp_ns;
  msg.data = encodeOccupancyGrid(grid);
  if (Status s = bag_->write(msg); !s) return s;
  ++grids_;
  return Status::ok();
}

Status ClassifiedBagWriter::writeCloud(const PointCloud2Message& cloud) {
  BagMessage msg;
  msg.topic = options_.cloud_topic;
  msg.log_time_ns = cloud.stamp_ns;
  msg.data = encodePointCloud2(cloud);
  if (Status s = bag_->write(msg); !s) return s;
  ++clouds_;
  return Status::ok();
}

Status ClassifiedBagWriter::close() {
  return bag_->close();
}

}  // namespace tread
