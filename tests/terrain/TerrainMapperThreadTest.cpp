// TerrainMapperThread: the terrain map built off the scan thread equals the one built in line, and a worker
// that is behind makes submit() drop scans instead of waiting.
#include "tread/terrain/TerrainMapperThread.hpp"

#include <gtest/gtest.h>

#include "KittiSequence.hpp"
#include "tread/terrain/TerrainTraining.hpp"

namespace tread {
namespace {

/// A forest from the labelled cells of the shared sequence (as `terrain3d train`).
TerrainForest kittiForest(const std::vector<test::KittiScanData>& seq) {
  TerrainMapper collector(ClassMapParams{}, nullptr);
  std::vector<std::vector<CellFeature>> updates;
  for (const auto& s : seq)
    if (collector.addScan(s.frame.points, s.pose, s.stamp_s, s.terrain))
      updates.push_back(collector.lastFeatures());
  std::vector<ForestSample> samples;
  for (const auto& l : labelCellFeatures(updates)) samples.push_back({l.feature.f, l.label});
  auto f = TerrainForest::train(samples);
  EXPECT_TRUE(f) << f.status().message();
  return f ? std::move(*f) : TerrainForest{};
}

TEST(TerrainMapperThread, BuildsTheSameMapAsTheMapperInLine) {
  TREAD_REQUIRE_SHARED_DATA("semantickitti-00");
  const auto seq = test::readKittiSequence();
  ASSERT_EQ(seq.size(), 6u);
  const TerrainForest forest = kittiForest(seq);
  TerrainMapper inline_mapper(ClassMapParams{}, &forest);
  for (const auto& s : seq) inline_mapper.addScan(s.frame.points, s.pose, s.stamp_s);
  TerrainMapperThread worker(ClassMapParams{}, forest, 8);
  EXPECT_EQ(worker.map(), nullptr);
  for (const auto& s : seq) EXPECT_TRUE(worker.submit(s.frame.points, s.pose, s.stamp_s));
  worker.drain();
  EXPECT_EQ(worker.processed(), 6u);
  EXPECT_EQ(worker.updates(), 6u);
  EXPECT_EQ(worker.dropped(), 0u);
  const auto map = worker.map();
  ASSERT_NE(map, nullptr);
  size_t cells = 0, differ = 0;
  inline_mapper.map().grid().forEach([&](const Eigen::Vector2i& g, const ClassCell& c) {
    ASSERT_TRUE(map->grid().inWindow(g));
    const ClassCell& d = map->grid().at(g);
    cells += c.views > 0;
    differ += c.views != d.views || c.p != d.p || c.locked != d.locked;
  });
  EXPECT_GT(cells, 5000u);
  EXPECT_EQ(differ, 0u);
}

TEST(TerrainMapperThread, AWorkerThatIsBehindMakesSubmitDropNotWait) {
  TREAD_REQUIRE_SHARED_DATA("semantickitti-00");
  const auto seq = test::readKittiSequence();
  ASSERT_EQ(seq.size(), 6u);
  const TerrainForest forest = kittiForest(seq);
  TerrainMapperThread worker(ClassMapParams{}, forest, 1);
  constexpr size_t kScans = 30;
  size_t accepted = 0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (size_t k = 0; k < kScans; ++k) {
    pose.translation().x() += 0.86;  // every scan an update (about 13 ms each): the worker falls behind
    accepted += worker.submit(seq.front().frame.points, pose, 0.1 * static_cast<double>(k));
  }
  worker.drain();
  std::printf("%zu scans submitted back to back: %zu processed, %zu dropped\n", kScans, worker.processed(),
              worker.dropped());
  EXPECT_EQ(accepted, worker.processed());
  EXPECT_EQ(worker.processed() + worker.dropped(), kScans);
  EXPECT_GT(worker.dropped(), 0u);
  EXPECT_NE(worker.map(), nullptr);
  EXPECT_THROW(TerrainMapperThread(ClassMapParams{}, forest, 0), std::invalid_argument);
}

}  // namespace
}  // namespace tread
