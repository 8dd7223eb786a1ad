// tread sensor init: writes a sensor description whose beam table is the one a bag's scans really have
// (doc/pipeline.md, "Beam angles"): a preset's table is the datasheet's, a driver's may be cropped or offset.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <set>
#include <sstream>
#include <vector>

#include "Command.hpp"
#include "Progress.hpp"
#include "tread/core/SensorModel.hpp"
#include "tread/io/AtomicFile.hpp"
#include "tread/io/DescriptionYaml.hpp"
#include "tread/io/JsonWriter.hpp"
#include "tread/io/OutputPath.hpp"
#include "tread/io/SensorLog.hpp"
#include "tread/svdd/BoundaryStore.hpp"

namespace tread::app {
namespace {

/// One beam table a scan can have. Tables agree when the first angle is within 1 urad and the increment
/// within 1e-6 of itself: float stamps of one driver repeat exactly, so this only tolerates float rounding.
struct ScanTable {
  double angle_min = 0.0, angle_increment = 0.0;
  size_t count = 0;
  int64_t scans = 0;       ///< scans with this table
  int64_t first_scan = 0;  ///< index (among the scans with beams) of the first one

  bool matches(const LaserScan& s) const {
    return std::abs(s.angle_min - angle_min) <= 1e-6 &&
           std::abs(s.angle_increment - angle_increment) <= 1e-6 * std::abs(angle_increment) &&
           s.ranges.size() == count;
  }
  std::string describe() const;
};

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string ScanTable::describe() const {
  return std::to_string(count) + " beams from " + num(angle_min) + " rad every " + num(angle_increment) +
         " rad";
}

/// The tables of a run of scans, how often each occurs, and the range limits they claim.
struct AngleTables {
  /// Distinct tables kept apart; the scans of a bag with more (a driver whose table follows the beams it
  /// got) count in `scans` only, and it is refused anyway.
  static constexpr size_t kMaxDistinct = 64;
  /// The share of the scans the most common table must hold to describe the sensor. The rest (a short first
  /// turn, a glitch) are faulty scans in good data: the runtime counts their beams as unbinned or their scan
  /// as one it cannot bin.
  static constexpr double kMinModalShare = 0.9;

  std::vector<ScanTable> tables;
  int64_t scans = 0;
  double range_min = 0.0, range_max = 0.0;
  std::set<float> increments;  ///< distinct angle_increment values (floats as published)

