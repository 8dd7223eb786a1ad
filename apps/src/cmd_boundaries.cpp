// tread boundaries list | show | remove: what a boundary store holds (doc/svdd.md, "Boundary store").
#include <iostream>

#include "BoundaryInputs.hpp"
#include "Command.hpp"
#include "tread/io/JsonWriter.hpp"
#include "tread/io/OutputPath.hpp"
#include "tread/svdd/BoundaryManifest.hpp"

namespace tread::app {
namespace {

std::string manifestPath(const std::string& dir) {
  return dir + "/boundary.yaml";
}

void modelJson(JsonWriter& j, const BoundaryModelEntry& e, bool with_cv) {
  j.beginObject().field("present", e.present).field("samples_available", e.samples_available);
  if (!e.present) {
    j.field("absent_reason", e.absent_reason).endObject();
    return;
  }
  j.key("features").beginArray();
  for (const FeatureScale& s : e.scales) j.value(s.name);
  j.endArray();
  j.field("gamma", e.gamma).field("nu", e.nu).field("radius_squared", e.radius_squared);
  j.field("support_vectors", e.support_vectors).field("samples_used", e.samples_used);
  j.field("criterion_met", e.criterion_met);
  if (with_cv) {
    j.key("cv").beginArray();
    for (const SvddCvCell& c : e.cv) {
      j.beginObject().field("gamma", c.gamma).field("nu", c.nu).field("acceptance", c.acceptance);
      j.field("heldout", c.heldout).field("volume", c.volume).field("volume_se", c.volume_se);
      j.field("folds", c.folds_evaluated).field("accepts_face", c.accepts_face);
      j.field("support_vectors", c.support_vectors);
      j.field("eligible", c.eligible).endObject();
    }
    j.endArray();
  }
  j.endObject();
}

void manifestJson(JsonWriter& j, const BoundaryManifest& m, const std::string& dir, bool with_cv) {
  j.beginObject().field("robot", m.key.robot).field("sensor", m.key.sensor).field("terrain", m.key.terrain);
  j.field("version_dir", dir).field("created", m.created).field("tool_version", m.tool_version);
  j.field("samples", m.samples_total).field("samples_with_d", m.samples_with_d);
  j.field("calibration_hash", m.calibration_hash).field("feature_config_hash", m.feature_config_hash);
  for (BoundaryKind kind : kBoundaryKinds) {
    j.key(boundaryKindName(kind));
    modelJson(j, m.entry(kind), with_cv);
  }
  j.endObject();
}

std::string modelLine(const BoundaryModelEntry& e) {
  if (!e.present) return "absent (" + e.absent_reason + ")";
  std::string f;
  for (const FeatureScale& s : e.scales) f += (f.empty() ? "" : ",") + s.name;
  return "[" + f + "] gamma " + std::to_string(e.gamma) + " nu " + std::to_string(e.nu) + ", " +
         std::to_string(e.support_vectors) + " SVs" + (e.criterion_met ? "" : ", criterion not met");
}

class BoundariesCommand : public Command {
 public:
  std::string name() const override { return "boundaries"; }
  std::string description() const override {
    return "List, show or remove the boundaries of a boundary store";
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
  }
  int run(CLI::App&) override {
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
    JsonWriter j;
    j.beginArray();
    for (const BoundaryKey& key : store.list()) {
      auto dir = store.currentDir(key);
      auto m = dir ? readBoundaryManifest(manifestPath(*dir)) : Expected<BoundaryManifest>(dir.status());
      if (!m) return reportStatus(m.status());
      const size_t versions = store.versions(key).size();
      if (json_) {
        manifestJson(j, *m, *dir, false);
        continue;
      }
      std::cout << key.str() << "  (" << versions << " version" << (versions == 1 ? "" : "s") << ", current "
                << *dir << ", " << m->created << ")\n";
      for (BoundaryKind kind : kBoundaryKinds)
        std::cout << "  " << boundaryKindName(kind) << ": " << modelLine(m->entry(kind)) << "\n";
    }
    j.endArray();
    if (json_) std::cout << j.str() << "\n";
    return kExitOk;
  }
  int runShow(const BoundaryStore& store, const BoundaryKey& key) {
    auto dir = store.currentDir(key);
    if (!dir) return reportStatus(dir.status());
    auto m = readBoundaryManifest(manifestPath(*dir));
    if (!m) return reportStatus(m.status());
    if (json_) {
      JsonWriter j;
      manifestJson(j, *m, *dir, true);
      std::cout << j.str() << "\n";
      return kExitOk;
    }
    std::cout << key.str() << ": " << *dir << "\n  created " << m->created << " by tread " << m->tool_version
              << "\n  " << m->samples_total << " samples (" << m->samples_with_d << " with d) from "
              << m->sources.size() << " source(s)\n";
    for (BoundaryKind kind : kBoundaryKinds) {
      std::cout << boundaryKindName(kind) << ": " << modelLine(m->entry(kind)) << "\n";
      const BoundaryModelEntry& e = m->entry(kind);
      if (e.present) std::cout << formatCvTable(e.cv, e.gamma, e.nu);
    }
    return kExitOk;
  }

  CLI::App* list_ = nullptr;
  CLI::App* show_ = nullptr;
  CLI::App* remove_ = nullptr;
  std::string store_, terrain_;
  RobotSensorOptions rs_;
  bool json_ = false;
};

const bool registered = registerCommand([] { return std::make_unique<BoundariesCommand>(); });

}  // namespace
}  // namespace tread::app
