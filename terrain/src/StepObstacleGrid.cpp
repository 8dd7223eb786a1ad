#include "tread/terrain/StepObstacleGrid.hpp"

#include <cmath>
#include <stdexcept>

namespace tread {
namespace {

/// The parameters, or std::invalid_argument naming the class (before RollingGrid allocates).
const StepGridParams& validated(const StepGridParams& p) {
  if (!(p.resolution > 0.0) || !std::isfinite(p.resolution) || p.size < 1 ||
      p.size > RollingGrid<StepGridCell>::kMaxSize)
    throw std::invalid_argument("StepObstacleGrid: resolution must be positive and size in 1..10000");
  return p;
}

int positiveModulo(int a, int n) {
  const int m = a % n;
  return m < 0 ? m + n : m;
}

}  // namespace

StepObstacleGrid::StepObstacleGrid(const StepGridParams& params)
    : params_(params), grid_(validated(params).resolution, params.size) {
  inv_resolution_ = 1.0 / params_.resolution;
  // The cells hold floats: compared with float thresholds, a cell at exactly the threshold is not above it.
  max_step_height_ = static_cast<float>(params_.max_step_height);
  max_incline_ = static_cast<float>(params_.max_incline);
}

void StepObstacleGrid::moveTo(const Eigen::Vector2d& centre) {
  grid_.moveTo(centre);
}

size_t StepObstacleGrid::update(const TerrainMeasures& measures, const Eigen::Isometry3f& levelled_to_grid) {
  ++scan_;
  if (scan_ == 0) ++scan_;  // 0 means never seen
  size_t outside = 0;
  const Eigen::Matrix2f r = levelled_to_grid.linear().topLeftCorner<2, 2>();
  const Eigen::Vector2f t = levelled_to_grid.translation().head<2>();
  const int n = params_.size;
  // The slot of a cell inside the window without a division per point: offset from the window's origin plus
  // the origin's slot, wrapped once.
  const Eigen::Vector2i origin = grid_.origin();
  std::vector<StepGridCell>& cells = grid_.slots();
  const int base_x = positiveModulo(origin.x(), n), base_y = positiveModulo(origin.y(), n);
  const auto wrapped = [n](int s) { return s >= n ? s - n : s; };
  for (size_t i = 0; i < measures.point.size(); ++i) {
    const Eigen::Vector3f& p = measures.point[i];
    if (!(p.x() == p.x())) continue;  // empty cell
    // Only x and y place a point in the grid: the levelled-to-grid pose holds yaw and translation.
    const Eigen::Vector2f q = r * p.head<2>() + t;
    const double fx = std::floor(q.x() * inv_resolution_), fy = std::floor(q.y() * inv_resolution_);
    // Compared before the int conversion: a point 1e30 m away must not overflow it.
    if (!(fx >= origin.x() && fx < origin.x() + n && fy >= origin.y() && fy < origin.y() + n)) {
      ++outside;
      continue;
    }
    const int sx = wrapped(static_cast<int>(fx) - origin.x() + base_x);
    const int sy = wrapped(static_cast<int>(fy) - origin.y() + base_y);
    StepGridCell& cell = cells[static_cast<size_t>(sx) * static_cast<size_t>(n) + static_cast<size_t>(sy)];
    if (cell.scan != scan_) cell = StepGridCell{0.0f, 0.0f, scan_};
    cell.step_height = std::max(cell.step_height, measures.step_height[i]);
    cell.incline = std::max(cell.incline, measures.incline[i]);
  }
  return outside;
}

std::optional<StepGridCell> StepObstacleGrid::cellAt(const Eigen::Vector2d& xy) const {
  const StepGridCell* c = grid_.find(xy.x(), xy.y());
  if (!c) return std::nullopt;
  return *c;
}

bool StepObstacleGrid::isObstacle(const StepGridCell& cell) const {
  // Sec. III-C: stepHeight alone flags the sparse far rings, incline alone the lowered kerbs; both must
  // agree.
  return cell.scan != 0 && cell.step_height > max_step_height_ && cell.incline > max_incline_;
}

bool StepObstacleGrid::isObstacle(const Eigen::Vector2d& xy) const {
  const auto cell = cellAt(xy);
  return cell && isObstacle(*cell);
}

size_t StepObstacleGrid::seenCount() const {
  size_t n = 0;
  for (const StepGridCell& c : grid_.slots()) n += c.scan != 0;
  return n;
}

size_t StepObstacleGrid::obstacleCount() const {
  size_t n = 0;
  for (const StepGridCell& c : grid_.slots()) n += isObstacle(c);
  return n;
}

}  // namespace tread
