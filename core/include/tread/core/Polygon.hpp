#pragma once
/// @file Polygon.hpp
/// Planar polygon tests shared by the footprint, the footprint collector and the material map.

#include <string>
#include <vector>

#include <Eigen/Core>

namespace tread {

/// True if p lies inside the polygon (even-odd rule; either orientation, convex or not).
bool polygonContains(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p);
/// Distance from p to the polygon's nearest edge (inside or outside) [same unit as the points].
double distanceToPolygonEdges(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p);
/// Why the polygon is not simple (a repeated corner, an outline that folds back or crosses itself, zero
/// area), or "" if it is. The even-odd inside test of a crossing polygon depends on the rule, so footprints
/// and material regions must be simple.
std::string simplePolygonProblem(const std::vector<Eigen::Vector2d>& polygon);

}  // namespace tread
