#pragma once
/// @file SessionReplay.hpp
/// A bag fed to a ClassifierSession as the ROS 2 node's subscription callbacks feed it: every decoded message
/// in log order, then the end of the stream.

#include <filesystem>
#include <functional>

#include <gtest/gtest.h>

#include "tread/io/SensorLog.hpp"
#include "tread/runtime/ClassifierSession.hpp"

namespace tread::test {

/// Every decoded message of `bag` (the topics to read: `topics`) to `each`, in log order.
inline void forEachLogEvent(const std::filesystem::path& bag, const SensorLogTopics& topics,
                            const std::function<void(const SensorLogEvent&)>& each) {
  auto reader = SensorLogReader::open(bag.string(), topics);
  ASSERT_TRUE(reader) << reader.status().message();
  SensorLogEvent ev;
  for (;;) {
    auto more = (*reader)->next(ev);
    ASSERT_TRUE(more) << more.status().message();
    if (!*more) break;
    each(ev);
  }
}

/// Replays `bag` (the topics to read: `topics`; a cloud topic feeds onPointCloud) through `session`, calling
/// `after_each` after every message; then ends the stream (ClassifierSession::finish) unless `end_stream` is
/// false (a node runs until it is stopped).
inline void replayThroughSession(const std::filesystem::path& bag, ClassifierSession& session,
                                 const SensorLogTopics& topics = {},
                                 const std::function<void(const SensorLogEvent&)>& after_each = {},
                                 bool end_stream = true) {
  forEachLogEvent(bag, topics, [&](const SensorLogEvent& ev) {
    switch (ev.kind) {
      case SensorLogEvent::Kind::Imu:
        session.onImu(ev.imu, ev.log_time_ns);
        break;
      case SensorLogEvent::Kind::Odometry:
        session.onOdometry(ev.odom, ev.log_time_ns);
        break;
      case SensorLogEvent::Kind::Scan:
        EXPECT_TRUE(session.onScan(ev.scan, ev.log_time_ns));
        break;
      case SensorLogEvent::Kind::Cloud:
        session.onPointCloud(ev.cloud, ev.log_time_ns);
        break;
    }
    if (after_each) after_each(ev);
  });
  if (end_stream) {
    ASSERT_TRUE(session.finish());
  }
}

}  // namespace tread::test
