#include "tread/runtime/RunBoundaries.hpp"

#include <algorithm>

#include "tread/core/JoinedText.hpp"
#include "tread/svdd/BoundaryTightness.hpp"

namespace tread {

Expected<RunBoundaries> loadRunBoundaries(const BoundaryStore& store, const std::string& robot,
                                          const std::string& sensor,
                                          const std::vector<std::string>& materials,
                                          const BoundaryExpectations& expect,
                                          bool no_material_needs_fallback) {
  RunBoundaries run;
  std::vector<BoundaryKey> stored;
  for (const BoundaryKey& k : store.list())
    if (k.robot == robot && k.sensor == sensor) stored.push_back(k);
  const std::string asked = joinedText(materials);
  if (stored.empty())
    return Status::badInput(store.root() + ": holds no boundary for robot '" + robot + "' and sensor '" +
                            sensor + "' (needed for terrain " + asked + "): train one with tread train");
  for (const std::string& material : materials) {
    const BoundaryKey key{robot, sensor, material};
    auto dir = store.currentDir(key);
    // A damaged pointer is an error of the store, not a terrain without a boundary.
    if (!dir && dir.status().code() != StatusCode::NotFound) return dir.status();
    if (!dir) {
      run.set.by_material.emplace_back();
      // Two materials of one name (terrain classes sharing a boundary name) are one missing terrain.
      if (std::find(run.missing.begin(), run.missing.end(), material) == run.missing.end())
        run.missing.push_back(material);
      continue;
    }
    auto b = Boundary::load(*dir, key, expect);
    if (!b) return b.status();
    run.set.by_material.emplace_back(std::move(*b));
  }
  if (run.missing.empty() && !no_material_needs_fallback) return run;
  // The fallback: the tightest of every stored boundary of this robot and sensor.
  std::vector<Boundary> candidates;
  std::vector<BoundaryManifest> manifests;
  for (const BoundaryKey& k : stored) {
    auto dir = store.currentDir(k);
    if (!dir) return dir.status();
    auto b = Boundary::load(*dir, k, expect);
    if (!b) return b.status();
    manifests.push_back(b->manifest());
    candidates.push_back(std::move(*b));
  }
  const auto best = tightestBoundary(manifests);
  if (!best)
    return Status::badInput(store.root() + ": " +
                            (run.missing.empty() ? std::string("points outside every material region have")
                                                 : "terrain " + run.missing.front() + " has") +
                            " no boundary for robot '" + robot +
                            "', and the stored ones use different features, so none is the tightest");
  run.fallback_terrain = candidates[*best].manifest().key.terrain;
  run.set.fallback = std::move(candidates[*best]);
  return run;
}

}  // namespace tread
