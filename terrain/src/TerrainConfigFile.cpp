#include "tread/terrain/TerrainConfigFile.hpp"

#include <algorithm>
#include <functional>
#include <numbers>

#include "tread/yaml/YamlMapReader.hpp"

namespace tread {
namespace {

// Accepted ranges (terrain/config/terrain.yaml): plausibility bounds, so that a typo (a length in mm, a sign
// slip, 1e300) is refused on load instead of allocating gigabytes or searching forever.
constexpr int kMaxRings = 256;
constexpr int kMaxColumns = 100000;
constexpr int kMaxReach = 255;  // TerrainMeasures::reach is one byte
constexpr int kMaxGridSize = 10000;
constexpr double kHalfPi = std::numbers::pi / 2.0;

Status readOrganizer(YamlMapReader& root, OrganizerParams& o) {
  auto r = root.childReader("organizer");
  o.rings = r.getInt("rings", o.rings, 1, kMaxRings);
  o.columns = r.getInt("columns", o.columns, 1, kMaxColumns);
  const std::string source =
      r.getChoice("ring_source", "firing_order", {"field", "firing_order", "elevation"});
  o.ring_source = source == "field"       ? RingSource::Field
                  : source == "elevation" ? RingSource::Elevation
                                          : RingSource::FiringOrder;
  o.elevations = r.getDoubles("elevations", closedRange(-kHalfPi, kHalfPi));
  if (o.ring_source == RingSource::Elevation && o.elevations.size() != static_cast<size_t>(o.rings))
    r.fail("elevations", "must list one elevation per ring with ring_source elevation");
  o.elevation_tolerance = r.getDouble("elevation_tolerance", o.elevation_tolerance, closedRange(0.0, 0.5));
  o.firing_order.min_ring_points = static_cast<size_t>(
      r.getInt("min_ring_points", static_cast<int>(o.firing_order.min_ring_points), 1, kMaxColumns));
  o.firing_order.ring_end_drop = static_cast<float>(
      r.getDouble("ring_end_drop", o.firing_order.ring_end_drop, positiveRange(2.0 * std::numbers::pi)));
  return r.finish();
}

Status readMeasures(YamlMapReader& root, MeasureParams& m) {
  auto r = root.childReader("measures");
  m.along_ring_reach = r.getInt("along_ring_reach", m.along_ring_reach, 0, kMaxReach);
  m.across_ring_reach = r.getInt("across_ring_reach", m.across_ring_reach, 0, kMaxRings);
  m.min_distance = r.getDouble("min_distance", m.min_distance, positiveRange(10.0));
  m.smoothing_half_window = r.getInt("smoothing_half_window", m.smoothing_half_window, 0, kMaxColumns);
  m.scale_along_ring_reach = r.getBool("scale_along_ring_reach", m.scale_along_ring_reach);
  m.reach_margin = r.getDouble("reach_margin", m.reach_margin, positiveRange(100.0));
  m.max_along_ring_reach = r.getInt("max_along_ring_reach", m.max_along_ring_reach, 0, kMaxReach);
  if (m.max_along_ring_reach < m.along_ring_reach)
    r.fail("max_along_ring_reach", "must not be below along_ring_reach");
  return r.finish();
}

Status readGrid(YamlMapReader& root, StepGridParams& g) {
  auto r = root.childReader("grid");
  g.resolution = r.getDouble("resolution", g.resolution, positiveRange(100.0));
  g.size = r.getInt("size", g.size, 1, kMaxGridSize);
  g.max_step_height = r.getDouble("max_step_height", g.max_step_height, closedRange(0.0, 100.0));
  g.max_incline = r.getDouble("max_incline", g.max_incline, closedRange(0.0, kHalfPi));
  return r.finish();
}

Status readGround(YamlMapReader& root, GroundParams& g) {
  constexpr int kMaxZones = 16;
  constexpr int kMaxBinsPerZone = 10000;
  auto r = root.childReader("ground");
  g.enabled = r.getBool("enabled", g.enabled);
  const bool has_zones = r.has("zone_min_ranges") || r.has("zone_rings") || r.has("zone_sectors");
  const std::vector<double> ranges = r.getDoubles("zone_min_ranges", closedRange(0.0, 1000.0));
  const std::vector<int> rings = r.getInts("zone_rings", 1, kMaxBinsPerZone);
  const std::vector<int> sectors = r.getInts("zone_sectors", 1, kMaxBinsPerZone);
  if (has_zones) {
    int64_t bins = 0;
    for (size_t z = 0; z < std::min({ranges.size(), rings.size(), sectors.size()}); ++z)
      bins += static_cast<int64_t>(rings[z]) * sectors[z];
    if (ranges.empty() || ranges.size() > static_cast<size_t>(kMaxZones) || rings.size() != ranges.size() ||
        sectors.size() != ranges.size()) {
      r.fail("zone_min_ranges", "zone_min_ranges, zone_rings and zone_sectors must list 1 to 16 zones each, "
                                "the same number");
    } else if (std::adjacent_find(ranges.begin(), ranges.end(), std::greater_equal<>()) != ranges.end()) {
      r.fail("zone_min_ranges", "must increase strictly");
    } else if (bins > kMaxGroundBins) {
      r.fail("zone_sectors", "the zones hold more than 100000 bins (rings x sectors summed)");
    } else {
      g.zones.clear();
      for (size_t z = 0; z < ranges.size(); ++z) g.zones.push_back({ranges[z], rings[z], sectors[z]});
    }
  }
  g.max_range = r.getDouble("max_range", g.max_range, positiveRange(1000.0));
  if (g.max_range <= g.zones.back().min_range) r.fail("max_range", "must exceed the last zone's min range");
  g.sensor_height = r.getDouble("sensor_height", g.sensor_height, positiveRange(100.0));
  g.seed_floor = r.getDouble("seed_floor", g.seed_floor, closedRange(-100.0, 0.0));
  g.lowest_points = r.getInt("lowest_points", g.lowest_points, 1, 100000);
  g.seed_threshold = r.getDouble("seed_threshold", g.seed_threshold, positiveRange(10.0));
  g.thickness = r.getDouble("thickness", g.thickness, positiveRange(10.0));
  g.iterations = r.getInt("iterations", g.iterations, 0, 100);
  g.min_points = r.getInt("min_points", g.min_points, 3, 1000000);
  g.min_uprightness = r.getDouble("min_uprightness", g.min_uprightness, closedRange(0.0, 1.0));
  return r.finish();
}

Status readClassMap(YamlMapReader& root, ClassMapParams& c) {
  auto r = root.childReader("class_map");
  c.resolution = r.getDouble("resolution", c.resolution, positiveRange(100.0));
  c.size = r.getInt("size", c.size, 1, kMaxGridSize);
  c.update_distance = r.getDouble("update_distance", c.update_distance, positiveRange(1000.0));
  c.min_points = r.getInt("min_points", c.min_points, 3, 1000000);
  c.lock_views = r.getInt("lock_views", c.lock_views, 0, 65534);
  c.lock_probability = r.getDouble("lock_probability", c.lock_probability, closedRange(0.0, 1.0));
  c.reset_period = r.getDouble("reset_period", c.reset_period, positiveRange(1e6));
  return r.finish();
}

Status readForest(YamlMapReader& root, ForestParams& f) {
  auto r = root.childReader("forest");
  f.trees = r.getInt("trees", f.trees, 1, 1000);
  f.max_depth = r.getInt("max_depth", f.max_depth, 1, 1 << 30);
  f.active_vars = r.getInt("active_vars", f.active_vars, 1, kTerrainFeatureCount);
  f.min_sample_count = r.getInt("min_sample_count", f.min_sample_count, 1, 1000000);
  return r.finish();
}

}  // namespace

Expected<TerrainParams> loadTerrainConfig(const std::string& path) {
  auto node = loadYamlFile(path);
  if (!node) return node.status();
  YamlMapReader root(*node, path);
  if (!root.status().isOk()) return root.status();
  TerrainParams p;
  if (Status s = readOrganizer(root, p.organizer); !s) return s;
  if (Status s = readMeasures(root, p.measures); !s) return s;
  if (Status s = readGrid(root, p.grid); !s) return s;
  if (Status s = readGround(root, p.ground); !s) return s;
  if (Status s = readClassMap(root, p.class_map); !s) return s;
  if (Status s = readForest(root, p.forest); !s) return s;
  if (Status s = root.finish(); !s) return s;
  return p;
}

}  // namespace tread
