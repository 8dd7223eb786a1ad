// Decoding the scan, IMU and odometry topics of a bag into SensorLogEvents.
#include "tread/io/SensorLog.hpp"

#include <algorithm>

#include "tread/core/AsciiCase.hpp"
#include "tread/core/JoinedText.hpp"

namespace tread {

namespace {

std::string topicList(const BagReader& bag) {
  const std::string out =
      joinedText(bag.topics(), ", ", [](const BagTopic& t) { return t.name + " (" + t.type + ")"; });
  return out.empty() ? "none" : out;
}

/// Resolves a wanted topic: named (must exist with `type`) or empty (the first topic of `type`, if any).
Status resolve(const BagReader& bag, const std::string& path, const char* what, const char* type,
               bool required, std::string& name) {
  const auto& topics = bag.topics();
  if (name.empty()) {
    auto it = std::find_if(topics.begin(), topics.end(), [&](const BagTopic& t) { return t.type == type; });
    if (it != topics.end()) name = it->name;
    if (name.empty() && required)
      return Status::badInput(path + ": no " + what + " topic of type " + type +
                              " (topics: " + topicList(bag) + ")");
    return Status::ok();
  }
  auto it = std::find_if(topics.begin(), topics.end(), [&](const BagTopic& t) { return t.name == name; });
  if (it == topics.end())
    return Status::badInput(path + ": no " + what + " topic " + name + " (topics: " + topicList(bag) + ")");
  if (it->type != type)
    return Status::badInput(path + ": " + what + " topic " + name + " is " + it->type + ", not " + type);
  return Status::ok();
}

}  // namespace

Expected<std::unique_ptr<SensorLogReader>> SensorLogReader::open(const std::string& bag_path,
                                                                 const SensorLogTopics& topics) {
  auto bag = BagReader::open(bag_path);
  if (!bag) return bag.status();
  auto r = std::make_unique<SensorLogReader>();
  r->path_ = bag_path;
  r->topics_ = topics;
  // No scan topic is allowed only for a reader of the clouds (a 3D lidar's log, `terrain3d train --bag`).
  if (r->topics_.scan.empty() && r->topics_.cloud.empty())
    return Status::badInput(bag_path + ": no scan topic given (topics: " + topicList(**bag) + ")");
  if (!r->topics_.scan.empty())
    if (Status s = resolve(**bag, bag_path, "scan", ros_types::kLaserScan, true, r->topics_.scan); !s)
      return s;
  if (r->topics_.scans_only) {
    r->topics_.imu.clear();
    r->topics_.odom.clear();
  } else {
    if (Status s = resolve(**bag, bag_path, "IMU", ros_types::kImu, false, r->topics_.imu); !s) return s;
    if (Status s = resolve(**bag, bag_path, "odometry", ros_types::kOdometry, false, r->topics_.odom); !s)
      return s;
  }
  if (!r->topics_.cloud.empty())
    if (Status s = resolve(**bag, bag_path, "point cloud", ros_types::kPointCloud2, false, r->topics_.cloud);
        !s)
      return s;
  for (const auto& t : (*bag)->topics()) {
    if (t.name == r->topics_.scan) r->scan_count_ = t.message_count;
    if (asciiLowerCase(t.name).find("servo") != std::string::npos)
      r->servo_topics_.push_back(t.name + " (" + t.type + ")");
  }
  r->bag_ = std::move(*bag);
  return r;
}

Expected<bool> SensorLogReader::next(SensorLogEvent& event) {
  while (true) {
    auto got = bag_->next(msg_);
    if (!got) return got.status();
    if (!*got) return false;
    const int64_t index = index_++;
    auto where = [&](const Status& s) {
      return Status(s.code(), path_ + ": topic " + msg_.topic + " message " + std::to_string(index) + ": " +
                                  s.message());
    };
    event.log_time_ns = msg_.log_time_ns;
    event.message_index = index;
    if (!topics_.scan.empty() && msg_.topic == topics_.scan) {
      auto m = decodeLaserScan(msg_.data);
      if (!m) return where(m.status());
      event.kind = SensorLogEvent::Kind::Scan;
      event.scan = std::move(*m);
      return true;
    }
    if (!topics_.imu.empty() && msg_.topic == topics_.imu) {
      auto m = decodeImu(msg_.data);
      if (!m) return where(m.status());
      event.kind = SensorLogEvent::Kind::Imu;
      event.imu = std::move(*m);
      return true;
    }
    if (!topics_.odom.empty() && msg_.topic == topics_.odom) {
      auto m = decodeOdometry(msg_.data);
      if (!m) return where(m.status());
      event.kind = SensorLogEvent::Kind::Odometry;
      event.odom = std::move(*m);
      return true;
    }
    if (!topics_.cloud.empty() && msg_.topic == topics_.cloud) {
      auto m = decodePointCloud2(msg_.data);
      if (!m) return where(m.status());
      event.kind = SensorLogEvent::Kind::Cloud;
      event.cloud = std::move(*m);
      return true;
    }
  }
}

Expected<SensorLog> loadSensorLog(const std::string& bag_path, const SensorLogTopics& topics) {
  auto reader = SensorLogReader::open(bag_path, topics);
  if (!reader) return reader.status();
  SensorLog log;
  SensorLogEvent ev;
  while (true) {
    auto got = (*reader)->next(ev);
    if (!got) return got.status();
    if (!*got) break;
    switch (ev.kind) {
      case SensorLogEvent::Kind::Scan:
        log.scans.push_back(std::move(ev.scan));
        break;
      case SensorLogEvent::Kind::Imu:
        log.imu.push_back(ev.imu);
        break;
      case SensorLogEvent::Kind::Odometry:
        log.odom.push_back(ev.odom);
        break;
      case SensorLogEvent::Kind::Cloud:  // not part of the in-memory log (only the terrain path reads them)
        break;
    }
  }
  return log;
}

}  // namespace tread
