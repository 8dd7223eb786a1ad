#include "tread/features/SplitAndMerge.hpp"

#include <algorithm>
#include <cmath>

namespace tread {

double LineSegment::slopeAngle() const {
  return std::atan2(direction.y(), direction.x());
}

double SplitAndMerge::maxDistanceToChord(std::span<const Eigen::Vector2d> p, int first, int last,
                                         int* where) {
  const Eigen::Vector2d a = p[static_cast<size_t>(first)];
  const Eigen::Vector2d ab = p[static_cast<size_t>(last)] - a;
  const double len = ab.norm();
  double best = 0.0;
  int best_at = first;
  for (int j = first + 1; j < last; ++j) {
    const Eigen::Vector2d ap = p[static_cast<size_t>(j)] - a;
    // Distance to the chord's line; to the end point when the chord is degenerate.
    const double dist = len > 1e-12 ? std::abs(ab.x() * ap.y() - ab.y() * ap.x()) / len : ap.norm();
    if (dist > best) {
      best = dist;
      best_at = j;
    }
  }
  if (where) *where = best_at;
  return best;
}

void SplitAndMerge::fit(std::span<const Eigen::Vector2d> p, LineSegment& seg) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (int j = seg.first; j <= seg.last; ++j) c += p[static_cast<size_t>(j)];
  c /= seg.count();
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (int j = seg.first; j <= seg.last; ++j) {
    const Eigen::Vector2d q = p[static_cast<size_t>(j)] - c;
    sxx += q.x() * q.x();
    sxy += q.x() * q.y();
    syy += q.y() * q.y();
  }
  // Principal axis of the 2x2 scatter: total least squares line.
  const double angle = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
  Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
  if (dir.x() < 0.0) dir = -dir;
  seg.centroid = c;
  seg.direction = dir;
  double worst = 0.0;
  for (int j = seg.first; j <= seg.last; ++j) {
    const Eigen::Vector2d q = p[static_cast<size_t>(j)] - c;
    worst = std::max(worst, std::abs(dir.x() * q.y() - dir.y() * q.x()));
  }
  seg.max_deviation = worst;
}

void SplitAndMerge::splitRun(std::span<const Eigen::Vector2d> p, int first, int last) {
  stack_.clear();
  stack_.emplace_back(first, last);
  const size_t start = pieces_.size();
  while (!stack_.empty()) {
    const auto [a, b] = stack_.back();
    stack_.pop_back();
    int at = a;
    if (b - a >= 2 && maxDistanceToChord(p, a, b, &at) > cfg_.tolerance) {
      // Push the right half first so pieces come out in input order.
      stack_.emplace_back(at, b);
      stack_.emplace_back(a, at);
    } else {
      pieces_.emplace_back(a, b);
    }
  }
  // Merge: neighbours sharing an end point whose union still fits one chord.
  bool merged = true;
  while (merged) {
    merged = false;
    for (size_t k = start; k + 1 < pieces_.size(); ++k) {
      const int a = pieces_[k].first, b = pieces_[k + 1].second;
      if (maxDistanceToChord(p, a, b, nullptr) <= cfg_.tolerance) {
        pieces_[k].second = b;
        pieces_.erase(pieces_.begin() + static_cast<std::ptrdiff_t>(k + 1));
        merged = true;
      }
    }
  }
}

void SplitAndMerge::segment(std::span<const Eigen::Vector2d> p, std::vector<LineSegment>& out) {
  out.clear();
  pieces_.clear();
  const int n = static_cast<int>(p.size());
  int run_start = 0;
  for (int j = 1; j <= n; ++j) {
    const bool gap =
        j == n || (p[static_cast<size_t>(j)] - p[static_cast<size_t>(j - 1)]).norm() > cfg_.max_gap;
    if (!gap) continue;
    if (j - 1 >= run_start) splitRun(p, run_start, j - 1);
    run_start = j;
  }
  for (const auto& [a, b] : pieces_) {
    LineSegment seg;
    seg.first = a;
    seg.last = b;
    if (seg.count() < std::max(cfg_.min_points, 2)) continue;
    fit(p, seg);
    out.push_back(seg);
  }
}

}  // namespace tread
