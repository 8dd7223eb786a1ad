// CDR encoders and decoders of the ROS 2 messages tread uses. Field order follows the .msg files of
// ros2/common_interfaces (std_msgs/Header = builtin_interfaces/Time stamp + string frame_id).
#include "tread/io/RosMessages.hpp"

#include "CdrReader.hpp"
#include "CdrWriter.hpp"
#include "tread/core/Limits.hpp"

namespace tread {

namespace {

// Smallest CDR size of a PointField / TransformStamped, used to bound sequence counts before allocating.
constexpr size_t kMinPointFieldBytes = 4 + 4 + 1 + 4;
constexpr size_t kMinTransformBytes = 8 + 4 + 4 + 7 * 8;

template <size_t N>
void readDoubles(CdrReader& r, std::array<double, N>& out) {
  for (auto& v : out) v = r.f64();
}
template <size_t N>
void writeDoubles(CdrWriter& w, const std::array<double, N>& in) {
  for (double v : in) w.f64(v);
}

/// Runs a decoder body, turning the reader's StatusError into a returned Status.
template <typename T, typename F>
Expected<T> decodeWith(std::span<const uint8_t> cdr, const char* type, F&& body) {
  try {
    CdrReader r(cdr);
    return body(r);
  } catch (const StatusError& e) {
    return e.status().withContext(type);
  }
}

}  // namespace

Expected<LaserScan> decodeLaserScan(std::span<const uint8_t> cdr) {
  return decodeWith<LaserScan>(cdr, ros_types::kLaserScan, [](CdrReader& r) {
    LaserScan m;
    m.stamp_ns = r.time();
    m.frame_id = r.string();
    m.angle_min = r.f32();
    m.angle_max = r.f32();
    m.angle_increment = r.f32();
    m.time_increment = r.f32();
    m.scan_time = r.f32();
    m.range_min = r.f32();
    m.range_max = r.f32();
    m.ranges = r.primitiveSequence<float>(kMaxRangesPerScan);
    m.intensities = r.primitiveSequence<float>(kMaxRangesPerScan);
    return m;
  });
}

std::vector<uint8_t> encodeLaserScan(const LaserScan& m) {
  CdrWriter w;
  w.time(m.stamp_ns);
  w.string(m.frame_id);
  w.f32(m.angle_min);
  w.f32(m.angle_max);
  w.f32(m.angle_increment);
  w.f32(m.time_increment);
  w.f32(m.scan_time);
  w.f32(m.range_min);
  w.f32(m.range_max);
  w.primitiveSequence(m.ranges);
  w.primitiveSequence(m.intensities);
  return w.take();
}

Expected<ImuMessage> decodeImu(std::span<const uint8_t> cdr) {
  return decodeWith<ImuMessage>(cdr, ros_types::kImu, [](CdrReader& r) {
    ImuMessage m;
    m.stamp_ns = r.time();
    m.frame_id = r.string();
    readDoubles(r, m.orientation);
    readDoubles(r, m.orientation_covariance);
    readDoubles(r, m.angular_velocity);
    readDoubles(r, m.angular_velocity_covariance);
    readDoubles(r, m.linear_acceleration);
    readDoubles(r, m.linear_acceleration_covariance);
    return m;
  });
}

std::vector<uint8_t> encodeImu(const ImuMessage& m) {
  CdrWriter w;
  w.time(m.stamp_ns);
  w.string(m.frame_id);
  writeDoubles(w, m.orientation);
  writeDoubles(w, m.orientation_covariance);
  writeDoubles(w, m.angular_velocity);
  writeDoubles(w, m.angular_velocity_covariance);
  writeDoubles(w, m.linear_acceleration);
  writeDoubles(w, m.linear_acceleration_covariance);
  return w.take();
}

Expected<OdometryMessage> decodeOdometry(std::span<const uint8_t> cdr) {
  return decodeWith<OdometryMessage>(cdr, ros_types::kOdometry, [](CdrReader& r) {
    OdometryMessage m;
    m.stamp_ns = r.time();
    m.frame_id = r.string();
    m.child_frame_id = r.string();
    readDoubles(r, m.position);
    readDoubles(r, m.orientation);
    readDoubles(r, m.pose_covariance);
    readDoubles(r, m.linear_velocity);
    readDoubles(r, m.angular_velocity);
    readDoubles(r, m.twist_covariance);
    return m;
  });
}

std::vector<uint8_t> encodeOdometry(const OdometryMessage& m) {
  CdrWriter w;
  w.time(m.stamp_ns);
  w.string(m.frame_id);
  w.string(m.child_frame_id);
  writeDoubles(w, m.position);
  writeDoubles(w, m.orientation);
  writeDoubles(w, m.pose_covariance);
  writeDoubles(w, m.linear_velocity);
  writeDoubles(w, m.angular_velocity);
  writeDoubles(w, m.twist_covariance);
  return w.take();
}

Expected<TfMessage> decodeTf(std::span<const uint8_t> cdr) {
  return decodeWith<TfMessage>(cdr, ros_types::kTf, [](CdrReader& r) {
    TfMessage m;
    const uint32_t n = r.sequenceLength(kMinTransformBytes);
    m.transforms.resize(n);
    for (auto& t : m.transforms) {
      t.stamp_ns = r.time();
      t.frame_id = r.string();
      t.child_frame_id = r.string();
      readDoubles(r, t.translation);
      readDoubles(r, t.rotation);
    }
    return m;
  });
}

std::vector<uint8_t> encodeTf(const TfMessage& m) {
  CdrWriter w;
  w.u32(static_cast<uint32_t>(m.transforms.size()));
  for (const auto& t : m.transforms) {
    w.time(t.stamp_ns);
    w.string(t.frame_id);
    w.string(t.child_frame_id);
    writeDoubles(w, t.translation);
    writeDoubles(w, t.rotation);
  }
  return w.take();
}

Expected<int32_t> decodeInt32(std::span<const uint8_t> cdr) {
  return decodeWith<int32_t>(cdr, ros_types::kInt32, [](CdrReader& r) { return r.i32(); });
}

std::vector<uint8_t> encodeInt32(int32_t value) {
  CdrWriter w;
  w.i32(value);
  return w.take();
}

Expected<PointCloud2Message> decodePointCloud2(std::span<const uint8_t> cdr) {
  return decodeWith<PointCloud2Message>(cdr, ros_types::kPointCloud2, [](CdrReader& r) {
    PointCloud2Message m;
    m.stamp_ns = r.time();
    m.frame_id = r.string();
    m.height = r.u32();
    m.width = r.u32();
    const uint32_t n = r.sequenceLength(kMinPointFieldBytes);
    m.fields.resize(n);
    for (auto& f : m.fields) {
      f.name = r.string();
      f.offset = r.u32();
      f.datatype = r.u8();
      f.count = r.u32();
    }
    m.is_bigendian = r.boolean();
    m.point_step = r.u32();
    m.row_step = r.u32();
    m.data = r.primitiveSequence<uint8_t>();
    m.is_dense = r.boolean();
    return m;
  });
}

std::vector<uint8_t> encodePointCloud2(const PointCloud2Message& m) {
  CdrWriter w;
  w.time(m.stamp_ns);
  w.string(m.frame_id);
  w.u32(m.height);
  w.u32(m.width);
  w.u32(static_cast<uint32_t>(m.fields.size()));
  for (const auto& f : m.fields) {
    w.string(f.name);
    w.u32(f.offset);
    w.u8(f.datatype);
    w.u32(f.count);
  }
  w.boolean(m.is_bigendian);
  w.u32(m.point_step);
  w.u32(m.row_step);
  w.primitiveSequence(m.data);
  w.boolean(m.is_dense);
  return w.take();
}

Expected<OccupancyGridMessage> decodeOccupancyGrid(std::span<const uint8_t> cdr) {
  return decodeWith<OccupancyGridMessage>(cdr, ros_types::kOccupancyGrid, [](CdrReader& r) {
    OccupancyGridMessage m;
    m.stamp_ns = r.time();
    m.frame_id = r.string();
    m.map_load_time_ns = r.time();
    m.resolution = r.f32();
    m.width = r.u32();
    m.height = r.u32();
    readDoubles(r, m.origin_position);
    readDoubles(r, m.origin_orientation);
    m.data = r.primitiveSequence<int8_t>();
    return m;
  });
}

std::vector<uint8_t> encodeOccupancyGrid(const OccupancyGridMessage& m) {
  CdrWriter w;
  w.time(m.stamp_ns);
  w.string(m.frame_id);
  w.time(m.map_load_time_ns);
  w.f32(m.resolution);
  w.u32(m.width);
  w.u32(m.height);
  writeDoubles(w, m.origin_position);
  writeDoubles(w, m.origin_orientation);
  w.primitiveSequence(m.data);
  return w.take();
}

}  // namespace tread
