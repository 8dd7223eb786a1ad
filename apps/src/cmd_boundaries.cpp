// tread boundaries list | show | remove: what a boundary store holds (doc/svdd.md, "Boundary store");
// tread boundaries pick: which stored terrain's boundary fits a short drive best (doc/svdd.md, "Picking a
// boundary without a map").
#include <cstdio>
#include <iostream>

#include "BoundaryInputs.hpp"
#include "Command.hpp"
#include "PipelineInputs.hpp"
#include "tread/core/JoinedText.hpp"
#include "tread/core/NumberText.hpp"
#include "tread/features/FeatureConfigFile.hpp"
#include "tread/io/CalibrationFile.hpp"
#include "tread/io/JsonWriter.hpp"
#include "tread/io/OutputPath.hpp"
#include "tread/runtime/BoundaryPicker.hpp"
#include "tread/svdd/Boundary.hpp"
#include "tread/svdd/BoundaryManifest.hpp"
#include "tread/svdd/FeatureScaler.hpp"

namespace tread::app {
namespace {

/// @param versions the combination's stored versions (listed with every boundary).
void manifestJson(JsonWriter& j, const BoundaryManifest& m, const std::string& dir, size_t versions,
                  bool with_cv) {
  j.beginObject().field("robot", m.key.robot).field("sensor", m.key.sensor).field("terrain", m.key.terrain);
  j.field("version_dir", dir).field("versions", versions).field("created", m.created);
  j.field("tool_version", m.tool_version);
  j.field("samples", m.samples_total).field("samples_with_d", m.samples_with_d);
  j.key("sources").beginArray();
  for (const std::string& s : m.sources) j.value(s);
  j.endArray();
  j.field("calibration_hash", m.calibration_hash).field("feature_config_hash", m.feature_config_hash);
  for (BoundaryKind kind : kBoundaryKinds) {
    j.key(boundaryKindName(kind));
    boundaryModelJson(j, m.entry(kind), with_cv);
  }
  j.endObject();
}

void acceptanceJson(JsonWriter& j, const AcceptanceCount& c) {
  j.beginObject().field("beams", c.beams).field("accepted", c.accepted);
  j.field("acceptance", c.acceptance()).field("se", c.standardError()).endObject();
}

/// One table row: terrain, model, beams, accepted, acceptance, SE.
void printAcceptanceRow(const std::string& terrain, const char* model, const AcceptanceCount& c) {
  char line[160];
  std::snprintf(line, sizeof line, "%-20s %-12s %9lld %9lld %10.4f %8.4f\n", terrain.c_str(), model,
                static_cast<long long>(c.beams), static_cast<long long>(c.accepted), c.acceptance(),
                c.standardError());
  std::cout << line;
}

std::string modelLine(const BoundaryModelEntry& e) {
  if (!e.present) return "absent (" + e.absent_reason + ")";
  std::string f, mirrored;
  for (const FeatureScale& s : e.scales) {
    f += (f.empty() ? "" : ",") + s.name;
    if (e.mirror_deviations && FeatureScaler::isFoldedDeviation(s.name))
      mirrored += (mirrored.empty() ? "" : ",") + s.name;
  }
  return "[" + f + "] gamma " + std::to_string(e.gamma) + " nu " + std::to_string(e.nu) + ", " +
         std::to_string(e.support_vectors) + " SVs" + (e.criterion_met ? "" : ", criterion not met") +
         (mirrored.empty() ? "" : ", trained mirrored in [" + mirrored + "]");
}

class BoundariesCommand : public Command {
 public:
  std::string name() const override { return "boundaries"; }
  std::string description() const override {
    return "List, show or remove the boundaries of a boundary store, or pick the one that fits a drive";
  }
  void setup(CLI::App& sub) override {
    sub.require_subcommand(1);
    list_ = sub.add_subcommand("list", "every robot / sensor / terrain combination with a current boundary");
    list_->add_option("--store", store_, "boundary store folder")->required();
    list_->add_flag("--json", json_, "print JSON on stdout");
    show_ = sub.add_subcommand("show", "one boundary's manifest and CV tables");
    addKeyOptions(*show_);
    remove_ = sub.add_subcommand("remove", "remove a combination (every version)");
    addKeyOptions(*remove_);
    pick_ = sub.add_subcommand("pick",
                               "which stored terrain's boundary best accepts the footprint beams of a drive");
    InputOptions which;
    which.robot_required = true;
    pick_in_.addOptions(*pick_, which)->required();
    pick_->add_option("--store", store_, "boundary store folder")->required();
    pick_->add_option("--margin", margin_, "footprint shrink [m] (as tread collect)")->capture_default_str();
    pick_->add_option("--horizon", horizon_, "travel within which a beam must be driven over [m]")
        ->capture_default_str();
    pick_->add_flag("--json", json_, "print JSON on stdout");
  }
  int run(CLI::App&) override {
    if (pick_->parsed()) return runPick();
    auto store = BoundaryStore::open(store_, false);
    if (!store) return reportStatus(store.status());
    if (list_->parsed()) return runList(*store);
    PathCheck paths;  // the descriptions are regular files (io/OutputPath.hpp)
    paths.input("--robot", rs_.robot).input("--sensor", rs_.sensor);
    if (Status s = paths.check(); !s) return reportStatus(s);
    auto rs = loadRobotSensorOptions(rs_);
    if (!rs) return reportStatus(rs.status());
    auto key = boundaryKeyOf(*rs, terrain_);
    if (!key) return reportStatus(key.status());
    if (remove_->parsed()) {
      if (Status s = store->remove(*key); !s) return reportStatus(s);
      if (json_)
        std::cout << JsonWriter().beginObject().field("removed", key->str()).endObject().str() << "\n";
      else
        std::cout << "removed " << key->str() << " from " << store_ << "\n";
      return kExitOk;
    }
    return runShow(*store, *key);
  }

