#include "tread/core/RollingGrid.hpp"

#include <limits>

#include <gtest/gtest.h>

namespace tread {
namespace {

TEST(RollingGrid, CellsKeepTheirValueWhileInsideAndComeBackEmpty) {
  RollingGrid<int> g(0.5, 10);  // 5 m window centred on the origin
  const auto a = g.globalIndex(1.2, -0.7);
  ASSERT_TRUE(a);
  EXPECT_EQ(*a, Eigen::Vector2i(2, -2));
  ASSERT_TRUE(g.inWindow(*a));
  g.at(*a) = 7;
  g.moveTo(1.0, 0.0);  // two cells right: cell (2, -2) stays inside
  EXPECT_TRUE(g.inWindow(*a));
  EXPECT_EQ(g.at(*a), 7);
  g.moveTo(-2.0, 0.0);  // (2, -2) leaves on the right: its slot is cleared for the cells that enter
  EXPECT_FALSE(g.inWindow(*a));
  g.moveTo(0.0, 0.0);
  EXPECT_TRUE(g.inWindow(*a));
  EXPECT_EQ(g.at(*a), 0) << "a cell that left the window comes back empty";
}

TEST(RollingGrid, AJumpLongerThanTheWindowClearsEverything) {
  RollingGrid<int> g(1.0, 4);
  g.at(*g.globalIndex(0.5, 0.5)) = 3;
  g.moveTo(100.0, 100.0);
  g.moveTo(0.0, 0.0);
  EXPECT_EQ(g.at(*g.globalIndex(0.5, 0.5)), 0);
}

TEST(RollingGrid, MovingAlongYClearsTheRowsThatLeave) {
  RollingGrid<int> g(1.0, 4);  // cells -2 .. 1
  g.at({0, -2}) = 5;
  g.at({0, 1}) = 6;
  g.moveTo(0.0, 1.0);  // rows -1 .. 2: row -2 leaves
  EXPECT_EQ(g.at({0, 1}), 6);
  EXPECT_EQ(g.at({0, 2}), 0) << "the row that entered took row -2's slot, cleared";
}

TEST(RollingGrid, RefusesNonsenseAndFarPoints) {
  EXPECT_THROW(RollingGrid<int>(0.0, 10), std::invalid_argument);
  EXPECT_THROW(RollingGrid<int>(0.1, 0), std::invalid_argument);
  EXPECT_THROW(RollingGrid<int>(0.1, 20000), std::invalid_argument);
  RollingGrid<int> g(0.1, 10);
  EXPECT_FALSE(g.globalIndex(std::numeric_limits<double>::quiet_NaN(), 0.0));
  EXPECT_FALSE(g.globalIndex(1e12, 0.0));
  g.moveTo(std::numeric_limits<double>::quiet_NaN(), 0.0);  // no move
  EXPECT_EQ(g.origin(), Eigen::Vector2i(-5, -5));
}

}  // namespace
}  // namespace tread
