#include "tread/runtime/ClassifierConfigFile.hpp"

#include "tread/yaml/YamlMapReader.hpp"

namespace tread {
namespace {

Status readLevels(YamlMapReader r, LevelParams& p) {
  p.risky_band = r.getDouble("risky_band", p.risky_band, closedRange(0.0, 1.0));
  p.min_material_probability =
      r.getDouble("min_material_probability", p.min_material_probability, closedRange(0.0, 1.0));
  return r.finish();
}

Status readGrid(YamlMapReader r, ObstacleGridParams& p) {
  p.resolution = r.getDouble("resolution", p.resolution, closedRange(0.005, 10.0));
  p.size = r.getInt("size", p.size, 1, 10000);
  p.obstacle_log_odds = r.getDouble("obstacle_log_odds", p.obstacle_log_odds, closedRange(0.0, 10.0));
  p.free_log_odds = r.getDouble("free_log_odds", p.free_log_odds, closedRange(0.0, 10.0));
  p.margin_saturation = r.getDouble("margin_saturation", p.margin_saturation, closedRange(0.0, 1.0));
  p.risky_material_weight =
      r.getDouble("risky_material_weight", p.risky_material_weight, closedRange(0.0, 1.0));
  p.drop_log_odds = r.getDouble("drop_log_odds", p.drop_log_odds, closedRange(0.0, 10.0));
  p.cloud_obstacle_log_odds =
      r.getDouble("cloud_obstacle_log_odds", p.cloud_obstacle_log_odds, closedRange(0.0, 10.0));
  p.min_log_odds = r.getDouble("min_log_odds", p.min_log_odds, closedRange(-50.0, 0.0));
  p.max_log_odds = r.getDouble("max_log_odds", p.max_log_odds, closedRange(0.0, 50.0));
  p.decay_time = r.getDouble("decay_time", p.decay_time, closedRange(0.0, 1e6));
  p.min_looks = r.getDouble("min_looks", p.min_looks, closedRange(0.0, 1.0));
  p.occupied_thresh = r.getDouble("occupied_thresh", p.occupied_thresh, closedRange(0.5, 1.0));
  p.risky_value = r.getInt("risky_value", p.risky_value, 1, 99);
  p.global_map = r.getBool("global_map", p.global_map);
  p.height_test = r.getBool("height_test", p.height_test);
  p.height_z = r.getDouble("height_z", p.height_z, closedRange(0.0, 10.0));
  p.floor_offset_time_constant =
      r.getDouble("floor_offset_time_constant", p.floor_offset_time_constant, closedRange(0.0, 1e6));
  p.height_attitude_sigma =
      r.getDouble("height_attitude_sigma", p.height_attitude_sigma, closedRange(0.0, 0.1));
  return r.finish();
}

Status readDrops(YamlMapReader r, DropParams& p) {
  p.enabled = r.getBool("enabled", p.enabled);
  p.min_depth = r.getDouble("min_depth", p.min_depth, closedRange(0.0, 10.0));
  p.max_range_fraction = r.getDouble("max_range_fraction", p.max_range_fraction, closedRange(0.0, 1.0));
  return r.finish();
}

}  // namespace

Expected<ClassifierParams> loadClassifierConfig(const std::string& path, ClassifierParams c) {
  auto root = loadYamlFile(path);
  if (!root) return root.status();
  YamlMapReader r(*root, path);
  for (Status sub : {readLevels(r.childReader("levels"), c.levels), readGrid(r.childReader("grid"), c.grid),
                     readDrops(r.childReader("drops"), c.drops)})
    if (!sub) return sub;
  if (Status s = r.finish(); !s) return s;
  if (Status s = validateLevelParams(c.levels); !s) return s.withContext(path);
  if (Status s = validateObstacleGridParams(c.grid); !s) return s.withContext(path);
  return c;
}

}  // namespace tread
