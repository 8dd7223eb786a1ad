#include "tread/runtime/CorridorCollector.hpp"

#include <cmath>
#include <limits>

#include "tread/yaml/YamlMapReader.hpp"

namespace tread {
namespace {

constexpr double kMaxDistance = 1000.0;  // [m]: no lidar ring reaches the road further out
constexpr int kMaxRing = 127;

}  // namespace

Expected<CorridorConfig> loadCorridorConfig(const std::string& path) {
  auto doc = loadYamlFile(path);
  if (!doc) return doc.status();
  YamlMapReader r(*doc, path);
  CorridorConfig c;
  c.x_min = r.getDouble("x_min", c.x_min, closedRange(0.0, kMaxDistance));
  c.x_max = r.getDouble("x_max", c.x_max, closedRange(0.0, kMaxDistance));
  c.half_width = r.getDouble("half_width", c.half_width, positiveRange(kMaxDistance));
  c.max_ring = r.getInt("max_ring", c.max_ring, 0, kMaxRing);
  c.skip_labelled_frames = r.getBool("skip_labelled_frames", c.skip_labelled_frames);
  if (r.status().isOk() && !(c.x_max > c.x_min)) r.fail("x_max", "must be larger than x_min");
  if (Status s = r.finish(); !s) return s;
  return c;
}

CorridorCollector::CorridorCollector(CorridorConfig config, uint8_t material,
                                     std::set<int64_t> labelled_frames)
    : config_(config), material_(material), labelled_(std::move(labelled_frames)) {}

bool CorridorCollector::inside(const Eigen::Vector3f& p) const {
  return p.x() >= config_.x_min && p.x() <= config_.x_max && std::abs(p.y()) <= config_.half_width;
}

void CorridorCollector::addLine(const ScanResult& r, const DatasetScanLine& line, uint32_t source) {
  ++stats_.lines;
  if (line.ring > config_.max_ring || !r.has_features) return;
  // DatasetScanLine::stamp_ns is the frame's stamp plus the ring (doc/eval.md).
  const int64_t frame = line.stamp_ns - line.ring;
  if (config_.skip_labelled_frames && labelled_.count(frame)) {
    ++stats_.lines_skipped_labelled;
    return;
  }
  const BeamFeatures& f = r.features;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  bool used = false;
  for (size_t b = 0; b < static_cast<size_t>(f.size()) && b <= std::numeric_limits<uint16_t>::max(); ++b) {
    if (!f.valid[b]) continue;
    ++stats_.beams_hit;
    if (!inside(r.points.point[b])) continue;
    Sample s;
    s.stamp_ns = r.stamp_ns;
    s.source = source;
    s.bin = static_cast<uint16_t>(b);
    s.material = material_;
    s.d_valid = f.d_valid[b];
    s.features = sampleFeatures(f, b);
    // Odometry-frame point where the dataset gives one (a moving dataset), else NaN.
    const bool odom = b < r.point_odom.size() && r.has_pose;
    s.x = odom ? r.point_odom[b].x() : nan;
    s.y = odom ? r.point_odom[b].y() : nan;
    samples_.push_back(s);
    ++stats_.samples;
    stats_.samples_with_d += s.d_valid;
    used = true;
  }
  if (used && frames_used_.insert(frame).second) ++stats_.frames_used;
}

}  // namespace tread
