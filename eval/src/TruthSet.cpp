#include "tread/eval/TruthSet.hpp"

namespace tread {

int TruthSet::find(int64_t stamp_ns) const {
  auto it = by_stamp.find(stamp_ns);
  return it == by_stamp.end() ? -1 : it->second;
}

std::string TruthSet::typeName(int type) const {
  auto it = type_names.find(type);
  return it == type_names.end() ? "type " + std::to_string(type) : it->second;
}

std::string TruthSet::scanName(size_t k) const {
  const TruthScan& s = scans.at(k);
  std::string name = "truth scan " + std::to_string(k) + " (stamp " + std::to_string(s.stamp_ns);
  if (s.frame >= 0 && static_cast<size_t>(s.frame) < frame_files.size())
    name += ", frame " + frame_files[static_cast<size_t>(s.frame)];
  return name + ")";
}

bool TruthSet::index(std::string* repeated) {
  by_stamp.clear();
  for (size_t k = 0; k < scans.size(); ++k) {
    const auto [it, added] = by_stamp.emplace(scans[k].stamp_ns, static_cast<int>(k));
    if (!added) {
      if (repeated) *repeated = scanName(static_cast<size_t>(it->second)) + " and " + scanName(k);
      return false;
    }
  }
  return true;
}

}  // namespace tread
