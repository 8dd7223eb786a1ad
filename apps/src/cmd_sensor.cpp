// tread sensor init: writes a sensor description whose beam table is the one a bag's scans really have
// (doc/pipeline.md, "Beam angles"): a preset's table is the datasheet's, a driver's may be cropped or offset.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <set>
#include <sstream>

#include "Command.hpp"
#include "Progress.hpp"
#include "tread/core/SensorModel.hpp"
#include "tread/io/AtomicFile.hpp"
#include "tread/io/DescriptionYaml.hpp"
#include "tread/io/JsonWriter.hpp"
#include "tread/io/OutputPath.hpp"
#include "tread/io/SensorLog.hpp"

namespace tread::app {
namespace {

/// The angle table of a run of scans, and whether it stays the same.
struct AngleTable {
  int64_t scans = 0;
  double angle_min = 0.0, angle_increment = 0.0;
  size_t count = 0;
  double range_min = 0.0, range_max = 0.0;
  int64_t first_stamp = 0, last_stamp = 0;
  std::set<float> increments;  ///< distinct angle_increment values (floats as published)
  std::string first_change;    ///< how the first scan that differs differs ("" if none)
};

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

/// Adds one scan. Tables agree when the first angle is within 1 urad and the increment within 1e-6 of
/// itself: float stamps of one driver repeat exactly, so this only tolerates float rounding.
void addScan(AngleTable& t, const LaserScan& s, int64_t index) {
  if (t.scans++ == 0) {
    t.angle_min = s.angle_min;
    t.angle_increment = s.angle_increment;
    t.count = s.ranges.size();
    t.range_min = s.range_min;
    t.range_max = s.range_max;
    t.first_stamp = s.stamp_ns;
  }
  t.last_stamp = s.stamp_ns;
  // A NaN would break the set's ordering; such a scan cannot be binned anyway (the pipeline rejects it).
  if (std::isfinite(s.angle_increment)) t.increments.insert(s.angle_increment);
  // The tightest limits any scan claims.
  t.range_min = std::max(t.range_min, static_cast<double>(s.range_min));
  if (s.range_max > 0.0f) t.range_max = std::min(t.range_max, static_cast<double>(s.range_max));
  std::string diff;
  if (std::abs(s.angle_min - t.angle_min) > 1e-6)
    diff = "angle_min " + num(s.angle_min) + " instead of " + num(t.angle_min);
  else if (std::abs(s.angle_increment - t.angle_increment) > 1e-6 * std::abs(t.angle_increment)) {
    diff = "angle_increment " + num(s.angle_increment) + " instead of " + num(t.angle_increment);
  } else if (s.ranges.size() != t.count)
    diff = std::to_string(s.ranges.size()) + " beams instead of " + std::to_string(t.count);
  if (!diff.empty() && t.first_change.empty())
    t.first_change = "scan " + std::to_string(index) + " has " + diff;
}

class SensorCommand : public Command {
 public:
  std::string name() const override { return "sensor"; }
  std::string description() const override {
    return "Sensor descriptions: `sensor init` writes one from a bag";
  }
  void setup(CLI::App& sub) override {
    sub.require_subcommand(1);
    init_ = sub.add_subcommand("init", "write a sensor description whose beam table is the bag's");
    init_->add_option("--bag", bag_, "ROS 2 bag (folder, .db3 or .mcap) with the sensor's LaserScans")
        ->required();
    init_->add_option("--scan-topic", topic_, "LaserScan topic")->capture_default_str();
    init_->add_option("--preset", preset_, "Preset the sensor is (noise, rate; doc/descriptions.md)")
        ->required();
    init_->add_option("--id", id_, "Sensor id (default: the preset's name)");
    init_->add_option("--out", out_, "SENSOR.yaml to write (must not exist, unless --force)")->required();
    init_->add_flag("--force", force_, "Replace an existing --out (and the mount measured into it)");
    init_->add_flag("--json", json_, "Print the table as JSON on stdout");
  }

