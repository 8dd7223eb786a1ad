#include "tread/eval/TruthLoader.hpp"

#include <gtest/gtest.h>

#include "TestData.hpp"

namespace tread {
namespace {

TEST(TruthLoader, CasiaLabelledFramesAsRingScans) {
  TREAD_REQUIRE_SHARED_DATA("casia-curb-vlp16");
  auto map = LabelMap::load((test::sourceDir() / "data/label_maps/casia.yaml").string());
  ASSERT_TRUE(map);
  auto t = loadDatasetTruth((test::sharedDataDir() / "casia-curb-vlp16").string(), *map);
  ASSERT_TRUE(t) << t.status().message();
  EXPECT_TRUE(t->dataset);
  EXPECT_EQ(t->scans.size(), 70u) << "10 labelled frames x rings 0-6";
  EXPECT_EQ(t->beam_count, 1800);
  int64_t road = 0, curb = 0;
  for (const auto& s : t->scans)
    for (uint8_t c : s.cls) {
      road += c == static_cast<uint8_t>(TruthLabel::Traversable);
      curb += c == static_cast<uint8_t>(TruthLabel::Obstacle);
    }
  // README: 2,336 road and 381 curb points; a few share an azimuth bin with a nearer point.
  EXPECT_GT(road, 2200);
  EXPECT_LE(road, 2336);
  EXPECT_GT(curb, 350);
  EXPECT_LE(curb, 381);
  EXPECT_EQ(t->typeName(1), "curb");
}

TEST(TruthLoader, NotATruthFolder) {
  test::TempDir tmp;
  EXPECT_FALSE(isSimTruthFolder(tmp.path().string()));
  EXPECT_FALSE(loadSimTruth(tmp.path().string()));
}

}  // namespace
}  // namespace tread
