#include "tread/features/LocalHeightStep.hpp"

#include <algorithm>
#include <cmath>

namespace tread {

void LocalHeightStep::compute(std::span<const Eigen::Vector2d> profile, double radius, double period,
                              std::span<float> out, IsolatedStep isolated) {
  const auto n = static_cast<long>(profile.size());
  if (n == 0) return;
  // A closed line is walked as virtual indices v in (-n, 2n): point v mod n at arc length s + period * turns.
  const bool cyclic = period > 0.0 && period >= profile.back().x();
  const long lo_v = cyclic ? -n + 1 : 0, hi_v = cyclic ? 2 * n - 1 : n;
  auto vs = [&](long v) {
    const long q = v < 0 ? -1 : (v >= n ? 1 : 0);
    return profile[static_cast<size_t>(v - q * n)].x() + static_cast<double>(q) * period;
  };
  auto vz = [&](long v) { return profile[static_cast<size_t>(((v % n) + n) % n)].y(); };
  // A point alone in its window (IsolatedStep::Nearest): the larger height difference to its neighbours on
  // the line. Arc length never decreases, so i - 1 and i + 1 are the nearest points on each side.
  auto stepToNeighbours = [&](long i) {
    double h = 0.0;
    if (cyclic || i > 0) h = std::max(h, std::abs(vz(i - 1) - vz(i)));
    if (cyclic || i + 1 < n) h = std::max(h, std::abs(vz(i + 1) - vz(i)));
    return h;
  };
  // Each queue holds virtual indices whose heights are monotone (decreasing for the maximum, increasing for
  // the minimum); every index enters and leaves each queue once, so the whole line costs O(n).
  const auto cap = static_cast<size_t>(hi_v - lo_v);
  max_queue_.resize(cap);
  min_queue_.resize(cap);
  size_t max_head = 0, max_tail = 0, min_head = 0, min_tail = 0;
  long next = lo_v;  // next virtual index to enter the window
  while (next < 0 && vs(next) < profile[0].x() - radius) ++next;
  long first = next;  // first virtual index still in the window
  for (long i = 0; i < n; ++i) {
    const double si = profile[static_cast<size_t>(i)].x();
    while (next < hi_v && vs(next) <= si + radius) {
      const double zn = vz(next);
      while (max_tail > max_head && vz(max_queue_[max_tail - 1] + lo_v) <= zn) --max_tail;
      max_queue_[max_tail++] = static_cast<int>(next - lo_v);
      while (min_tail > min_head && vz(min_queue_[min_tail - 1] + lo_v) >= zn) --min_tail;
      min_queue_[min_tail++] = static_cast<int>(next - lo_v);
      ++next;
    }
    while (vs(max_queue_[max_head] + lo_v) < si - radius) ++max_head;
    while (vs(min_queue_[min_head] + lo_v) < si - radius) ++min_head;
    while (vs(first) < si - radius) ++first;
    if (first == i && next == i + 1 && isolated == IsolatedStep::Nearest) {
      out[static_cast<size_t>(i)] = static_cast<float>(stepToNeighbours(i));
      continue;
    }
    const double zi = profile[static_cast<size_t>(i)].y();
    const double hmax = vz(max_queue_[max_head] + lo_v), hmin = vz(min_queue_[min_head] + lo_v);
    out[static_cast<size_t>(i)] = static_cast<float>(std::max(hmax - zi, zi - hmin));
  }
}

}  // namespace tread
