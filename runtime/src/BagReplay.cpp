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
  // Every command reads a bag for its scans: none at all is not an empty result but the wrong bag or topic
  // (a topic renamed in the data but not in metadata.yaml, a recording that never got a scan).
  if (scans == 0) {
    const int64_t declared = reader_->scanCount();
    return Status::badInput(
        path_ + ": no message on the scan topic " + reader_->scanTopic() +
        (declared > 0 ? " (its metadata.yaml declares " + std::to_string(declared) + ")" : std::string()));
  }
  return Status::ok();
}

Status BagReplay::everyScanRefused(int64_t refused, const std::string& first) const {
  const std::string rest = refused == 1
                               ? std::string(", the bag's only scan")
                               : ", and so do the other " + std::to_string(refused - 1) + " scans of the bag";
  return Status::badInput(
      first + rest + ": is the sensor description the driver's? (tread sensor init writes one from the bag)");
}

Status BagReplay::run(ScanPipeline& pipeline, const ScanCallback& on_scan) {
  ScanResult result;
  int64_t used = 0, refused = 0;
  std::string first_refusal;
  Status s = replay(pipeline, [&](const SensorLogEvent& ev) {
    if (Status s = pipeline.onScan(ev.scan, result, ev.log_time_ns); !s) {
      const Status where =
          s.withContext(path_ + ": " + reader_->scanTopic() + " message " + std::to_string(ev.message_index));
      if (!result.unbinnable) return where;
      if (refused++ == 0) first_refusal = where.message();
      if (!rejection_told_ && problem_cb_)
        problem_cb_({PipelineProblem::Kind::AngleGridOffset,
                     ev.scan.stamp_ns != 0 ? ev.scan.stamp_ns : ev.log_time_ns,
                     "scan rejected, no features from it: " + where.message() +
                         " (said once; the run counts every rejected scan)"});
      rejection_told_ = true;
      return Status::ok();
    }
    ++used;
    if (!result.skipped && on_scan) return on_scan(result, ev);
    return Status::ok();
  });
  if (s && used == 0 && refused > 0) return everyScanRefused(refused, first_refusal);
  return s;
}

Status BagReplay::run(Classifier& classifier, const ClassifiedCallback& on_scan) {
  int64_t used = 0, refused = 0;
  std::string first_refusal;
  Status s = replay(classifier, [&](const SensorLogEvent& ev) {
    const int64_t rejected_before = classifier.stats().rejected_scans;
    if (Status s = classifier.onScan(ev.scan, ev.log_time_ns); !s)
      return s.withContext(path_ + ": " + reader_->scanTopic() + " message " +
                           std::to_string(ev.message_index));
    if (classifier.stats().rejected_scans > rejected_before) {
      if (refused++ == 0)
        first_refusal = path_ + ": " + reader_->scanTopic() + " message " + std::to_string(ev.message_index) +
                        ": its angle table fits no bin grid of the sensor";
    } else {
      ++used;
    }
    if (classifier.lastScanClassified() && on_scan)
      return on_scan(classifier.lastScan(), classifier.lastDecisions(), ev);
    return Status::ok();
  });
  // A few faulty scans are unknown beams; every scan refused is the wrong sensor description.
  if (s && used == 0 && refused > 0) return everyScanRefused(refused, first_refusal);
  return s;
}

}  // namespace tread
