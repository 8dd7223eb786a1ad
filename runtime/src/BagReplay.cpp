#include "tread/runtime/BagReplay.hpp"

#include "tread/io/MessageConversion.hpp"

namespace tread {

Expected<std::unique_ptr<BagReplay>> BagReplay::open(const std::string& bag_path,
                                                     const SensorLogTopics& topics) {
  auto reader = SensorLogReader::open(bag_path, topics);
  if (!reader) return reader.status();
  auto replay = std::unique_ptr<BagReplay>(new BagReplay());
  replay->path_ = bag_path;
  replay->reader_ = std::move(*reader);
  return replay;
}

template <typename Sink, typename OnScan>
Status BagReplay::replay(Sink& sink, const OnScan& on_scan) {
  SensorLogEvent ev;
  int64_t scans = 0;
  for (;;) {
    auto more = reader_->next(ev);
    if (!more) return more.status();
    if (!*more) break;
    switch (ev.kind) {
      case SensorLogEvent::Kind::Imu: {
        const ImuSample s = toImuSample(ev.imu, ev.log_time_ns);
        sink.onImu(s);
        ++imu_messages_;
        if (imu_cb_) imu_cb_(s);
        break;
      }
      case SensorLogEvent::Kind::Odometry: {
        const OdometrySample s = toOdometrySample(ev.odom, ev.log_time_ns);
        sink.onOdometry(s);
        ++odom_messages_;
        if (odom_cb_) odom_cb_(s);
        break;
      }
      case SensorLogEvent::Kind::Cloud:
        if (cloud_cb_) cloud_cb_(ev.cloud, ev.log_time_ns);
        break;
      case SensorLogEvent::Kind::Scan: {
        if (Status s = on_scan(ev); !s) return s;
        ++scans;
        if (progress_cb_) progress_cb_(scans, reader_->scanCount());
        break;
      }
    }
  }
  return Status::ok();
}

Status BagReplay::run(ScanPipeline& pipeline, const ScanCallback& on_scan) {
  ScanResult result;
  return replay(pipeline, [&](const SensorLogEvent& ev) {
    if (Status s = pipeline.onScan(ev.scan, result, ev.log_time_ns); !s)
      return s.withContext(path_ + ": " + reader_->scanTopic() + " message " +
                           std::to_string(ev.message_index));
    if (!result.skipped && on_scan) return on_scan(result, ev);
    return Status::ok();
  });
}

Status BagReplay::run(Classifier& classifier, const ClassifiedCallback& on_scan) {
  return replay(classifier, [&](const SensorLogEvent& ev) {
    if (Status s = classifier.onScan(ev.scan, ev.log_time_ns); !s)
      return s.withContext(path_ + ": " + reader_->scanTopic() + " message " +
                           std::to_string(ev.message_index));
    if (classifier.lastScanClassified() && on_scan)
      return on_scan(classifier.lastScan(), classifier.lastDecisions(), ev);
    return Status::ok();
  });
}

}  // namespace tread