  void add(const LaserScan& s);
  const ScanTable& modal() const {
    return *std::max_element(tables.begin(), tables.end(),
                             [](const ScanTable& a, const ScanTable& b) { return a.scans < b.scans; });
  }
};

void AngleTables::add(const LaserScan& s) {
  if (scans == 0) {
    range_min = s.range_min;
    range_max = s.range_max;
  }
  // A NaN would break the set's ordering; such a scan cannot be binned anyway (the pipeline rejects it).
  if (std::isfinite(s.angle_increment)) increments.insert(s.angle_increment);
  // The tightest limits any scan claims.
  range_min = std::max(range_min, static_cast<double>(s.range_min));
  if (s.range_max > 0.0f) range_max = std::min(range_max, static_cast<double>(s.range_max));
  const int64_t index = scans++;
  auto it = std::find_if(tables.begin(), tables.end(), [&](const ScanTable& t) { return t.matches(s); });
  if (it != tables.end())
    ++it->scans;
  else if (tables.size() < kMaxDistinct)
    tables.push_back({s.angle_min, s.angle_increment, s.ranges.size(), 1, index});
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
    // The id is the store key of every boundary trained for this sensor: checked before the bag is read.
    const std::string id = id_.empty() ? preset->name : id_;
    if (Status s = checkBoundaryKeyPart(id, "sensor"); !s) return reportStatus(s.withContext("--id"));
    PathCheck paths;
    // The file written is the one the user then edits (the mount): a rerun must not replace it unasked.
    paths.input("--bag", bag_, InputKind::FileOrBag)
        .output("--out", out_, force_ ? OutputKind::File : OutputKind::NewFile,
                "it may hold a measured mount: give --force to replace it, or a new path");
    if (Status s = paths.check(); !s) return reportStatus(s);
    SensorLogTopics topics;
    topics.scan = topic_;
    topics.scans_only = true;  // the table is all it reads: a damaged /odom or /imu does not stop it
    auto reader = SensorLogReader::open(bag_, topics);
    if (!reader) return reportStatus(reader.status());
    AngleTables t;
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
      t.add(ev.scan);
      progress.update(t.scans + empty_scans);
    }
    progress.finish();
    if (t.scans == 0)
      return reportStatus(Status::badInput(
          bag_ + ": no scans with beams on topic " + topic_ +
          (empty_scans > 0 ? " (" + std::to_string(empty_scans) + " empty ones)" : std::string())));
    const ScanTable& table = t.modal();
    const int64_t differing = t.scans - table.scans;
    if (static_cast<double>(table.scans) < AngleTables::kMinModalShare * static_cast<double>(t.scans))
      return reportStatus(Status::badInput(
          bag_ + ": the angle table varies from scan to scan (the most common, " + table.describe() +
          ", holds " + std::to_string(table.scans) + " of " + std::to_string(t.scans) + " scans; " +
          std::to_string(t.increments.size()) +
          " distinct angle_increment values), so no fixed beam table describes it: scans are binned onto "
          "the preset's table"));
    if (table.count == 0 || !(table.angle_increment != 0.0) || !std::isfinite(table.angle_min) ||
        !std::isfinite(table.angle_increment))
      return reportStatus(Status::badInput(bag_ + ": the scans carry no usable angle table"));
    if (differing > 0) {
      const auto first_other =
          std::find_if(t.tables.begin(), t.tables.end(), [&](const ScanTable& o) { return &o != &table; });
      std::cerr << "warning: " << bag_ << ": " << differing << " of " << t.scans
                << " scans have another table than the " << table.describe() << " written (first: scan "
                << first_other->first_scan << ", " << first_other->describe()
                << "); the runtime counts their beams as faults\n";
    }
    // The preset gives the noise and rate, the bag the table; a table far from the preset's field of view
    // suggests another sensor (a 360-degree preset for a 240-degree scanner, or the reverse).
    const double fov = std::abs(table.angle_increment) * static_cast<double>(table.count);
    const double preset_fov = std::abs(preset->angle_increment) * static_cast<double>(preset->beam_count);
    if (preset_fov > 0.0 && std::abs(fov - preset_fov) > 0.25 * preset_fov)
      std::cerr << "warning: " << bag_ << ": the bag's table spans " << num(fov * 180.0 / M_PI)
                << " deg, the preset " << preset->name << "'s " << num(preset_fov * 180.0 / M_PI)
                << " deg: check that --preset names this sensor (its noise and rate are the preset's)\n";
    std::ostringstream y;
    y << "# Written by `tread sensor init` from " << bag_ << " (" << t.scans << " scans on " << topic_
      << "): the beam table the driver publishes.\n"
      << "# Measure the mount and fill it in (doc/descriptions.md, doc/conventions.md).\n"
      << "preset: " << JsonWriter::quote(preset->name) << "\n"
      << "id: " << JsonWriter::quote(id) << "\n"
      << "angle_min: " << num(table.angle_min) << "\n"
      << "angle_increment: " << num(table.angle_increment) << "\n"
      << "beam_count: " << table.count << "\n";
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
          .field("angle_min", table.angle_min)
          .field("angle_increment", table.angle_increment)
          .field("beam_count", table.count)
          .field("other_table_scans", differing)
          .field("empty_scans", empty_scans)
          .field("range_min", t.range_min)
          .field("range_max", t.range_max)
          .endObject();
      std::cout << j.str() << "\n";
    } else {
      std::cout << "sensor init: " << table.describe() << " (" << table.scans << " of " << t.scans << " scans"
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
