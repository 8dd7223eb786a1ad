#pragma once
/// @file Polygon.hpp
/// Planar polygon tests shared by the footprint, the footprint collector and the material map.

#include <vector>

#include <Eigen/Core>

namespace tread {

/// True if p lies inside the polygon (even-odd rule; either orientation, convex or not).
bool polygonContains(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p);
/// Distance from p to the polygon's nearest edge (inside or outside) [same unit as the points].
double distanceToPolygonEdges(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p);

}  // namespace tread
