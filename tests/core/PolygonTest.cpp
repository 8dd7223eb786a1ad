#include "tread/core/Polygon.hpp"

#include <gtest/gtest.h>

namespace tread {
namespace {

const std::vector<Eigen::Vector2d> kSquare = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
// An L shape (non-convex), listed clockwise.
const std::vector<Eigen::Vector2d> kL = {{0, 0}, {0, 2}, {1, 2}, {1, 1}, {2, 1}, {2, 0}};

TEST(Polygon, ContainsIsEvenOddForEitherOrientationAndConcaveShapes) {
  EXPECT_TRUE(polygonContains(kSquare, {1, 1}));
  EXPECT_FALSE(polygonContains(kSquare, {3, 1}));
  EXPECT_FALSE(polygonContains(kSquare, {1, -0.01}));
  EXPECT_TRUE(polygonContains(kL, {0.5, 1.5}));
  EXPECT_FALSE(polygonContains(kL, {1.5, 1.5}));  // the notch
  EXPECT_TRUE(polygonContains(kL, {1.5, 0.5}));
}

TEST(Polygon, DistanceToEdgesIsTheNearestEdgeInsideAndOutside) {
  EXPECT_DOUBLE_EQ(distanceToPolygonEdges(kSquare, {1, 1}), 1.0);
  EXPECT_DOUBLE_EQ(distanceToPolygonEdges(kSquare, {1, 0.25}), 0.25);
  EXPECT_DOUBLE_EQ(distanceToPolygonEdges(kSquare, {3, 1}), 1.0);
  EXPECT_NEAR(distanceToPolygonEdges(kSquare, {3, 3}), std::sqrt(2.0), 1e-12);  // nearest is a corner
  EXPECT_NEAR(distanceToPolygonEdges(kL, {1.5, 1.5}), 0.5, 1e-12);              // in the notch
}

}  // namespace
}  // namespace tread
