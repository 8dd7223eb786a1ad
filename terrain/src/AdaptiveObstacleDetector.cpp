#include "tread/terrain/AdaptiveObstacleDetector.hpp"

#include <algorithm>
#include <cmath>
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
  const std::vector<float>& height = basic_.groundHeights();
  out.assign(scan.cell_of_point.size(), PointObstacle::Unknown);
  if (classes) classes->assign(scan.cell_of_point.size(), kNoTerrainClass);
  if (scores) scores->assign(scan.cell_of_point.size(), std::numeric_limits<float>::quiet_NaN());
  for (size_t i = 0; i < out.size(); ++i) {
    const int32_t cell = scan.cell_of_point[i];
    const bool has_height = !std::isnan(height[i]);
    if (cell < 0 && !has_height) continue;
    // Where the point is in the grid frame: its organized cell's point, or (no cell) its levelled self.
    const Eigen::Vector3f& p = cell >= 0 ? m.point[static_cast<size_t>(cell)] : basic_.ground().levelled()[i];
    const Eigen::Vector2d xy = (levelled_to_grid * p).head<2>().cast<double>();
    const std::optional<StepGridCell> c = cell >= 0 ? basic_.seenCellAt(xy) : std::nullopt;
    if (!c && !has_height) continue;
    const std::optional<TerrainClass> cls = map.classAt(xy.x(), xy.y());
    if (classes && cls) (*classes)[i] = static_cast<uint8_t>(*cls);
    const ObstacleThreshold& t = thresholds_.of(cls);
    const PointDecision d =
        pointObstacleRule(height[i], c ? &*c : nullptr, static_cast<float>(t.max_step_height),
                          static_cast<float>(t.max_incline), basic_.groundThickness());
    out[i] = d.state;
    if (scores) (*scores)[i] = d.margin;
  }
}

}  // namespace tread
