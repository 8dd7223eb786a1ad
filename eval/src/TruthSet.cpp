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

bool TruthSet::index() {
  by_stamp.clear();
  for (size_t k = 0; k < scans.size(); ++k)
    if (!by_stamp.emplace(scans[k].stamp_ns, static_cast<int>(k)).second) return false;
  return true;
}

}  // namespace tread
