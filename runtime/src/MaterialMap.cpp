#include "tread/runtime/MaterialMap.hpp"

#include "tread/core/Polygon.hpp"
#include "tread/runtime/FixedMaterialSource.hpp"
#include "tread/svdd/BoundaryStore.hpp"
#include "tread/yaml/YamlMapReader.hpp"

namespace tread {
namespace {

// Polygon corners further out than this are a typo (odometry frames of one drive span kilometres at most).
constexpr double kMaxCoordinate = 1e6;
constexpr size_t kMaxMaterials = 256;  // Sample::material is a uint8

/// Reads one `{name, frame, polygon}` entry into the map. @return the reader's first error.
Status readRegion(const YAML::Node& node, const std::string& path, size_t i, MaterialMap& map) {
  YamlMapReader r(node, path, "materials[" + std::to_string(i) + "]");
  const std::string name = r.requireString("name");
  r.getChoice("frame", "odom", {"odom"});
  if (!r.has("polygon")) r.fail("polygon", "is missing");
  std::vector<Eigen::Vector2d> poly;
  for (const auto& t : r.getDoubleTuples("polygon", 2, closedRange(-kMaxCoordinate, kMaxCoordinate)))
    poly.emplace_back(t[0], t[1]);
  if (r.status().isOk()) {
    if (poly.size() < 3)
      r.fail("polygon", "must list at least three [x, y] points (has " + std::to_string(poly.size()) + ")");
    else if (const std::string why = simplePolygonProblem(poly); !why.empty())
      r.fail("polygon", why + ": a material region must be a simple polygon");
    // The name is the boundary store's terrain key: one that cannot be a key would never find its boundary.
    else if (Status s = checkBoundaryKeyPart(name, "material"); !s)
      r.fail("name", s.message());
  }
  if (Status s = r.finish(); !s) return s;
  map.add(name, std::move(poly));
  if (map.names().size() > kMaxMaterials) {
    r.fail("name", "is material number 257: at most 256 materials");
    return r.status();
  }
  return Status::ok();
}

}  // namespace

Expected<MaterialMap> MaterialMap::load(const std::string& path) {
  auto doc = loadYamlFile(path);
  if (!doc) return doc.status();
  YamlMapReader r(*doc, path);
  MaterialMap map;
  const std::string def = r.getString("default", "");
  YAML::Node mats = r.child("materials");
  if (!mats || !mats.IsSequence() || mats.size() == 0) {
    r.fail("materials", "must be a non-empty list of {name, frame: odom, polygon: [[x, y], ...]}");
    return r.status();
  }
  if (Status s = r.finish(); !s) return s;
  for (size_t i = 0; i < mats.size(); ++i)
    if (Status s = readRegion(mats[i], path, i, map); !s) return s;
  if (!def.empty()) map.setDefault(def);
  return map;
}

int MaterialMap::indexOf(const std::string& name) {
  for (size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return static_cast<int>(i);
  names_.push_back(name);
  return static_cast<int>(names_.size()) - 1;
}

int MaterialMap::add(const std::string& name, std::vector<Eigen::Vector2d> polygon) {
  const int m = indexOf(name);
  regions_.push_back({m, std::move(polygon)});
  return m;
}

void MaterialMap::setDefault(const std::string& name) {
  default_ = indexOf(name);
}

MaterialEstimate MaterialMap::materialAt(double x, double y) const {
  // Later polygons win: search from the back.
  for (auto it = regions_.rbegin(); it != regions_.rend(); ++it)
    if (polygonContains(it->polygon, {x, y})) return {it->material, 1.0f};
  return {default_.value_or(-1), 1.0f};
}

Expected<std::shared_ptr<const MaterialSource>> loadMaterialSource(const std::string& terrain,
                                                                   const std::string& material_map_path) {
  if (terrain.empty() == material_map_path.empty())
    return Status::badInput("give exactly one of --terrain NAME and --material-map MAP.yaml");
  if (!terrain.empty())
    return std::shared_ptr<const MaterialSource>(std::make_shared<FixedMaterialSource>(terrain));
  auto map = MaterialMap::load(material_map_path);
  if (!map) return map.status();
  return std::shared_ptr<const MaterialSource>(std::make_shared<MaterialMap>(std::move(*map)));
}

}  // namespace tread