  int run(CLI::App&) override {
    auto preset = findSensorPreset(preset_);
    if (!preset) return reportStatus(Status::badInput("--preset: " + preset.status().message()));
    PathCheck paths;
    // The file written is the one the user then edits (the mount): a rerun must not replace it unasked.
    paths.input("--bag", bag_, InputKind::FileOrBag)
        .output("--out", out_, force_ ? OutputKind::File : OutputKind::NewFile,
                "it may hold a measured mount: give --force to replace it, or a new path");
    if (Status s = paths.check(); !s) return reportStatus(s);
    SensorLogTopics topics;
    topics.scan = topic_;
    auto reader = SensorLogReader::open(bag_, topics);
    if (!reader) return reportStatus(reader.status());
    AngleTable t;
    int64_t empty_scans = 0;
    SensorLogEvent ev;
    Progress progress("reading " + bag_, (*reader)->scanCount());
    for (;;) {
      auto more = (*reader)->next(ev);
      if (!more) return reportStatus(more.status());
      if (!*more) break;
      if (ev.kind != SensorLogEvent::Kind::Scan) continue;
      // A scan without beams (drivers publish them between revolutions) says nothing about the table.
      if (ev.scan.ranges.empty()) {
        ++empty_scans;
        continue;
      }
      addScan(t, ev.scan, t.scans);
      progress.update(t.scans + empty_scans);
    }
    progress.finish();
    if (t.scans == 0)
      return reportStatus(Status::badInput(
          bag_ + ": no scans with beams on topic " + topic_ +
          (empty_scans > 0 ? " (" + std::to_string(empty_scans) + " empty ones)" : std::string())));
    if (!t.first_change.empty())
      return reportStatus(Status::badInput(bag_ + ": the angle table varies from scan to scan (" +
                                           t.first_change + "; " + std::to_string(t.increments.size()) +
                                           " distinct" +
                                           " angle_increment values), so no fixed beam table describes it: "
                                           "scans are binned onto the preset's table"));
    if (t.count == 0 || !(t.angle_increment != 0.0) || !std::isfinite(t.angle_min))
      return reportStatus(Status::badInput(bag_ + ": the scans carry no usable angle table"));
    const std::string id = id_.empty() ? preset->name : id_;
    std::ostringstream y;
    y << "# Written by `tread sensor init` from " << bag_ << " (" << t.scans << " scans on " << topic_
      << "): the beam table the driver publishes.\n"
      << "# Measure the mount and fill it in (doc/descriptions.md, doc/conventions.md).\n"
      << "preset: " << JsonWriter::quote(preset->name) << "\n"
      << "id: " << JsonWriter::quote(id) << "\n"
      << "angle_min: " << num(t.angle_min) << "\n"
      << "angle_increment: " << num(t.angle_increment) << "\n"
      << "beam_count: " << t.count << "\n";
    if (t.range_min > 0.0) y << "range_min: " << num(t.range_min) << "\n";
    if (t.range_max > t.range_min) y << "range_max: " << num(t.range_max) << "\n";
    y << "mount: {x: 0, y: 0, z: 0, roll: 0, pitch: 0, yaw: 0}\n";
    if (Status s = writeFileAtomic(out_, y.str()); !s) return reportStatus(s);
    // What was written must load as a description (else it is our bug, not the user's).
    auto check = loadSensorDescription(out_);
    if (!check)
      return reportStatus(
          Status::internal("sensor init wrote an unloadable " + out_ + ": " + check.status().message()));
    if (json_) {
      JsonWriter j;
      j.beginObject()
          .field("out", out_)
          .field("scans", t.scans)
          .field("angle_min", t.angle_min)
          .field("angle_increment", t.angle_increment)
          .field("beam_count", t.count)
          .field("empty_scans", empty_scans)
          .field("range_min", t.range_min)
          .field("range_max", t.range_max)
          .endObject();
      std::cout << j.str() << "\n";
    } else {
      std::cout << "sensor init: " << t.count << " beams from " << num(t.angle_min) << " rad every "
                << num(t.angle_increment) << " rad (" << t.scans << " scans"
                << (empty_scans > 0 ? ", " + std::to_string(empty_scans) + " empty ones skipped"
                                    : std::string())
                << ") -> " << out_
                << "; its mount is a placeholder: measure it in, or name the file in the "
                   "robot's sensors entry, whose mount replaces it\n";
    }
    return kExitOk;
  }

 private:
  CLI::App* init_ = nullptr;
  std::string bag_, topic_ = "/scan", preset_, id_, out_;
  bool json_ = false, force_ = false;
};

const bool sensor_registered = registerCommand([] { return std::make_unique<SensorCommand>(); });

}  // namespace
}  // namespace tread::app
