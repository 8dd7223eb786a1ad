#include "tread/runtime/ClassifiedBagWriter.hpp"

#include <cmath>
#include <cstring>

#include "tread/io/RosMessageDefinitions.hpp"

namespace tread {
namespace {

constexpr uint8_t kUint8 = 2, kFloat32 = 7;  // sensor_msgs/PointField datatypes
constexpr uint32_t kPointStep = 18;          // x y z score (4 x 4 bytes) + label + level

void put(std::vector<uint8_t>& data, size_t at, float v) {
  std::memcpy(data.data() + at, &v, sizeof v);  // little-endian host (is_bigendian false)
}

}  // namespace

PointCloud2Message labelledPointCloud(const ScanResult& scan, const BeamDecisions& d,
                                      const std::string& frame_id) {
  PointCloud2Message m;
  m.stamp_ns = scan.stamp_ns;
  m.frame_id = frame_id;
  m.height = 1;
  m.is_bigendian = false;
  m.is_dense = true;
  m.point_step = kPointStep;
  m.fields = {{"x", 0, kFloat32, 1},      {"y", 4, kFloat32, 1},    {"z", 8, kFloat32, 1},
              {"score", 12, kFloat32, 1}, {"label", 16, kUint8, 1}, {"level", 17, kUint8, 1}};
  const size_t n = std::min(scan.point_odom.size(), d.label.size());
  for (size_t b = 0; b < n; ++b) {
    const Eigen::Vector3f& p = scan.point_odom[b];
    if (!p.allFinite()) continue;
    const size_t at = m.data.size();
    m.data.resize(at + kPointStep);
    put(m.data, at, p.x());
    put(m.data, at + 4, p.y());
    put(m.data, at + 8, p.z());
    put(m.data, at + 12, d.score[b]);
    m.data[at + 16] = d.label[b];
    m.data[at + 17] = b < d.level.size() ? d.level[b] : labelCode(TraversabilityLevel::Unknown);
    m.is_dense = m.is_dense && std::isfinite(d.score[b]);
  }
  m.width = static_cast<uint32_t>(m.data.size() / kPointStep);
  m.row_step = m.width * kPointStep;
  return m;
}

OccupancyGridMessage occupancyGridMessage(const OccupancyRaster& raster, int64_t stamp_ns,
                                          const std::string& frame_id) {
  OccupancyGridMessage m;
  m.stamp_ns = stamp_ns;
  m.frame_id = frame_id;
  m.map_load_time_ns = stamp_ns;
  m.resolution = static_cast<float>(raster.resolution);
  m.width = static_cast<uint32_t>(raster.width);
  m.height = static_cast<uint32_t>(raster.height);
  m.origin_position = {raster.origin_x, raster.origin_y, 0.0};
  m.data = raster.values;
  return m;
}

Expected<std::unique_ptr<ClassifiedBagWriter>> ClassifiedBagWriter::create(
    const std::string& path, const ClassifiedBagOptions& options) {
  if (!(options.grid_rate_hz > 0.0 && options.grid_rate_hz <= 100.0))
    return Status::badInput("grid rate: must lie in (0, 100] Hz");
  auto bag = BagWriter::create(path, options.storage);
  if (!bag) return bag.status();
  auto w = std::unique_ptr<ClassifiedBagWriter>(new ClassifiedBagWriter());
  w->options_ = options;
  w->bag_ = std::move(*bag);
  w->period_ns_ = static_cast<int64_t>(std::llround(1e9 / options.grid_rate_hz));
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

Status ClassifiedBagWriter::writeGrid(const ObstacleGrid& grid, int64_t stamp_ns) {
  BagMessage msg;
  msg.topic = options_.grid_topic;
  msg.log_time_ns = stamp_ns;
  msg.data = encodeOccupancyGrid(occupancyGridMessage(grid.window(stamp_ns), stamp_ns, options_.frame_id));
  if (Status s = bag_->write(msg); !s) return s;
  last_grid_ns_ = stamp_ns;
  ++grids_;
  return Status::ok();
}

Status ClassifiedBagWriter::addScan(const ScanResult& scan, const BeamDecisions& decisions,
                                    const ObstacleGrid& grid) {
  BagMessage msg;
  msg.topic = options_.cloud_topic;
  msg.log_time_ns = scan.stamp_ns;
  msg.data = encodePointCloud2(labelledPointCloud(scan, decisions, options_.frame_id));
  if (Status s = bag_->write(msg); !s) return s;
  ++clouds_;
  last_stamp_ns_ = scan.stamp_ns;
  if (grids_ == 0 || scan.stamp_ns - last_grid_ns_ >= period_ns_) return writeGrid(grid, scan.stamp_ns);
  return Status::ok();
}

Status ClassifiedBagWriter::close(const ObstacleGrid& grid) {
  if (clouds_ > 0 && last_grid_ns_ != last_stamp_ns_)
    if (Status s = writeGrid(grid, last_stamp_ns_); !s) return s;
  return bag_->close();
}

}  // namespace tread
