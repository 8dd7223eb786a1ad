#include "tread/eval/TruthLoader.hpp"

#include <filesystem>
#include <limits>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "tread/eval/DatasetScanLines.hpp"
#include "tread/io/BeamTableFile.hpp"
#include "tread/io/PointDatasets.hpp"
#include "tread/yaml/YamlMapReader.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

fs::path truthDir(const std::string& dir) {
  const fs::path d(dir);
  if (fs::exists(d / "labels.tbt")) return d;
  return d / "truth";
}

// Obstacle types and materials are u8 columns of labels.tbt: a name for a larger id could never be used.
constexpr int kMaxNamedId = 255;

Status badInputAt(const std::string& file, const YAML::Node& at, const std::string& message) {
  const int line = at.Mark().line;
  return Status::badInput(file + ": " + (line >= 0 ? "line " + std::to_string(line + 1) + ": " : "") +
                          message);
}

// `obstacle_types` / `materials` of classes.yaml name ids either as a list (index = id; an entry may also be
// a map {id, name}) or as a map {id: name} or {name: id}.
Status readNames(YamlMapReader& r, const std::string& key, std::map<int, std::string>& names) {
  const YAML::Node types = r.child(key);
  if (!types || !r.status().isOk()) return r.status();
  const std::string& file = r.file();
  const std::string where = r.path(key);
  if (types.IsSequence()) {
    for (size_t i = 0; i < types.size(); ++i) {
      const YAML::Node e = types[i];
      const std::string entry = where + "[" + std::to_string(i) + "]";
      if (e.IsScalar()) {
        names[static_cast<int>(i)] = e.Scalar();
      } else if (e.IsMap()) {
        YamlMapReader er(e, file, entry);
        if (!er.has("id")) er.fail("id", "is missing");
        if (!er.has("name")) er.fail("name", "is missing");
        const int id = er.getInt("id", 0, 0, kMaxNamedId);
        const std::string name = er.getString("name", "");
        if (Status s = er.finish(); !s.isOk()) return s;
        names[id] = name;
      } else {
        return badInputAt(file, e, "key '" + entry + "' must be a name or a map {id, name}");
      }
    }
    return Status::ok();
  }
  if (!types.IsMap())
    return badInputAt(file, types, "key '" + where + "' must be a list of names or a map {id: name}");
  YamlMapReader mr(types, file, where);
  for (const auto& kv : types) {
    if (!kv.first.IsScalar())
      return badInputAt(file, kv.first, "keys of '" + where + "' must be ids or names, not lists or maps");
    const std::string k = kv.first.Scalar();
    int id = 0;
    if (YAML::convert<int>::decode(kv.first, id)) {  // {id: name}
      if (id < 0 || id > kMaxNamedId) mr.fail(k, "is not an id in [0, " + std::to_string(kMaxNamedId) + "]");
      const std::string name = mr.getString(k, "");
      if (!mr.status().isOk()) return mr.status();
      names[id] = name;
    } else {  // {name: id}
      id = mr.getInt(k, 0, 0, kMaxNamedId);
      if (!mr.status().isOk()) return mr.status();
      names[id] = k;
    }
  }
  return Status::ok();
}

// classes.yaml as the simulator writes it (doc/simulator.md): `classes` (names of the truth classes 0-2),
// `obstacle_types`, `materials`; strict, like every YAML the toolkit reads.
Status readClassesYaml(const fs::path& file, TruthSet& t) {
  auto root = loadYamlFile(file.string());
  if (!root) return root.status();
  YamlMapReader r(*root, file.string());
  (void)r.getStrings("classes");
  if (Status s = readNames(r, "obstacle_types", t.type_names); !s.isOk()) return s;
  if (Status s = readNames(r, "materials", t.material_names); !s.isOk()) return s;
  return r.finish();
}

/// Every obstacle type and material the truth uses is named in classes.yaml, once: a table per type or
/// material under names that are not the truth's would score the wrong things.
Status checkIdsAreNamed(const TruthSet& t, const std::string& labels, const std::string& classes) {
  for (const auto* names : {&t.type_names, &t.material_names}) {
    std::set<std::string> seen;
    for (const auto& [id, name] : *names)
      if (!seen.insert(name).second)
        return Status::badInput(classes + ": the name '" + name + "' is given to two ids");
  }
  for (size_t k = 0; k < t.scans.size(); ++k) {
    const TruthScan& s = t.scans[k];
    for (size_t i = 0; i < s.type.size(); ++i) {
      if (s.type[i] != 0 && !t.type_names.count(s.type[i]))
        return Status::badInput(labels + ": scan " + std::to_string(k) + " beam " + std::to_string(i) +
                                ": obstacle_type " + std::to_string(s.type[i]) + " has no name in " +
                                classes);
      if (!t.material_names.empty() && s.material[i] != 0 && !t.material_names.count(s.material[i]))
        return Status::badInput(labels + ": scan " + std::to_string(k) + " beam " + std::to_string(i) +
                                ": material " + std::to_string(s.material[i]) + " has no name in " + classes);
    }
  }
  return Status::ok();
}

}  // namespace

