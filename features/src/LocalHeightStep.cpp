#include "tread/features/LocalHeightStep.hpp"

#include <algorithm>
#include <cmath>

namespace tread {

namespace {

/// Where a point has no other point within `radius` of arc length (its window gave 0), the larger height
/// difference to its nearest neighbours on the line, wrapping on a closed line. `vs` and `vz` give the arc
/// length and height of a virtual index in (-n, 2n). Arc length never decreases along the line, so the
/// neighbours i - 1 and i + 1 are the nearest on each side: if neither is within the radius, nothing is.
template <typename ArcOf, typename HeightOf>
void stepsOfIsolatedPoints(long n, double radius, bool cyclic, ArcOf vs, HeightOf vz, std::span<float> out) {
  if (n < 2) return;
  for (long i = 0; i < n; ++i) {
    const bool has_left = cyclic || i > 0, has_right = cyclic || i + 1 < n;
    const double si = vs(i), zi = vz(i);
    // The window's own comparisons (in compute), so that both agree on a point exactly at the radius.
    if ((has_left && vs(i - 1) >= si - radius) || (has_right && vs(i + 1) <= si + radius)) continue;
    double h = 0.0;
    if (has_left) h = std::max(h, std::abs(vz(i - 1) - zi));
    if (has_right) h = std::max(h, std::abs(vz(i + 1) - zi));
    out[static_cast<size_t>(i)] = static_cast<float>(h);
  }
}

}  // namespace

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
  // Each queue holds virtual indices whose heights are monotone (decreasing for the maximum, increasing for
  // the minimum); every index enters and leaves each queue once, so the whole line costs O(n).
  const auto cap = static_cast<size_t>(hi_v - lo_v);
  max_queue_.resize(cap);
  min_queue_.resize(cap);
  size_t max_head = 0, max_tail = 0, min_head = 0, min_tail = 0;
  long next = lo_v;  // next virtual index to enter the window
  while (next < 0 && vs(next) < profile[0].x() - radius) ++next;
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
    const double zi = profile[static_cast<size_t>(i)].y();
    const double hmax = vz(max_queue_[max_head] + lo_v), hmin = vz(min_queue_[min_head] + lo_v);
    out[static_cast<size_t>(i)] = static_cast<float>(std::max(hmax - zi, zi - hmin));
  }
  if (isolated == IsolatedStep::Nearest) stepsOfIsolatedPoints(n, radius, cyclic, vs, vz, out);
}

}  // namespace tread
