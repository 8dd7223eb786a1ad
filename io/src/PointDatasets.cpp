#include "tread/io/PointDatasets.hpp"

#include <cmath>
#include <cstring>

#include "tread/core/Limits.hpp"
#include "tread/io/AtomicFile.hpp"

namespace tread {
namespace {
constexpr float kCasiaSensorRings = 16.0f;  // a VLP-16: rings 0..15

Expected<std::string> readSized(const std::string& path, size_t record, const char* what) {
  // At most kMaxPointsPerCloud records, checked on the file's size before it is read.
  auto bytes = readFile(path, static_cast<uint64_t>(kMaxPointsPerCloud) * record);
  if (!bytes) return bytes.status();
  if (bytes->size() % record != 0)
    return Status::badInput(path + ": size " + std::to_string(bytes->size()) + " is not a whole number of " +
                            what + " (" + std::to_string(record) + " bytes each)");
  return bytes;
}

}  // namespace

Expected<DatasetFrame> readKittiScan(const std::string& path) {
  auto bytes = readSized(path, 16, "points");
  if (!bytes) return bytes.status();
  DatasetFrame f;
  f.path = path;
  const size_t n = bytes->size() / 16;
  f.points.resize(n);
  for (size_t i = 0; i < n; ++i) {
    float v[4];
    std::memcpy(v, bytes->data() + 16 * i, 16);
    f.points[i].xyz = {v[0], v[1], v[2]};
    f.points[i].intensity = v[3];
  }
  return f;
}

Status readSemanticKittiLabels(const std::string& path, DatasetFrame& f) {
  auto bytes = readSized(path, 4, "labels");
  if (!bytes) return bytes.status();
  const size_t n = bytes->size() / 4;
  if (n != f.points.size())
    return Status::badInput(path + ": " + std::to_string(n) + " labels for " +
                            std::to_string(f.points.size()) + " points");
  f.labels.resize(n);
  for (size_t i = 0; i < n; ++i) {
    uint32_t v;
    std::memcpy(&v, bytes->data() + 4 * i, 4);
    f.labels[i] = static_cast<int32_t>(v & 0xFFFFu);
  }
  return Status::ok();
}

Expected<PointProbabilities> readPointProbabilities(const std::string& path, size_t points) {
  constexpr int kMaxClasses = 256;
  if (points > kMaxPointsPerCloud) return Status::badInput(path + ": too many points");
  auto bytes = readFile(path, static_cast<uint64_t>(points) * kMaxClasses * 4);
  if (!bytes) return bytes.status();
  const size_t values = bytes->size() / 4;
  if (bytes->size() % 4 != 0)
    return Status::badInput(path + ": size " + std::to_string(bytes->size()) +
                            " is not a whole number of float32");
  if (points == 0 || values % points != 0 || values / points < 1 || values / points > kMaxClasses)
    return Status::badInput(path + ": " + std::to_string(values) + " probabilities for " +
                            std::to_string(points) + " points: not 1 .. 256 per point");
  PointProbabilities p;
  p.classes = static_cast<int>(values / points);
  p.values.resize(values);
  std::memcpy(p.values.data(), bytes->data(), 4 * values);
  for (size_t i = 0; i < values; ++i) {
    const float v = p.values[i];
    if (std::isfinite(v) && !(v >= 0.0f && v <= 1.0f))
      return Status::badInput(path + ": point " + std::to_string(i / static_cast<size_t>(p.classes)) +
                              ": probability " + std::to_string(v) + " outside [0, 1]");
  }
  return p;
}

Expected<DatasetFrame> readCasiaFrame(const std::string& path) {
  auto bytes = readSized(path, 20, "points");
  if (!bytes) return bytes.status();
  DatasetFrame f;
  f.path = path;
  const size_t n = bytes->size() / 20;
  f.points.resize(n);
  for (size_t i = 0; i < n; ++i) {
    float v[5];
    std::memcpy(v, bytes->data() + 20 * i, 20);
    f.points[i].xyz = {v[0], v[1], v[2]};
    f.points[i].intensity = v[3];
    // Checked before the conversion: a NaN or huge float converted to int is undefined behaviour.
    if (!(v[4] >= -0.5f && v[4] < kCasiaSensorRings - 0.5f)) {
      f.points[i].ring = -1;
      ++f.points_without_ring;
      continue;
    }
    f.points[i].ring = static_cast<int>(v[4] + 0.5f);
  }
  return f;
}

Status readCasiaLabels(const std::string& path, DatasetFrame& f) {
  auto bytes = readFile(path, static_cast<uint64_t>(kMaxPointsPerCloud));
  if (!bytes) return bytes.status();
  if (bytes->size() != f.points.size())
    return Status::badInput(path + ": " + std::to_string(bytes->size()) + " labels for " +
                            std::to_string(f.points.size()) + " points");
  f.labels.resize(bytes->size());
  for (size_t i = 0; i < bytes->size(); ++i) f.labels[i] = static_cast<int8_t>((*bytes)[i]);
  return Status::ok();
}

}  // namespace tread