 private:
  void addKeyOptions(CLI::App& s) {
    s.add_option("--store", store_, "boundary store folder")->required();
    rs_.addOptions(s);
    s.add_option("--terrain", terrain_, "terrain name")->required();
    s.add_flag("--json", json_, "print JSON on stdout");
  }
  int runList(const BoundaryStore& store) {
    // Every combination is read before anything is printed: a damaged one is the error, not a list cut
    // off after the combinations before it.
    struct Listed {
      BoundaryKey key;
      std::string dir;
      BoundaryManifest manifest;
      size_t versions = 0;
    };
    std::vector<Listed> listed;
    for (const BoundaryKey& key : store.list()) {
      auto dir = store.currentDir(key);
      if (!dir) return reportStatus(dir.status());
      // Loaded whole, as classify loads it: a listed boundary is one that can be used (its keys, its model
      // files' sizes and CRCs, libsvm's reading of them), not only a manifest that parses.
      auto b = Boundary::load(*dir, key, BoundaryExpectations{});
      if (!b) return reportStatus(b.status());
      listed.push_back({key, *dir, b->manifest(), store.versions(key).size()});
    }
    JsonWriter j;
    j.beginArray();
    for (const Listed& l : listed) {
      if (json_) {
        manifestJson(j, l.manifest, l.dir, l.versions, false);
        continue;
      }
      std::cout << l.key.str() << "  (" << l.versions << " version" << (l.versions == 1 ? "" : "s")
                << ", current " << l.dir << ", " << l.manifest.created << ")\n";
      for (BoundaryKind kind : kBoundaryKinds)
        std::cout << "  " << boundaryKindName(kind) << ": " << modelLine(l.manifest.entry(kind)) << "\n";
    }
    j.endArray();
    if (json_) std::cout << j.str() << "\n";
    return kExitOk;
  }
  int runShow(const BoundaryStore& store, const BoundaryKey& key) {
    auto dir = store.currentDir(key);
    if (!dir) return reportStatus(dir.status());
    // Loaded whole (model files, keys), but not against the sensor's beam table: a boundary of another
    // table is what a user runs show to look at.
    auto b = Boundary::load(*dir, key, BoundaryExpectations{});
    if (!b) return reportStatus(b.status());
    const BoundaryManifest& m = b->manifest();
    if (json_) {
      JsonWriter j;
      manifestJson(j, m, *dir, store.versions(key).size(), true);
      std::cout << j.str() << "\n";
      return kExitOk;
    }
    std::cout << key.str() << ": " << *dir << "\n  created " << m.created << " by tread " << m.tool_version
              << "\n  " << m.samples_total << " samples (" << m.samples_with_d << " with d) from "
              << m.sources.size() << " source(s)\n";
    for (BoundaryKind kind : kBoundaryKinds) {
      std::cout << boundaryKindName(kind) << ": " << modelLine(m.entry(kind)) << "\n";
      const BoundaryModelEntry& e = m.entry(kind);
      if (e.present) std::cout << formatCvTable(e.cv, e.gamma, e.nu);
    }
    return kExitOk;
  }

