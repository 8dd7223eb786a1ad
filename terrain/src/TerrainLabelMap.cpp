#include "tread/terrain/TerrainLabelMap.hpp"

#include <array>

#include "tread/yaml/YamlMapReader.hpp"

namespace tread {
namespace {

constexpr std::array<const char*, kTerrainClassCount + 1> kKeys{"street", "grass", "dirt", "other", "none"};
constexpr int kMaxLabelId = 65535;

std::optional<TerrainClass> classOfKey(size_t key) {
  return key < kTerrainClassCount ? std::optional<TerrainClass>(static_cast<TerrainClass>(key))
                                  : std::nullopt;
}

}  // namespace

const TerrainLabelMap& TerrainLabelMap::semanticKitti() {
  static const TerrainLabelMap map = [] {
    TerrainLabelMap m;
    m.dataset_ = "semantickitti";
    m.source_ = "built-in SemanticKITTI";
    const std::array<std::vector<uint32_t>, kTerrainClassCount + 1> ids{
        std::vector<uint32_t>{40, 44, 48, 60}, std::vector<uint32_t>{72}, std::vector<uint32_t>{},
        std::vector<uint32_t>{10, 11, 13, 15, 16, 18,  20,  30,  31,  32,  49,  50,  51, 52,
                              70, 71, 80, 81, 99, 252, 253, 254, 255, 256, 257, 258, 259},
        std::vector<uint32_t>{0, 1}};
    for (size_t k = 0; k < ids.size(); ++k)
      for (const uint32_t id : ids[k]) m.classes_[id] = classOfKey(k);
    return m;
  }();
  return map;
}

Expected<TerrainLabelMap> TerrainLabelMap::load(const std::string& path) {
  auto node = loadYamlFile(path);
  if (!node) return node.status();
  YamlMapReader r(*node, path);
  if (!r.status().isOk()) return r.status();
  TerrainLabelMap m;
  m.source_ = path;
  m.dataset_ = r.getString("dataset", "");
  bool any_class = false;
  for (size_t k = 0; k < kKeys.size(); ++k) {
    for (const int v : r.getInts(kKeys[k], 0, kMaxLabelId)) {
      const auto id = static_cast<uint32_t>(v);
      if (!m.classes_.emplace(id, classOfKey(k)).second) {
        r.fail(kKeys[k], "label id " + std::to_string(id) + " is listed twice");
        break;
      }
      any_class = any_class || k < kTerrainClassCount;
    }
  }
  if (Status s = r.finish(); !s) return s;
  if (!any_class)
    return Status::badInput(path + ": no label id has a terrain class (street, grass, dirt, other)");
  return m;
}

Expected<std::optional<TerrainClass>> TerrainLabelMap::classOf(uint32_t label) const {
  const uint32_t id = label & 0xFFFFu;
  const auto it = classes_.find(id);
  if (it == classes_.end())
    return Status::badInput("label " + std::to_string(id) + " is not a class of " + source_);
  return it->second;
}

Expected<std::vector<std::optional<TerrainClass>>> TerrainLabelMap::classesOf(std::span<const int32_t> labels,
                                                                              const std::string& file) const {
  std::vector<std::optional<TerrainClass>> out(labels.size());
  for (size_t i = 0; i < labels.size(); ++i) {
    auto c = classOf(static_cast<uint32_t>(labels[i]));
    if (!c) return Status::badInput(file + ": point " + std::to_string(i) + ": " + c.status().message());
    out[i] = *c;
  }
  return out;
}

std::vector<uint32_t> TerrainLabelMap::idsOf(std::optional<TerrainClass> c) const {
  std::vector<uint32_t> out;
  for (const auto& [id, cls] : classes_)
    if (cls == c) out.push_back(id);
  return out;
}

}  // namespace tread
