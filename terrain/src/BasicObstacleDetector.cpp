#include "tread/terrain/BasicObstacleDetector.hpp"

namespace tread {

BasicObstacleDetector::BasicObstacleDetector(const TerrainParams& params)
    : organizer_(params.organizer), measures_fn_(params.measures), grid_(params.grid) {}

void BasicObstacleDetector::process(std::span<const DatasetPoint> points,
                                    const std::optional<Attitude>& attitude,
                                    const Eigen::Isometry3f& levelled_to_grid) {
  organizer_.organize(points, scan_);
  measures_fn_.compute(scan_, attitude, measures_);
  grid_.moveTo(levelled_to_grid.translation().head<2>().cast<double>());
  outside_ = grid_.update(measures_, levelled_to_grid);
}

void BasicObstacleDetector::pointObstacles(const Eigen::Isometry3f& levelled_to_grid,
                                           std::vector<PointObstacle>& out) const {
  out.assign(scan_.cell_of_point.size(), PointObstacle::Unknown);
  for (size_t i = 0; i < out.size(); ++i) {
    const int32_t cell = scan_.cell_of_point[i];
    if (cell < 0) continue;
    const Eigen::Vector3f& p = measures_.point[static_cast<size_t>(cell)];
    const auto c = grid_.cellAt((levelled_to_grid * p).head<2>().cast<double>());
    if (!c || c->scan == 0) continue;
    out[i] = grid_.isObstacle(*c) ? PointObstacle::Obstacle : PointObstacle::Free;
  }
}

}  // namespace tread
