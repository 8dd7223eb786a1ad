// TerrainClassMap and TerrainMapper: the smoothed votes, the Bayes fusion (eq. 1) written out by hand, the
// lock and reset rules, and the update every d of travel.
#include "tread/terrain/TerrainClassMap.hpp"

#include <random>

#include <gtest/gtest.h>

namespace tread {
namespace {

constexpr std::array<bool, 4> kAll{true, true, true, true};
constexpr std::array<bool, 4> kNoDirt{true, true, false, true};

TEST(TerrainClassMap, SmoothsTheVotesOverTheClassesInUse) {
  const auto l = TerrainClassMap::smoothedVotes({6, 0, 0, 0}, 6, kAll);
  EXPECT_FLOAT_EQ(l[0], 7.0f / 10);
  EXPECT_FLOAT_EQ(l[1], 1.0f / 10);
  const auto m = TerrainClassMap::smoothedVotes({2, 3, 0, 1}, 6, kNoDirt);
  EXPECT_FLOAT_EQ(m[0], 3.0f / 9);
  EXPECT_FLOAT_EQ(m[1], 4.0f / 9);
  EXPECT_EQ(m[2], 0.0f);
  EXPECT_FLOAT_EQ(m[3], 2.0f / 9);
  EXPECT_FLOAT_EQ(m[0] + m[1] + m[3], 1.0f);
}

TEST(TerrainClassMap, FusesByBayesRuleWithAUniformPrior) {
  ClassMapParams p;
  p.size = 10;
  TerrainClassMap map(p);
  const Eigen::Vector2i g(0, 0);
  EXPECT_EQ(map.classAt(0.1, 0.1), std::nullopt);
  const std::array<float, 4> a{0.5f, 0.3f, 0.0f, 0.2f}, b{0.2f, 0.6f, 0.0f, 0.2f};
  ASSERT_TRUE(map.fuse(g, a));
  const ClassCell* c = map.cellAt(0.1, 0.1);
  // After one feature, with the uniform prior: P(c | f1) itself.
  EXPECT_NEAR(c->p[0], 0.5, 1e-6);
  EXPECT_EQ(c->p[2], 0.0f);
  ASSERT_TRUE(map.fuse(g, b));
  // eta * P(c | f2) P(c | f1) / P(c): 0.10, 0.18, 0.04 normalised.
  EXPECT_NEAR(c->p[0], 0.10 / 0.32, 1e-6);
  EXPECT_NEAR(c->p[1], 0.18 / 0.32, 1e-6);
  EXPECT_NEAR(c->p[3], 0.04 / 0.32, 1e-6);
  EXPECT_EQ(c->views, 2);
  EXPECT_EQ(map.classAt(0.1, 0.1), TerrainClass::Grass);
  EXPECT_FALSE(map.fuse(Eigen::Vector2i(100, 0), a));  // outside the window
}

TEST(TerrainClassMap, OneScansZeroVotesDoNotLockAClassOut) {
  ClassMapParams p;
  p.size = 4;
  p.lock_views = 1000;
  TerrainClassMap map(p);
  const Eigen::Vector2i g(0, 0);
  // Twenty updates all for street, then grass wins back within as many.
  for (int i = 0; i < 20; ++i) map.fuse(g, TerrainClassMap::smoothedVotes({6, 0, 0, 0}, 6, kNoDirt));
  EXPECT_EQ(map.classAt(0.1, 0.1), TerrainClass::Street);
  EXPECT_GT(map.cellAt(0.1, 0.1)->p[1], 0.0f);
  int n = 0;
  while (map.classAt(0.1, 0.1) != TerrainClass::Grass && n < 40) {
    map.fuse(g, TerrainClassMap::smoothedVotes({0, 6, 0, 0}, 6, kNoDirt));
    ++n;
  }
  EXPECT_EQ(map.classAt(0.1, 0.1), TerrainClass::Grass);
}

TEST(TerrainClassMap, LocksACellSeenMoreThanTenTimesAboveNinetyPercentAndResetsEveryTSeconds) {
  ClassMapParams p;
  p.size = 4;
  p.reset_period = 5.0;
  TerrainClassMap map(p);
  const Eigen::Vector2i g(0, 0);
  const auto street = TerrainClassMap::smoothedVotes({5, 1, 0, 0}, 6, kAll);
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(map.fuse(g, street));
  EXPECT_GT(map.cellAt(0.1, 0.1)->p[0], 0.9f);
  EXPECT_FALSE(map.cellAt(0.1, 0.1)->locked);  // seen 10 times: not more than 10
  ASSERT_TRUE(map.fuse(g, street));
  EXPECT_TRUE(map.cellAt(0.1, 0.1)->locked);
  const ClassCell before = *map.cellAt(0.1, 0.1);
  EXPECT_FALSE(map.fuse(g, TerrainClassMap::smoothedVotes({0, 6, 0, 0}, 6, kAll)));
  EXPECT_EQ(map.cellAt(0.1, 0.1)->p, before.p);
  // A cell with an uncertain class is not locked however often it is seen.
  for (int i = 0; i < 30; ++i)
    map.fuse(Eigen::Vector2i(1, 0), TerrainClassMap::smoothedVotes({3, 3, 0, 0}, 6, kAll));
  EXPECT_FALSE(map.cellAt(0.3, 0.1)->locked);
  EXPECT_EQ(map.resetLockedIfDue(100.0), 0u);  // starts the clock
  EXPECT_EQ(map.resetLockedIfDue(104.9), 0u);
  EXPECT_EQ(map.resetLockedIfDue(105.0), 1u);
  EXPECT_EQ(map.cellAt(0.1, 0.1)->views, 0);
  EXPECT_EQ(map.classAt(0.1, 0.1), std::nullopt);
  EXPECT_EQ(map.cellAt(0.3, 0.1)->views, 30);  // unlocked cells keep their state
}

TEST(TerrainMapper, UpdatesAtTheFirstScanAndThenEveryDOfTravel) {
  // A forest that tells bright from dark cells.
  std::vector<ForestSample> s;
  std::mt19937 rng(1);
  std::normal_distribution<float> n(0.0f, 0.01f);
  for (int i = 0; i < 300; ++i) {
    s.push_back({{0.2f + n(rng), 0.2f + n(rng), 0.01f, 1e-5f, 0.01f}, TerrainClass::Street});
    s.push_back({{0.8f + n(rng), 0.8f + n(rng), 0.01f, 1e-5f, 0.01f}, TerrainClass::Grass});
  }
  auto forest = TerrainForest::train(s);
  ASSERT_TRUE(forest);
  ClassMapParams p;
  p.size = 50;
  TerrainMapper mapper(p, &*forest);
  // Flat ground: dark for x < 0, bright for x >= 0, 20 points per cell.
  std::vector<DatasetPoint> pts;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 20; ++k) {
        DatasetPoint q;
        const float x = -4.0f + 0.2f * static_cast<float>(i) + 0.01f * static_cast<float>(k % 10) + 0.05f;
        q.xyz = Eigen::Vector3f(
            x, -1.0f + 0.2f * static_cast<float>(j) + 0.01f * static_cast<float>(k / 10) + 0.05f, -1.7f);
        q.intensity = x < 0.0f ? 0.2f : 0.8f;
        pts.push_back(q);
      }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  EXPECT_TRUE(mapper.addScan(pts, pose, 0.0));
  EXPECT_EQ(mapper.lastUpdate().features, 400u);
  EXPECT_EQ(mapper.map().classAt(-2.0, 0.0), TerrainClass::Street);
  EXPECT_EQ(mapper.map().classAt(2.0, 0.0), TerrainClass::Grass);
  pose.translation().x() = 0.3;
  EXPECT_FALSE(mapper.addScan(pts, pose, 0.1));  // 0.3 m < d
  pose.translation().x() = 0.6;
  EXPECT_TRUE(mapper.addScan(pts, pose, 0.2));  // 0.6 m travelled
  // The two scans since the first update make one feature per cell: cells only the first scan saw keep one
  // view.
  EXPECT_EQ(mapper.map().cellAt(-3.9, 0.0)->views, 1);
  EXPECT_EQ(mapper.map().cellAt(2.0, 0.0)->views, 2);
  EXPECT_EQ(mapper.map().classAt(2.0, 0.0), TerrainClass::Grass);
}

}  // namespace
}  // namespace tread
