// TerrainTraining: area labels of cell features, and the sector-wise spatial cross-validation of the
// forest, on a synthetic scene and on the labelled SemanticKITTI scan 0 (the Table II figures of
// doc/terrain3d.md).
#include "tread/terrain/TerrainTraining.hpp"

#include <random>

#include <gtest/gtest.h>

#include "KittiSequence.hpp"
#include "tread/terrain/TerrainClassMap.hpp"

namespace tread {
namespace {

CellFeature feature(int x, int y, std::array<uint32_t, 4> counts, TerrainFeatureVector f = {}) {
  CellFeature c;
  c.cell = Eigen::Vector2i(x, y);
  c.label_counts = counts;
  c.f = f;
  c.points = 10;
  return c;
}

TEST(TerrainTraining, ACellsLabelledPointsLabelAllItsFeatures) {
  const std::vector<std::vector<CellFeature>> updates{
      {feature(0, 0, {0, 5, 0, 0}), feature(1, 0, {4, 0, 0, 1}), feature(2, 0, {2, 0, 0, 0})},
      {feature(0, 0, {}), feature(1, 0, {}), feature(3, 0, {})}};
  const auto l = labelCellFeatures(updates);
  // (0,0) grass twice; (1,0) street (4 of 5 = 0.8) twice; (2,0) too few labelled points; (3,0) none.
  ASSERT_EQ(l.size(), 4u);
  EXPECT_EQ(l[0].label, TerrainClass::Grass);
  EXPECT_EQ(l[1].label, TerrainClass::Street);
  EXPECT_EQ(l[2].label, TerrainClass::Grass);
  EXPECT_EQ(l[2].update, 1u);
  EXPECT_EQ(l[3].label, TerrainClass::Street);
  EXPECT_EQ(labelCellFeatures(updates, 0.9).size(), 2u);  // street at 0.8 is not pure enough
}

TEST(TerrainTraining, SectorCrossValidationScoresEverySectorOnce) {
  // Street cells dark, grass bright, in every direction: the folds separate them.
  std::mt19937 rng(2);
  std::normal_distribution<float> n(0.0f, 0.02f);
  std::vector<LabelledCellFeature> f;
  for (int x = -30; x < 30; ++x)
    for (int y = -30; y < 30; ++y) {
      const bool grass = (x + y) % 3 == 0;
      LabelledCellFeature c;
      c.feature.cell = Eigen::Vector2i(x, y);
      c.feature.f = grass ? TerrainFeatureVector{0.7f + n(rng), 0.5f + n(rng), 0.1f, 0.004f, 0.2f}
                          : TerrainFeatureVector{0.3f + n(rng), 0.2f + n(rng), 0.05f, 0.0001f, 0.05f};
      c.label = grass ? TerrainClass::Grass : TerrainClass::Street;
      f.push_back(c);
    }
  auto r = sectorCrossValidation(f, Eigen::Vector2d::Zero(), 8, ForestParams{}, ClassMapParams{});
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_EQ(r->per_feature.rowTotal(0) + r->per_feature.rowTotal(1), 3600);
  EXPECT_EQ(r->integrated.rowTotal(0) + r->integrated.rowTotal(1), 3600);
  EXPECT_GT(r->per_feature.rate(0, 0), 0.99);
  EXPECT_GT(r->integrated.rate(1, 1), 0.99);
  EXPECT_FALSE(sectorCrossValidation(f, Eigen::Vector2d::Zero(), 1, ForestParams{}, ClassMapParams{}));
}

TEST(TerrainTraining, SectorCrossValidationOnKittiScan0) {
  TREAD_REQUIRE_SHARED_DATA("semantickitti-00");
  const auto seq = test::readKittiSequence();
  ASSERT_EQ(seq.size(), 6u);
  // The features the map computes over the six scans (an update every d = 0.5 m; 0.86 m per scan), labelled
  // by area from scan 0's labelled points: as `tread terrain3d train` collects them.
  const ClassMapParams params;
  TerrainMapper mapper(params, nullptr);
  std::vector<std::vector<CellFeature>> updates;
  for (const auto& s : seq)
    if (mapper.addScan(s.frame.points, s.pose, s.stamp_s, s.terrain))
      updates.push_back(mapper.lastFeatures());
  const auto labelled = labelCellFeatures(updates);
  std::array<int, 4> per_class{};
  for (const auto& l : labelled) ++per_class[static_cast<size_t>(l.label)];
  auto r =
      sectorCrossValidation(labelled, seq.front().pose.translation().head<2>(), 8, ForestParams{}, params);
  ASSERT_TRUE(r) << r.status().message();
  std::printf(
      "KITTI scans 0-5, labels of scan 0: %zu labelled cell features (street %d, grass %d, dirt %d, other "
      "%d) "
      "in %zu updates; 8 azimuth sectors, smallest training set %zu\nintegrated (per cell, eq. 1):\n%sper "
      "feature:\n%s",
      labelled.size(), per_class[0], per_class[1], per_class[2], per_class[3], updates.size(),
      r->train_features_min, r->integrated.text().c_str(), r->per_feature.text().c_str());
  // Development figures, not tuned: the street and other rows are well separated; grass is rare here.
  EXPECT_GT(r->integrated.rate(0, 0), 0.8);
  EXPECT_GT(r->integrated.rate(3, 3), 0.6);
  EXPECT_EQ(per_class[2], 0);  // sequence 00 holds no dirt
}

}  // namespace
}  // namespace tread