  int runPick() {
    if (!(margin_ >= 0.0 && margin_ < 1.0))
      return reportStatus(Status::badInput("--margin: must lie in [0, 1) m"));
    if (!(horizon_ > 0.0 && horizon_ <= 1000.0))
      return reportStatus(Status::badInput("--horizon: must lie in (0, 1000] m"));
    PathCheck paths;
    pick_in_.addTo(paths);
    paths.input("--store", store_, InputKind::Folder);
    if (Status s = paths.check(); !s) return reportStatus(s);
    auto loaded = loadInputs(pick_in_, "boundaries pick", true);
    if (!loaded) return reportStatus(loaded.status());
    if (Status s = checkRobotFiles(paths, pick_in_, *loaded); !s) return reportStatus(s);
    auto store = BoundaryStore::open(store_, false);
    if (!store) return reportStatus(store.status());
    auto boundaries = loadPickBoundaries(*store, *loaded);
    if (!boundaries) return reportStatus(boundaries.status());
    auto replay = openBagReplay(pick_in_.bag, pick_in_.topics());
    if (!replay) return reportStatus(replay.status());
    auto pipeline = makePipeline(*loaded);
    FootprintCollectorConfig cfg;
    cfg.footprint = loaded->robot->footprint;
    cfg.margin = margin_;
    cfg.horizon = horizon_;
    auto drive = collectFootprintBeams(**replay, *pipeline, cfg);
    if (!drive) return reportStatus(drive.status());
    BoundaryPickParams params;
    BoundaryPicker picker(std::move(*boundaries), params);
    picker.addSamples(drive->samples);
    printPick(picker.result(), *drive, params);
    return kExitOk;
  }

  /// Every current boundary of the run's robot and sensor, checked against the run's beam table and feature
  /// configuration as tread classify checks them.
  Expected<std::vector<Boundary>> loadPickBoundaries(const BoundaryStore& store,
                                                     const LoadedInputs& in) const {
    BoundaryExpectations expect;
    expect.beam_count = in.sensor.beamCount();
    expect.angle_min = in.sensor.angleMin();
    expect.angle_increment = in.sensor.angleIncrement();
    expect.feature_config_hash = featureConfigHash(in.config.features);
    expect.calibration_hash = in.calibration ? calibrationHash(*in.calibration) : "";
    expect.warn = [](const std::string& w) { std::cerr << "warning: " << w << "\n"; };
    std::vector<Boundary> out;
    for (const BoundaryKey& key : store.list()) {
      if (key.robot != in.robot->name || key.sensor != in.sensor.id()) continue;
      auto dir = store.currentDir(key);
      if (!dir) return dir.status();
      auto b = Boundary::load(*dir, key, expect);
      if (!b) return b.status();
      out.push_back(std::move(*b));
    }
    if (out.empty())
      return Status::badInput(store.root() + ": holds no boundary for robot '" + in.robot->name +
                              "' and sensor '" + in.sensor.id() + "': train one with tread train");
    return out;
  }

