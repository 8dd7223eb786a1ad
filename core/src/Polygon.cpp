#include "tread/core/Polygon.hpp"

#include <algorithm>
#include <limits>
#include <string>

namespace tread {

bool polygonContains(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
  bool inside = false;
  const size_t n = polygon.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if (((a.y() > p.y()) != (b.y() > p.y())) &&
        (p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()))
      inside = !inside;
  }
  return inside;
}

double distanceToPolygonEdges(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  const size_t n = polygon.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = polygon[j];
    const Eigen::Vector2d ab = polygon[i] - a;
    const double len2 = ab.squaredNorm();
    const double u = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (p - (a + u * ab)).norm());
  }
  return best;
}

namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Sign of the turn o -> a -> b: 1 left, -1 right, 0 collinear.
int orientation(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const double c = cross(a - o, b - o);
  return (c > 0.0) - (c < 0.0);
}

bool onSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}

// Closed segments ab and cd share a point (touching counts: a footprint that touches itself is not simple).
bool segmentsMeet(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                  const Eigen::Vector2d& d) {
  const int o1 = orientation(a, b, c), o2 = orientation(a, b, d), o3 = orientation(c, d, a),
            o4 = orientation(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && onSegment(c, a, b)) || (o2 == 0 && onSegment(d, a, b)) ||
         (o3 == 0 && onSegment(a, c, d)) || (o4 == 0 && onSegment(b, c, d));
}

}  // namespace

std::string simplePolygonProblem(const std::vector<Eigen::Vector2d>& p) {
  const size_t n = p.size();
  for (size_t i = 0; i < n; ++i)
    if (p[i] == p[(i + 1) % n])
      return "repeats point " + std::to_string(i) + " as point " + std::to_string((i + 1) % n) +
             " (list each corner once; the polygon closes itself)";
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = p[i];
    const Eigen::Vector2d& b = p[(i + 1) % n];
    const Eigen::Vector2d& c = p[(i + 2) % n];
    // Adjacent edges only share their common corner, unless the outline turns back along itself.
    if (orientation(a, b, c) == 0 && (c - b).dot(b - a) < 0.0)
      return "folds back on itself at point " + std::to_string((i + 1) % n);
    for (size_t j = i + 2; j < n; ++j) {
      if ((j + 1) % n == i) continue;  // edge j ends where edge i starts: adjacent
      if (segmentsMeet(a, b, p[j], p[(j + 1) % n]))
        return "crosses itself (edge " + std::to_string(i) + "-" + std::to_string((i + 1) % n) +
               " meets edge " + std::to_string(j) + "-" + std::to_string((j + 1) % n) + ")";
    }
  }
  double area2 = 0.0;
  for (size_t i = 0; i < n; ++i) area2 += cross(p[i], p[(i + 1) % n]);
  if (area2 == 0.0) return "has zero area";
  return "";
}

}  // namespace tread
