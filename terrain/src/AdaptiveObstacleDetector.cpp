#include "tread/terrain/AdaptiveObstacleDetector.hpp"

#include <algorithm>
#include <limits>

namespace tread {

AdaptiveObstacleDetector::AdaptiveObstacleDetector(const TerrainParams& params,
                                                   const TerrainThresholds& thresholds)
    : basic_(params), thresholds_(thresholds) {}

void AdaptiveObstacleDetector::pointObstacles(const Eigen::Isometry3f& levelled_to_grid,
                                              const TerrainClassMap& map, std::vector<PointObstacle>& out,
                                              std::vector<uint8_t>* classes,
                                              std::vector<float>* scores) const {
  const OrganizedScan& scan = basic_.scan();
  const TerrainMeasures& m = basic_.measures();
  const StepObstacleGrid& grid = basic_.grid();
  out.assign(scan.cell_of_point.size(), PointObstacle::Unknown);
  if (classes) classes->assign(scan.cell_of_point.size(), kNoTerrainClass);
  if (scores) scores->assign(scan.cell_of_point.size(), std::numeric_limits<float>::quiet_NaN());
  // Negative iff the measure exceeds its threshold (a zero threshold: -1 when exceeded, +1 when not).
  const auto margin = [](float limit, float v) {
    return limit > 0.0f ? (limit - v) / limit : (v > limit ? -1.0f : 1.0f);
  };
  for (size_t i = 0; i < out.size(); ++i) {
    const int32_t cell = scan.cell_of_point[i];
    if (cell < 0) continue;
    const Eigen::Vector2d xy =
        (levelled_to_grid * m.point[static_cast<size_t>(cell)]).head<2>().cast<double>();
    const auto c = grid.cellAt(xy);
    if (!c || c->scan == 0) continue;
    const std::optional<TerrainClass> cls = map.classAt(xy.x(), xy.y());
    if (classes && cls) (*classes)[i] = static_cast<uint8_t>(*cls);
    const ObstacleThreshold& t = thresholds_.of(cls);
    const auto ts = static_cast<float>(t.max_step_height), ti = static_cast<float>(t.max_incline);
    out[i] = StepObstacleGrid::isObstacle(*c, ts, ti) ? PointObstacle::Obstacle : PointObstacle::Free;
    if (scores) (*scores)[i] = std::max(margin(ts, c->step_height), margin(ti, c->incline));
  }
}

}  // namespace tread