bool isSimTruthFolder(const std::string& dir) {
  return fs::exists(truthDir(dir) / "labels.tbt");
}

Expected<TruthSet> loadSimTruth(const std::string& dir) {
  const fs::path td = truthDir(dir);
  const std::string file = (td / "labels.tbt").string();
  auto table = readBeamTable(file);
  if (!table) return table.status();
  const BeamTableHeader& h = table->header;
  if (h.kind != "truth")
    return Status::badInput(file + ": beam table of kind '" + h.kind + "', expected 'truth'");
  const int c_cls = h.columnIndex("class");
  const int c_type = h.columnIndex("obstacle_type");
  // Height bins use the obstacle's nominal height (a box's 4 cm, a stair's depth) when the simulator gives
  // it: a hit on a box's side or beside it has a smaller hit height but belongs to the 4 cm obstacle.
  const int c_height =
      h.columnIndex("obstacle_height") >= 0 ? h.columnIndex("obstacle_height") : h.columnIndex("height");
  const int c_own_height = h.columnIndex("height");
  const int c_material = h.columnIndex("material");
  if (c_cls < 0) return Status::badInput(file + ": no column 'class'");
  TruthSet t;
  t.source = td.string();
  t.beam_count = h.beam_count;
  t.scans.resize(table->records.size());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (size_t k = 0; k < table->records.size(); ++k) {
    const auto& r = table->records[k];
    TruthScan& s = t.scans[k];
    s.stamp_ns = r.stamp_ns;
    const auto nb = static_cast<size_t>(h.beam_count);
    s.cls.resize(nb);
    s.type.assign(nb, 0);
    s.material.assign(nb, 0);
    s.height.assign(nb, nan);
    if (c_own_height >= 0) s.own_height = r.columns[static_cast<size_t>(c_own_height)];
    for (size_t i = 0; i < nb; ++i) {
      if (c_material >= 0)
        s.material[i] = static_cast<uint8_t>(r.columns[static_cast<size_t>(c_material)][i]);
      const float c = r.columns[static_cast<size_t>(c_cls)][i];
      if (c > 2.0f)
        return Status::badInput(file + ": scan " + std::to_string(k) + " beam " + std::to_string(i) +
                                ": class " + std::to_string(static_cast<int>(c)) + " is not 0, 1 or 2");
      s.cls[i] = static_cast<uint8_t>(c);
      if (c_type >= 0) s.type[i] = static_cast<uint8_t>(r.columns[static_cast<size_t>(c_type)][i]);
      if (c_height >= 0) s.height[i] = r.columns[static_cast<size_t>(c_height)][i];
    }
  }
  t.by_stamp = std::move(table->by_stamp);
  if (fs::exists(td / "classes.yaml")) {
    if (Status s = readClassesYaml(td / "classes.yaml", t); !s.isOk()) return s;
    if (Status s = checkIdsAreNamed(t, file, (td / "classes.yaml").string()); !s.isOk()) return s;
  }
  return t;
}

