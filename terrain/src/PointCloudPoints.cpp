#include "tread/terrain/PointCloudPoints.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <string>

namespace tread {
namespace {

using namespace point_field;  // the datatype constants, in this file only

uint32_t sizeOf(uint8_t type) {
  switch (type) {
    case kInt8:
    case kUint8:
      return 1;
    case kInt16:
    case kUint16:
      return 2;
    case kInt32:
    case kUint32:
    case kFloat32:
      return 4;
    case kFloat64:
      return 8;
    default:
      return 0;
  }
}

/// A field to read: its offset and datatype.
struct FieldReader {
  uint32_t offset = 0;
  uint8_t type = 0;

  double read(const uint8_t* point) const {
    const uint8_t* p = point + offset;
    switch (type) {
      case kInt8:
        return static_cast<int8_t>(*p);
      case kUint8:
        return *p;
      case kInt16:
        return load<int16_t>(p);
      case kUint16:
        return load<uint16_t>(p);
      case kInt32:
        return load<int32_t>(p);
      case kUint32:
        return load<uint32_t>(p);
      case kFloat32:
        return load<float>(p);
      default:
        return load<double>(p);
    }
  }
  template <typename T>
  static T load(const uint8_t* p) {
    T v;
    std::memcpy(&v, p, sizeof(T));
    return v;
  }
};

/// Finds a field by name and checks it. @return nullopt (absent), or BadInput in `status`.
std::optional<FieldReader> findField(const PointCloud2Message& cloud, const std::string& name, bool integer,
                                     bool any_number, Status& status) {
  std::optional<FieldReader> found;
  for (const PointFieldMessage& f : cloud.fields) {
    if (f.name != name) continue;
    const std::string what = "PointCloud2 field '" + name + "'";
    if (found) {
      status = Status::badInput(what + " appears twice");
      return std::nullopt;
    }
    const uint32_t size = sizeOf(f.datatype);
    const bool is_float = f.datatype == kFloat32 || f.datatype == kFloat64;
    // A ring may come as FLOAT32 (some drivers); coordinates must be floating point.
    const bool accepted = any_number ? size > 0 : (integer ? size > 0 && f.datatype != kFloat64 : is_float);
    if (!accepted) {
      status = Status::badInput(what + ": unsupported datatype " + std::to_string(f.datatype));
      return std::nullopt;
    }
    if (f.count != 1) {
      status = Status::badInput(what + ": count " + std::to_string(f.count) + " (expected 1)");
      return std::nullopt;
    }
    if (static_cast<uint64_t>(f.offset) + size > cloud.point_step) {
      status = Status::badInput(what + ": offset " + std::to_string(f.offset) + " + " + std::to_string(size) +
                                " bytes lies beyond point_step " + std::to_string(cloud.point_step));
      return std::nullopt;
    }
    found = FieldReader{f.offset, f.datatype};
  }
  return found;
}

/// The nearest float, or NaN for a value beyond float's range (that conversion would be undefined behaviour).
float toFloat(double v) {
  return std::abs(v) <= std::numeric_limits<float>::max() || std::isnan(v)
             ? static_cast<float>(v)
             : std::numeric_limits<float>::quiet_NaN();
}

Status checkShape(const PointCloud2Message& cloud) {
  if (cloud.is_bigendian) return Status::badInput("PointCloud2: big-endian data is not supported");
  const uint64_t points = static_cast<uint64_t>(cloud.width) * cloud.height;
  if (points == 0) return Status::ok();
  if (cloud.point_step == 0)
    return Status::badInput("PointCloud2: point_step 0 with " + std::to_string(points) + " points");
  if (static_cast<uint64_t>(cloud.width) * cloud.point_step > cloud.row_step)
    return Status::badInput("PointCloud2: row_step " + std::to_string(cloud.row_step) +
                            " is shorter than width " + std::to_string(cloud.width) + " x point_step " +
                            std::to_string(cloud.point_step));
  if (static_cast<uint64_t>(cloud.height) * cloud.row_step > cloud.data.size())
    return Status::badInput("PointCloud2: " + std::to_string(cloud.data.size()) + " data bytes for height " +
                            std::to_string(cloud.height) + " x row_step " + std::to_string(cloud.row_step));
  return Status::ok();
}

}  // namespace

Expected<std::vector<DatasetPoint>> pointsFromPointCloud2(const PointCloud2Message& cloud,
                                                          PointCloudLayout* layout) {
  static_assert(std::endian::native == std::endian::little,
                "PointCloud2 reading assumes a little-endian host");
  if (Status s = checkShape(cloud); !s) return s;
  Status status;
  const auto x = findField(cloud, "x", false, false, status);
  const auto y = findField(cloud, "y", false, false, status);
  const auto z = findField(cloud, "z", false, false, status);
  const auto intensity = findField(cloud, "intensity", false, true, status);
  const auto ring = findField(cloud, "ring", true, false, status);
  if (!status) return status;
  if (!x || !y || !z) return Status::badInput("PointCloud2: fields x, y and z are required");
  if (layout) *layout = PointCloudLayout{intensity.has_value(), ring.has_value()};
  std::vector<DatasetPoint> points;
  points.reserve(static_cast<size_t>(cloud.width) * cloud.height);
  for (uint32_t row = 0; row < cloud.height; ++row) {
    const uint8_t* base = cloud.data.data() + static_cast<size_t>(row) * cloud.row_step;
    for (uint32_t col = 0; col < cloud.width; ++col) {
      const uint8_t* p = base + static_cast<size_t>(col) * cloud.point_step;
      DatasetPoint q;
      q.xyz = {toFloat(x->read(p)), toFloat(y->read(p)), toFloat(z->read(p))};
      q.intensity = intensity ? toFloat(intensity->read(p)) : 0.0f;
      if (ring) {
        const double r = ring->read(p);
        // Checked before the conversion: converting a NaN or huge float to int is undefined behaviour.
        q.ring = r >= 0.0 && r <= 65535.0 && r == std::floor(r) ? static_cast<int>(r) : -1;
      }
      points.push_back(q);
    }
  }
  return points;
}

}  // namespace tread
