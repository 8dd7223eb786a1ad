#pragma once
/// @file RollingGrid.hpp
/// A square window of cells that follows the robot over an unbounded plane (grid_map's circular buffer):
/// cell (gx, gy) of the global lattice lives in slot (gx mod n, gy mod n), so moving the window resets only
/// the strips that leave it; they come back empty.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>

namespace tread {

/// @tparam Cell a value type; Cell{} is the empty cell.
template <typename Cell>
class RollingGrid {
 public:
  /// Largest side: 10,000 cells (100 million cells) refuses a typo before allocating.
  static constexpr int kMaxSize = 10000;

  /// @param resolution cell side [m]. @param size cells per side. The window starts centred on (0, 0).
  /// @throw std::invalid_argument for a non-positive resolution or a size outside 1 .. kMaxSize.
  RollingGrid(double resolution, int size) : resolution_(resolution), size_(size) {
    if (!(resolution > 0.0) || !std::isfinite(resolution) || size < 1 || size > kMaxSize)
      throw std::invalid_argument("RollingGrid: resolution must be positive and size in 1..10000");
    cells_.assign(static_cast<size_t>(size) * static_cast<size_t>(size), Cell{});
    origin_ = Eigen::Vector2i::Constant(-size / 2);
  }

  double resolution() const { return resolution_; }
  int size() const { return size_; }
  /// Global index of the window's lower-left cell.
  const Eigen::Vector2i& origin() const { return origin_; }

  /// The global cell of a point; nullopt for NaN or beyond +-1e9 cells (where int would overflow).
  std::optional<Eigen::Vector2i> globalIndex(double x, double y) const {
    const double fx = std::floor(x / resolution_), fy = std::floor(y / resolution_);
    if (!(std::abs(fx) < 1e9 && std::abs(fy) < 1e9)) return std::nullopt;
    return Eigen::Vector2i(static_cast<int>(fx), static_cast<int>(fy));
  }
  bool inWindow(const Eigen::Vector2i& g) const {
    return g.x() >= origin_.x() && g.x() < origin_.x() + size_ && g.y() >= origin_.y() &&
           g.y() < origin_.y() + size_;
  }
  /// The cell of a global index. @pre inWindow(g).
  Cell& at(const Eigen::Vector2i& g) { return cells_[slot(g.x(), g.y())]; }
  const Cell& at(const Eigen::Vector2i& g) const { return cells_[slot(g.x(), g.y())]; }
  /// The cell holding a point, or nullptr outside the window (or for NaN).
  Cell* find(double x, double y) {
    const auto g = globalIndex(x, y);
    return g && inWindow(*g) ? &at(*g) : nullptr;
  }
  const Cell* find(double x, double y) const {
    const auto g = globalIndex(x, y);
    return g && inWindow(*g) ? &at(*g) : nullptr;
  }
  /// Centre of a global cell [m].
  Eigen::Vector2d centre(const Eigen::Vector2i& g) const {
    return (g.cast<double>().array() + 0.5) * resolution_;
  }
  /// Calls f(global index, cell) for every cell of the window.
  template <typename F>
  void forEach(F&& f) {
    for (int dx = 0; dx < size_; ++dx)
      for (int dy = 0; dy < size_; ++dy) {
        const Eigen::Vector2i g(origin_.x() + dx, origin_.y() + dy);
        f(g, at(g));
      }
  }
  template <typename F>
  void forEach(F&& f) const {
    for (int dx = 0; dx < size_; ++dx)
      for (int dy = 0; dy < size_; ++dy) {
        const Eigen::Vector2i g(origin_.x() + dx, origin_.y() + dy);
        f(g, at(g));
      }
  }

  /// Centres the window on a point; the strips that leave are reset to Cell{} (NaN: no move).
  void moveTo(double x, double y) {
    const auto g = globalIndex(x, y);
    if (!g) return;
    const Eigen::Vector2i next = *g - Eigen::Vector2i::Constant(size_ / 2);
    const Eigen::Vector2i shift = next - origin_;
    if (std::abs(shift.x()) >= size_ || std::abs(shift.y()) >= size_) {
      std::fill(cells_.begin(), cells_.end(), Cell{});
    } else {
      // The strips that leave the window; their slots are those of the strips that enter.
      if (shift.x() > 0) clearColumns(origin_.x(), origin_.x() + shift.x());
      if (shift.x() < 0) clearColumns(origin_.x() + size_ + shift.x(), origin_.x() + size_);
      if (shift.y() > 0) clearRows(origin_.y(), origin_.y() + shift.y());
      if (shift.y() < 0) clearRows(origin_.y() + size_ + shift.y(), origin_.y() + size_);
    }
    origin_ = next;
  }

  void moveTo(const Eigen::Vector2d& centre) { moveTo(centre.x(), centre.y()); }

  /// The storage, for hot loops that place many points: cell (gx, gy) lives at slot
  /// (gx mod size) * size + (gy mod size) (mod taken non-negative).
  std::vector<Cell>& slots() { return cells_; }
  const std::vector<Cell>& slots() const { return cells_; }

  /// Resets every cell.
  void clear() { std::fill(cells_.begin(), cells_.end(), Cell{}); }

 private:
  static int positiveModulo(int a, int n) {
    const int m = a % n;
    return m < 0 ? m + n : m;
  }
  size_t slot(int gx, int gy) const {
    return static_cast<size_t>(positiveModulo(gx, size_)) * static_cast<size_t>(size_) +
           static_cast<size_t>(positiveModulo(gy, size_));
  }
  void clearColumns(int gx_begin, int gx_end) {
    for (int gx = gx_begin; gx < gx_end; ++gx)
      for (int k = 0; k < size_; ++k) cells_[slot(gx, k)] = Cell{};
  }
  void clearRows(int gy_begin, int gy_end) {
    for (int gy = gy_begin; gy < gy_end; ++gy)
      for (int k = 0; k < size_; ++k) cells_[slot(k, gy)] = Cell{};
  }

  double resolution_;
  int size_;
  Eigen::Vector2i origin_;
  std::vector<Cell> cells_;
};

}  // namespace tread