  void printPick(const BoundaryPick& pick, const FootprintDrive& drive,
                 const BoundaryPickParams& params) const {
    const int64_t with_d = drive.stats.samples_with_d;
    if (json_) {
      JsonWriter j;
      j.beginObject().field("bag", pick_in_.bag).field("footprint_beams", pick.footprint_beams);
      j.field("footprint_beams_with_d", with_d).field("distance", drive.stats.distance);
      j.field("min_beams", params.min_beams).field("noise_se", params.noise_se);
      j.field("too_short", pick.too_short).key("pick");
      if (pick.pick)
        j.value(pick.fits[*pick.pick].terrain);
      else
        j.null();
      j.key("within_noise").beginArray();
      for (size_t i : pick.within_noise) j.value(pick.fits[i].terrain);
      j.endArray().field("volume_kind", pick.volume_kind).key("terrains").beginArray();
      for (const TerrainFit& f : pick.fits) {
        j.beginObject().field("terrain", f.terrain).field("volume", f.volume).key("moving");
        acceptanceJson(j, f.moving);
        j.key("single_scan");
        acceptanceJson(j, f.single_scan);
        j.key("auto");
        acceptanceJson(j, f.total);
        j.endObject();
      }
      j.endArray().endObject();
      std::cout << j.str() << "\n";
      return;
    }
    char summary[96];
    std::snprintf(summary, sizeof summary, "%.2f m driven", drive.stats.distance);
    std::cout << "boundaries pick: " << pick.footprint_beams << " footprint beams (" << with_d << " with d), "
              << summary << ", " << pick_in_.bag << "\n";
    char head[160];
    std::snprintf(head, sizeof head, "%-20s %-12s %9s %9s %10s %8s\n", "terrain", "model", "beams",
                  "accepted", "acceptance", "SE");
    std::cout << head;
    for (const TerrainFit& f : pick.fits) {
      printAcceptanceRow(f.terrain, "moving", f.moving);
      printAcceptanceRow(f.terrain, "single_scan", f.single_scan);
      printAcceptanceRow(f.terrain, "auto", f.total);
    }
    const std::string tied = joinedText(pick.within_noise, ", ",
                                        [&](size_t i) -> const std::string& { return pick.fits[i].terrain; });
    if (pick.too_short) {
      std::cout << "pick: none: the drive is too short to decide (" << pick.footprint_beams
                << " footprint beams, fewer than " << params.min_beams << "); drive longer\n";
      return;
    }
    if (!pick.pick) {
      std::cout << "pick: none: no stored boundary decided any footprint beam\n";
      return;
    }
    const TerrainFit& best = pick.fits[*pick.pick];
    char line[200];
    std::snprintf(line, sizeof line, "pick: %s (accepts %.4f +- %.4f of the footprint beams)",
                  best.terrain.c_str(), best.total.acceptance(), best.total.standardError());
    std::cout << line;
    if (pick.within_noise.size() > 1 && !pick.volume_kind.empty())
      std::cout << "; within " << messageText(params.noise_se) << " SE of the highest acceptance: " << tied
                << ", so the tightest of them (" << pick.volume_kind << " accepted volume "
                << messageText(best.volume) << ")";
    else if (pick.within_noise.size() > 1)
      std::cout << "; within " << messageText(params.noise_se) << " SE: " << tied
                << ", whose volumes are not comparable (different features): the highest acceptance";
    else if (pick.fits.size() == 1)
      std::cout << "; the only boundary of this robot and sensor in the store, so nothing to compare with";
    else
      std::cout << "; every other boundary accepts less, by more than " << messageText(params.noise_se)
                << " SE";
    std::cout << "\n";
  }

  CLI::App* list_ = nullptr;
  CLI::App* show_ = nullptr;
  CLI::App* remove_ = nullptr;
  CLI::App* pick_ = nullptr;
  std::string store_, terrain_;
  RobotSensorOptions rs_;
  PipelineInputs pick_in_;
  double margin_ = 0.02, horizon_ = 3.0;
  bool json_ = false;
};

const bool boundaries_registered = registerCommand([] { return std::make_unique<BoundariesCommand>(); });

}  // namespace
}  // namespace tread::app
