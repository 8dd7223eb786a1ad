#include "tread/terrain/BasicObstacleDetector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tread {
namespace {

/// (limit - value) / limit: negative iff value > limit (a zero limit: -1 when exceeded, +1 when not; an
/// infinite value: -1).
float margin(float limit, float value) {
  if (std::isinf(value)) return value > 0.0f ? -1.0f : 1.0f;
  return limit > 0.0f ? (limit - value) / limit : (value > limit ? -1.0f : 1.0f);
}

}  // namespace

PointDecision pointObstacleRule(float height, const StepGridCell* cell, float max_step_height, float max_incline,
                                float thickness) {
  const bool seen = cell != nullptr && cell->scan != 0;
  const float cell_margin =
      seen ? std::max(margin(max_step_height, cell->step_height), margin(max_incline, cell->incline)) : 0.0f;
  if (std::isnan(height)) {
    if (!seen) return {PointObstacle::Unknown, std::numeric_limits<float>::quiet_NaN()};
    return {cell_margin < 0.0f ? PointObstacle::Obstacle : PointObstacle::Free, cell_margin};
  }
  // Off the ground and too high to step onto; or on a step cell and either above the step's foot or below the
  // ground by more than its thickness and a step (the bottom of a hole or a drop-off).
  const float off_ground = std::max(thickness, max_step_height);
  float m = margin(off_ground, height);
  if (seen)
    m = std::min(m, std::max(cell_margin, std::min(margin(max_step_height, height), margin(off_ground, -height))));
  return {m < 0.0f ? PointObstacle::Obstacle : PointObstacle::Free, m};
}

BasicObstacleDetector::BasicObstacleDetector(const TerrainParams& params)
    : organizer_(params.organizer),
      measures_fn_(params.measures),
      grid_(params.grid),
      ground_(params.ground),
      ground_thickness_(params.ground.enabled ? static_cast<float>(params.ground.thickness) : 0.0f) {}

void BasicObstacleDetector::process(std::span<const DatasetPoint> points,
                                    const std::optional<Attitude>& attitude,
                                    const Eigen::Isometry3f& levelled_to_grid) {
  organizer_.organize(points, scan_);
  measures_fn_.compute(scan_, attitude, measures_);
  grid_.moveTo(levelled_to_grid.translation().head<2>().cast<double>());
  outside_ = grid_.update(measures_, levelled_to_grid);
  if (ground_.params().enabled) {
    const Eigen::Matrix3f levelling = attitude ? Eigen::Matrix3f(attitude->rotation().cast<float>())
                                               : Eigen::Matrix3f::Identity();
    ground_.fit(points, levelling, ground_height_);
  } else {
    ground_height_.assign(points.size(), std::numeric_limits<float>::quiet_NaN());
  }
}

std::optional<StepGridCell> BasicObstacleDetector::cellOfPoint(size_t point,
                                                              const Eigen::Isometry3f& levelled_to_grid) const {
  const int32_t cell = scan_.cell_of_point[point];
  if (cell < 0) return std::nullopt;
  const Eigen::Vector3f& p = measures_.point[static_cast<size_t>(cell)];
  return seenCellAt((levelled_to_grid * p).head<2>().cast<double>());
}

std::optional<StepGridCell> BasicObstacleDetector::seenCellAt(const Eigen::Vector2d& xy) const {
  auto c = grid_.cellAt(xy);
  if (!c || c->scan == 0) return std::nullopt;
  return c;
}

void BasicObstacleDetector::pointObstacles(const Eigen::Isometry3f& levelled_to_grid,
                                           std::vector<PointObstacle>& out) const {
  out.assign(scan_.cell_of_point.size(), PointObstacle::Unknown);
  const auto ts = static_cast<float>(grid_.params().max_step_height);
  const auto ti = static_cast<float>(grid_.params().max_incline);
  for (size_t i = 0; i < out.size(); ++i) {
    const std::optional<StepGridCell> c = cellOfPoint(i, levelled_to_grid);
    out[i] = pointObstacleRule(ground_height_[i], c ? &*c : nullptr, ts, ti, ground_thickness_).state;
  }
}

}  // namespace tread
