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
  EXPECT_EQ(t->beam_count, 3600);
  int64_t road = 0, curb = 0;
  for (const auto& s : t->scans)
    for (uint8_t c : s.cls) {
      road += c == static_cast<uint8_t>(TruthLabel::Traversable);
      curb += c == static_cast<uint8_t>(TruthLabel::Obstacle);
    }
  // README: 2,336 road and 381 curb points. On 0.1 deg bins each has a bin of its own (on the VLP-16's
  // nominal 0.2 deg, 42 road and 8 curb points shared a bin with a point nearer its centre and were lost).
  EXPECT_EQ(road, 2336);
  EXPECT_EQ(curb, 381);
  // A point that does lose its bin is kept as a lost point, scored as an error: every labelled point counts.
  for (const auto& s : t->scans)
    for (const auto& lost : s.lost) {
      road += lost.cls == static_cast<uint8_t>(TruthLabel::Traversable);
      curb += lost.cls == static_cast<uint8_t>(TruthLabel::Obstacle);
    }
  EXPECT_EQ(road, 2336);
  EXPECT_EQ(curb, 381);
  EXPECT_EQ(t->typeName(1), "curb");
  // Each scan line knows its frame file, so that a message can name it.
  ASSERT_EQ(t->frame_files.size(), 10u);
  EXPECT_EQ(t->scans[0].frame, 0);
  EXPECT_EQ(t->scans[69].frame, 9);
  const std::string name = t->scanName(8);
  EXPECT_NE(name.find(t->frame_files[1]), std::string::npos) << name;
  EXPECT_NE(name.find(std::to_string(t->scans[8].stamp_ns)), std::string::npos) << name;
}

TEST(TruthLoader, SemanticKittiPointByPoint) {
  TREAD_REQUIRE_SHARED_DATA("semantickitti-00");
  auto map = LabelMap::load((test::sourceDir() / "data/label_maps/semantickitti.yaml").string());
  ASSERT_TRUE(map);
  const std::string dir = (test::sharedDataDir() / "semantickitti-00").string();
  EXPECT_TRUE(isPointLayout({{"layout", "points"}}));
  EXPECT_FALSE(isPointLayout({{"method", "baseline"}}));
  auto t = loadDatasetPointTruth(dir, *map, "0:124668");
  ASSERT_TRUE(t) << t.status().message();
  // Scan 0 (stamp 0) holds 124,668 points: records 0 and 1 of 65,536 points, the second padded.
  ASSERT_EQ(t->scans.size(), 2u);
  EXPECT_EQ(t->beam_count, kPointsPerRecord);
  EXPECT_EQ(t->scans[1].stamp_ns, 1);
  EXPECT_TRUE(t->point_records);
  ASSERT_EQ(t->frame_files.size(), 1u);
  EXPECT_EQ(t->scans[1].frame, 0);
  int64_t ground = 0, obstacle = 0, ignored_tail = 0;
  for (const auto& s : t->scans)
    for (uint8_t c : s.cls) {
      ground += c == static_cast<uint8_t>(TruthLabel::Traversable);
      obstacle += c == static_cast<uint8_t>(TruthLabel::Obstacle);
    }
  for (size_t b = 124668 - kPointsPerRecord; b < static_cast<size_t>(kPointsPerRecord); ++b)
    ignored_tail += t->scans[1].cls[b] == static_cast<uint8_t>(TruthLabel::Ignored);
  EXPECT_EQ(ignored_tail, 2 * kPointsPerRecord - 124668);
  // The data README: road 34,228, sidewalk 26,360, parking 3,268, terrain 2,964 (+ lane markings).
  EXPECT_GE(ground, 34228 + 26360 + 3268 + 2964);
  EXPECT_GT(obstacle, 50000);
  // A prediction of another point count for the labelled frame is refused naming it.
  auto other = loadDatasetPointTruth(dir, *map, "0:124000");
  ASSERT_FALSE(other);
  EXPECT_NE(other.status().message().find("000000.bin"), std::string::npos) << other.status().message();
  EXPECT_FALSE(loadDatasetPointTruth(dir, *map, "0-124668"));
}

TEST(TruthLoader, NotATruthFolder) {
  test::TempDir tmp;
  EXPECT_FALSE(isSimTruthFolder(tmp.path().string()));
  EXPECT_FALSE(loadSimTruth(tmp.path().string()));
}

}  // namespace
}  // namespace tread
