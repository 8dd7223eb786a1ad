#include "tread/terrain/ObstacleGrid.hpp"

#include <cmath>
#include <stdexcept>

namespace tread {
namespace {

/// Largest window side: 10,000 x 10,000 cells (100 million, 1.2 GB) refuses a typo before allocating.
constexpr int kMaxSize = 10000;
constexpr double kMaxGlobalIndex = 1e9;

int positiveModulo(int a, int n) {
  const int m = a % n;
  return m < 0 ? m + n : m;
}

}  // namespace

ObstacleGrid::ObstacleGrid(const GridParams& params) : params_(params) {
  if (!(params_.resolution > 0.0) || !std::isfinite(params_.resolution) || params_.size < 1 ||
      params_.size > kMaxSize)
    throw std::invalid_argument("ObstacleGrid: resolution must be positive and size in 1..10000");
  inv_resolution_ = 1.0 / params_.resolution;
  // The cells hold floats: compared with float thresholds, a cell at exactly the threshold is not above it.
  max_step_height_ = static_cast<float>(params_.max_step_height);
  max_incline_ = static_cast<float>(params_.max_incline);
  cells_.assign(static_cast<size_t>(params_.size) * static_cast<size_t>(params_.size), GridCell{});
  origin_ = Eigen::Vector2i::Constant(-params_.size / 2);
}

size_t ObstacleGrid::slot(int gx, int gy) const {
  return static_cast<size_t>(positiveModulo(gx, params_.size)) * static_cast<size_t>(params_.size) +
         static_cast<size_t>(positiveModulo(gy, params_.size));
}

std::optional<Eigen::Vector2i> ObstacleGrid::globalIndex(const Eigen::Vector2d& xy) const {
  const double fx = std::floor(xy.x() / params_.resolution), fy = std::floor(xy.y() / params_.resolution);
  // Beyond +-1e9 cells (1e8 m at 0.1 m) the int conversion could overflow; NaN fails the test too.
  if (!(std::abs(fx) < kMaxGlobalIndex && std::abs(fy) < kMaxGlobalIndex)) return std::nullopt;
  return Eigen::Vector2i(static_cast<int>(fx), static_cast<int>(fy));
}

bool ObstacleGrid::inWindow(const Eigen::Vector2i& g) const {
  return g.x() >= origin_.x() && g.x() < origin_.x() + params_.size && g.y() >= origin_.y() &&
         g.y() < origin_.y() + params_.size;
}

void ObstacleGrid::clearColumns(int gx_begin, int gx_end) {
  for (int gx = gx_begin; gx < gx_end; ++gx)
    for (int k = 0; k < params_.size; ++k) cells_[slot(gx, k)] = GridCell{};
}

void ObstacleGrid::clearRows(int gy_begin, int gy_end) {
  for (int gy = gy_begin; gy < gy_end; ++gy)
    for (int k = 0; k < params_.size; ++k) cells_[slot(k, gy)] = GridCell{};
}

void ObstacleGrid::moveTo(const Eigen::Vector2d& centre) {
  const auto g = globalIndex(centre);
  if (!g) return;
  const Eigen::Vector2i next = *g - Eigen::Vector2i::Constant(params_.size / 2);
  const Eigen::Vector2i shift = next - origin_;
  const int n = params_.size;
  if (std::abs(shift.x()) >= n || std::abs(shift.y()) >= n) {
    std::fill(cells_.begin(), cells_.end(), GridCell{});
  } else {
    // The strips that leave the window; their storage slots are those of the strips that enter.
    if (shift.x() > 0) clearColumns(origin_.x(), origin_.x() + shift.x());
    if (shift.x() < 0) clearColumns(origin_.x() + n + shift.x(), origin_.x() + n);
    if (shift.y() > 0) clearRows(origin_.y(), origin_.y() + shift.y());
    if (shift.y() < 0) clearRows(origin_.y() + n + shift.y(), origin_.y() + n);
  }
  origin_ = next;
}

size_t ObstacleGrid::update(const TerrainMeasures& measures, const Eigen::Isometry3f& levelled_to_grid) {
  ++scan_;
  if (scan_ == 0) ++scan_;  // 0 means never seen
  size_t outside = 0;
  const Eigen::Matrix2f r = levelled_to_grid.linear().topLeftCorner<2, 2>();
  const Eigen::Vector2f t = levelled_to_grid.translation().head<2>();
  const int n = params_.size;
  // The slot of a cell inside the window without a division per point: offset from the window's origin plus
  // the origin's slot, wrapped once.
  const int base_x = positiveModulo(origin_.x(), n), base_y = positiveModulo(origin_.y(), n);
  const auto wrapped = [n](int s) { return s >= n ? s - n : s; };
  for (size_t i = 0; i < measures.point.size(); ++i) {
    const Eigen::Vector3f& p = measures.point[i];
    if (!(p.x() == p.x())) continue;  // empty cell
    // Only x and y place a point in the grid: the levelled-to-grid pose holds yaw and translation.
    const Eigen::Vector2f q = r * p.head<2>() + t;
    const double fx = std::floor(q.x() * inv_resolution_), fy = std::floor(q.y() * inv_resolution_);
    // Compared before the int conversion: a point 1e30 m away must not overflow it.
    if (!(fx >= origin_.x() && fx < origin_.x() + n && fy >= origin_.y() && fy < origin_.y() + n)) {
      ++outside;
      continue;
    }
    const int sx = wrapped(static_cast<int>(fx) - origin_.x() + base_x);
    const int sy = wrapped(static_cast<int>(fy) - origin_.y() + base_y);
    GridCell& cell = cells_[static_cast<size_t>(sx) * static_cast<size_t>(n) + static_cast<size_t>(sy)];
    if (cell.scan != scan_) cell = GridCell{0.0f, 0.0f, scan_};
    cell.step_height = std::max(cell.step_height, measures.step_height[i]);
    cell.incline = std::max(cell.incline, measures.incline[i]);
  }
  return outside;
}

std::optional<GridCell> ObstacleGrid::cellAt(const Eigen::Vector2d& xy) const {
  const auto g = globalIndex(xy);
  if (!g || !inWindow(*g)) return std::nullopt;
  return cells_[slot(g->x(), g->y())];
}

bool ObstacleGrid::isObstacle(const GridCell& cell) const {
  // Sec. III-C: stepHeight alone flags the sparse far rings, incline alone the lowered kerbs; both must
  // agree.
  return cell.scan != 0 && cell.step_height > max_step_height_ && cell.incline > max_incline_;
}

bool ObstacleGrid::isObstacle(const Eigen::Vector2d& xy) const {
  const auto cell = cellAt(xy);
  return cell && isObstacle(*cell);
}

size_t ObstacleGrid::seenCount() const {
  size_t n = 0;
  for (const GridCell& c : cells_) n += c.scan != 0;
  return n;
}

size_t ObstacleGrid::obstacleCount() const {
  size_t n = 0;
  for (const GridCell& c : cells_) n += isObstacle(c);
  return n;
}

}  // namespace tread
