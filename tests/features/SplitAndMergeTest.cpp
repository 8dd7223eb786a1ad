#include "tread/features/SplitAndMerge.hpp"

#include <gtest/gtest.h>

namespace tread {
namespace {

std::vector<Eigen::Vector2d> polyline(const std::vector<Eigen::Vector2d>& vertices, double step) {
  std::vector<Eigen::Vector2d> pts;
  for (size_t v = 0; v + 1 < vertices.size(); ++v) {
    const Eigen::Vector2d a = vertices[v], b = vertices[v + 1];
    const int n = static_cast<int>(std::round((b - a).norm() / step));
    for (int k = 0; k < n; ++k) pts.push_back(a + (b - a) * (static_cast<double>(k) / n));
  }
  pts.push_back(vertices.back());
  return pts;
}

TEST(SplitAndMerge, StraightLineIsOneSegment) {
  SplitAndMerge sm(SegmentationConfig{});
  std::vector<LineSegment> segs;
  const auto pts = polyline({{0, 0}, {2, 0.2}}, 0.01);
  sm.segment(pts, segs);
  ASSERT_EQ(segs.size(), 1u);
  EXPECT_EQ(segs[0].first, 0);
  EXPECT_EQ(segs[0].last, static_cast<int>(pts.size()) - 1);
  EXPECT_NEAR(segs[0].slopeAngle(), std::atan2(0.2, 2.0), 1e-9);
  EXPECT_LT(segs[0].max_deviation, 1e-9);
}

TEST(SplitAndMerge, StepPolylineRecoversItsThreePieces) {
  // Floor, a 10 cm vertical rise over 2 cm, floor again: vertices at x = 1.0 and 1.02.
  SplitAndMerge sm(SegmentationConfig{});
  std::vector<LineSegment> segs;
  const auto pts = polyline({{0, 0}, {1.0, 0}, {1.02, 0.1}, {2.0, 0.1}}, 0.005);
  sm.segment(pts, segs);
  ASSERT_EQ(segs.size(), 3u);
  EXPECT_NEAR(pts[static_cast<size_t>(segs[0].last)].x(), 1.0, 0.006);
  EXPECT_NEAR(pts[static_cast<size_t>(segs[2].first)].x(), 1.02, 0.006);
  EXPECT_NEAR(segs[0].slopeAngle(), 0.0, 1e-6);
  EXPECT_NEAR(segs[2].slopeAngle(), 0.0, 1e-6);
  EXPECT_GT(std::abs(segs[1].slopeAngle()), 1.0);
}

TEST(SplitAndMerge, CornerOfAnLSplitsAtTheVertex) {
  SplitAndMerge sm(SegmentationConfig{});
  std::vector<LineSegment> segs;
  const auto pts = polyline({{0, 0}, {1, 0}, {1, 1}}, 0.01);
  sm.segment(pts, segs);
  ASSERT_EQ(segs.size(), 2u);
  EXPECT_EQ(segs[0].last, segs[1].first);  // the corner is shared
  EXPECT_NEAR(pts[static_cast<size_t>(segs[0].last)].x(), 1.0, 1e-9);
  EXPECT_NEAR(pts[static_cast<size_t>(segs[0].last)].y(), 0.0, 1e-9);
}

TEST(SplitAndMerge, GapsStartNewRunsAndShortRunsAreDropped) {
  SegmentationConfig c;
  c.max_gap = 0.1;
  c.min_points = 3;
  SplitAndMerge sm(c);
  std::vector<LineSegment> segs;
  auto pts = polyline({{0, 0}, {1, 0}}, 0.01);
  pts.push_back({1.5, 0});  // isolated point after a 0.5 m gap
  const auto tail = polyline({{2.0, 0}, {3.0, 0}}, 0.01);
  pts.insert(pts.end(), tail.begin(), tail.end());
  sm.segment(pts, segs);
  ASSERT_EQ(segs.size(), 2u);
  EXPECT_NEAR(pts[static_cast<size_t>(segs[0].last)].x(), 1.0, 1e-9);
  EXPECT_NEAR(pts[static_cast<size_t>(segs[1].first)].x(), 2.0, 1e-9);
}

TEST(SplitAndMerge, NoiseWithinToleranceDoesNotSplit) {
  SegmentationConfig c;
  c.tolerance = 0.02;
  SplitAndMerge sm(c);
  std::vector<LineSegment> segs;
  auto pts = polyline({{0, 0}, {2, 0}}, 0.01);
  for (size_t i = 0; i < pts.size(); ++i) pts[i].y() += (i % 2 ? 0.008 : -0.008);
  sm.segment(pts, segs);
  EXPECT_EQ(segs.size(), 1u);
}

TEST(SplitAndMerge, EmptyAndTinyInputs) {
  SplitAndMerge sm(SegmentationConfig{});
  std::vector<LineSegment> segs;
  sm.segment({}, segs);
  EXPECT_TRUE(segs.empty());
  const std::vector<Eigen::Vector2d> one = {{0, 0}};
  sm.segment(one, segs);
  EXPECT_TRUE(segs.empty());
}

}  // namespace
}  // namespace tread
