#include "tread/io/BagInfo.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "tread/core/JoinedText.hpp"
#include "tread/io/RosMessages.hpp"

namespace tread {

void ScanStatsAccumulator::add(const LaserScan& scan) {
  stats_.scans++;
  const auto n = static_cast<int64_t>(scan.ranges.size());
  beams_.push_back(n);
  if (n == 0) stats_.empty_scans++;
  // NaN equals nothing, itself neither: counted apart, or every NaN scan would be another distinct value.
  if (!std::isfinite(scan.angle_increment)) {
    stats_.non_finite_increments++;
  } else if (std::find(increments_.begin(), increments_.end(), scan.angle_increment) == increments_.end()) {
    increments_.push_back(scan.angle_increment);
  }
  for (float r : scan.ranges) {
    stats_.ranges++;
    if (std::isnan(r)) {
      stats_.nan++;
    } else if (std::isinf(r)) {
      stats_.inf++;
    } else if (r < 0.0f) {
      stats_.negative++;
    } else if (r < scan.range_min) {
      stats_.below_min++;
    } else if (r > scan.range_max) {
      stats_.above_max++;
    }
  }
}

ScanStats ScanStatsAccumulator::finish() const {
  ScanStats s = stats_;
  s.distinct_increments = static_cast<int64_t>(increments_.size());
  if (!beams_.empty()) {
    std::vector<int64_t> b = beams_;
    std::sort(b.begin(), b.end());
    s.beams_min = b.front();
    s.beams_max = b.back();
    s.beams_median = b[b.size() / 2];
  }
  return s;
}

Expected<BagInfo> inspectBag(const std::string& path, const std::string& only_topic) {
  auto bag = BagReader::open(path);
  if (!bag) return bag.status();
  BagReader& r = **bag;
  BagInfo info;
  info.path = path;
  info.storage = r.storage();
  info.files = r.files();
  info.metadata_version = r.metadataVersion();
  info.reindexed = r.reindexed();
  info.notes = r.notes();
  info.custom_data = r.customData();
  std::map<std::string, ScanStatsAccumulator> scans;
  for (const auto& t : r.topics()) {
    if (!only_topic.empty() && t.name != only_topic) continue;
    info.topics.push_back({t, std::nullopt});
    if (t.type == ros_types::kLaserScan) scans[t.name];
  }
  if (!only_topic.empty() && info.topics.empty()) {
    const std::string names = joinedText(r.topics(), ", ", &BagTopic::name);
    return Status::badInput(path + ": no topic " + only_topic +
                            " (topics: " + (names.empty() ? "none" : names) + ")");
  }
  BagMessage msg;
  int64_t index = 0;
  while (true) {
    auto got = r.next(msg);
    if (!got) return got.status();
    if (!*got) break;
    if (info.message_count == 0 || msg.log_time_ns < info.start_ns) info.start_ns = msg.log_time_ns;
    if (info.message_count == 0 || msg.log_time_ns > info.end_ns) info.end_ns = msg.log_time_ns;
    info.message_count++;
    if (auto it = scans.find(msg.topic); it != scans.end()) {
      auto scan = decodeLaserScan(msg.data);
      if (!scan)
        return Status(scan.status().code(), path + ": topic " + msg.topic + " message " +
                                                std::to_string(index) + ": " + scan.status().message());
      it->second.add(*scan);
    }
    ++index;
  }
  info.compression = r.compression();
  for (auto& t : info.topics)
    if (auto it = scans.find(t.topic.name); it != scans.end()) t.scan = it->second.finish();
  return info;
}

}  // namespace tread