Expected<TruthSet> loadDatasetTruth(const std::string& dir, const LabelMap& map) {
  auto ds = DatasetScanLines::open(dir, map.dataset());
  if (!ds) return ds.status();
  TruthSet t;
  t.source = dir;
  t.dataset = true;
  t.beam_count = ds->grid().beamCount();
  t.type_names = map.obstacleTypeNames();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (size_t k = 0; k < ds->frames().size(); ++k) {
    const DatasetFrameFile& f = ds->frames()[k];
    if (f.label.empty()) continue;  // unlabelled frames are not truth
    DatasetFrameFaults faults;
    auto lines = ds->read(k, true, &faults);
    if (!lines) return lines.status();
    t.labelled_off_the_lines += faults.labelled_off_the_lines;
    t.frame_files.push_back(f.bin);
    for (const DatasetScanLine& l : *lines) {
      TruthScan s;
      s.stamp_ns = l.stamp_ns;
      s.frame = static_cast<int>(t.frame_files.size()) - 1;
      const auto nb = l.valid.size();
      s.cls.assign(nb, static_cast<uint8_t>(TruthLabel::Ignored));
      s.type.assign(nb, 0);
      s.material.assign(nb, 0);
      s.height.assign(nb, nan);
      const auto classOf = [&](int32_t label) -> Expected<TruthLabel> {
        const auto cls = map.classify(label);
        if (!cls)
          return Status::badInput(f.label + ": class " + std::to_string(label) + " has no entry in " +
                                  map.file());
        return *cls;
      };
      for (size_t i = 0; i < nb; ++i) {
        if (!l.valid[i] || l.label[i] == DatasetScanLine::kNoLabel) continue;
        const auto cls = classOf(l.label[i]);
        if (!cls) return cls.status();
        s.cls[i] = static_cast<uint8_t>(*cls);
        s.type[i] = map.obstacleType(l.label[i]);
      }
      for (const int32_t label : l.lost_label) {
        const auto cls = classOf(label);
        if (!cls) return cls.status();
        if (*cls != TruthLabel::Ignored)
          s.lost.push_back({static_cast<uint8_t>(*cls), static_cast<uint8_t>(map.obstacleType(label))});
      }
      t.scans.push_back(std::move(s));
    }
  }
  if (t.scans.empty()) return Status::badInput(dir + ": no labelled frames");
  if (std::string repeated; !t.index(&repeated))
    return Status::badInput(dir + ": two frames share a timestamp: " + repeated);
  return t;
}

bool isPointLayout(const std::map<std::string, std::string>& meta) {
  const auto it = meta.find("layout");
  return it != meta.end() && it->second == "points";
}

Expected<TruthSet> loadDatasetPointTruth(const std::string& dir, const LabelMap& map,
                                         const std::string& frame_points) {
  if (map.dataset() != "semantickitti")
    return Status::badInput(map.file() + ": per-point predictions are scored on semantickitti folders only");
  auto ds = DatasetScanLines::open(dir, map.dataset());
  if (!ds) return ds.status();
  // stamp -> point count, as the predictions saw the frames.
  std::map<int64_t, long long> counts;
  std::stringstream list(frame_points);
  std::string item;
  while (std::getline(list, item, ',')) {
    const size_t colon = item.find(':');
    try {
      if (colon == std::string::npos) throw std::invalid_argument(item);
      counts[std::stoll(item.substr(0, colon))] = std::stoll(item.substr(colon + 1));
    } catch (const std::exception&) {
      return Status::badInput(dir + ": the predictions' frames entry '" + item + "' is not stamp:points");
    }
  }
  TruthSet t;
  t.source = dir;
  t.dataset = true;
  t.beam_count = kPointsPerRecord;
  t.point_records = true;
  t.type_names = map.obstacleTypeNames();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (const DatasetFrameFile& f : ds->frames()) {
    if (f.label.empty()) continue;
    auto frame = readKittiScan(f.bin);
    if (!frame) return frame.status();
    if (Status s = readSemanticKittiLabels(f.label, *frame); !s) return s;
    const size_t n = frame->points.size();
    const auto it = counts.find(f.stamp_ns);
    if (it != counts.end() && it->second != static_cast<long long>(n))
      return Status::badInput(dir + ": frame " + f.bin + " has " + std::to_string(n) +
                              " points, the predictions " + std::to_string(it->second));
    const size_t records = (n + kPointsPerRecord - 1) / kPointsPerRecord;
    t.frame_files.push_back(f.bin);
    for (size_t r = 0; r < records; ++r) {
      TruthScan s;
      s.stamp_ns = f.stamp_ns + static_cast<int64_t>(r);
      s.frame = static_cast<int>(t.frame_files.size()) - 1;
      s.cls.assign(kPointsPerRecord, static_cast<uint8_t>(TruthLabel::Ignored));
      s.type.assign(kPointsPerRecord, 0);
      s.material.assign(kPointsPerRecord, 0);
      s.height.assign(kPointsPerRecord, nan);
      for (size_t b = 0; b < kPointsPerRecord && r * kPointsPerRecord + b < n; ++b) {
        const int32_t id = frame->labels[r * kPointsPerRecord + b];
        const auto cls = map.classify(id);
        if (!cls)
          return Status::badInput(map.file() + ": no entry for class " + std::to_string(id) + " found in " +
                                  f.label);
        s.cls[b] = static_cast<uint8_t>(*cls);
        s.type[b] = map.obstacleType(id);
      }
      t.scans.push_back(std::move(s));
    }
  }
  if (t.scans.empty()) return Status::badInput(dir + ": no labelled frames");
  if (std::string repeated; !t.index(&repeated))
    return Status::badInput(dir + ": two frames share a timestamp: " + repeated);
  return t;
}

}  // namespace tread
