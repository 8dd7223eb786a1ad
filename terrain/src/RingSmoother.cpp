#include "tread/terrain/RingSmoother.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace tread {
namespace {

/// Running sum of the valid points in a window.
struct WindowSum {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int count = 0;

  void add(const Eigen::Vector3f& p) {
    if (!p.allFinite()) return;
    sum += p.cast<double>();
    ++count;
  }
  void remove(const Eigen::Vector3f& p) {
    if (!p.allFinite()) return;
    sum -= p.cast<double>();
    --count;
  }
};

/// Column c of a closed ring, for -columns <= c < 2 columns (a window never reaches further).
int wrap(int c, int columns) {
  if (c < 0) return c + columns;
  return c >= columns ? c - columns : c;
}

}  // namespace

RingSmoother::RingSmoother(int half_window) : half_window_(half_window) {
  if (half_window < 0) throw std::invalid_argument("RingSmoother: half window must not be negative");
}

void RingSmoother::smoothRing(const Eigen::Vector3f* in, int columns, const Eigen::Matrix3f& rotation,
                              Eigen::Vector3f* out) const {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // A window of 2h + 1 columns must not cover a column twice.
  const int h = std::min(half_window_, (columns - 1) / 2);
  WindowSum w;
  for (int k = -h; k <= h; ++k) w.add(in[wrap(k, columns)]);
  for (int c = 0; c < columns; ++c) {
    if (in[c].allFinite())
      out[c] = rotation * (w.sum / w.count).cast<float>();
    else
      out[c].setConstant(nan);
    // Slide: column c - h leaves, column c + h + 1 enters.
    w.remove(in[wrap(c - h, columns)]);
    w.add(in[wrap(c + h + 1, columns)]);
  }
}

void RingSmoother::smooth(std::span<const Eigen::Vector3f> in, int rings, int columns,
                          const Eigen::Matrix3f& rotation, std::span<Eigen::Vector3f> out) const {
  const size_t n = static_cast<size_t>(rings) * static_cast<size_t>(columns);
  if (in.size() < n || out.size() < n)
    throw std::invalid_argument("RingSmoother: buffers smaller than the scan");
  for (int r = 0; r < rings; ++r) {
    const size_t base = static_cast<size_t>(r) * static_cast<size_t>(columns);
    smoothRing(in.data() + base, columns, rotation, out.data() + base);
  }
}

}  // namespace tread
