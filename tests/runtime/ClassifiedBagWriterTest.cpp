#include "tread/runtime/ClassifiedBagWriter.hpp"

#include <cstring>
#include <limits>

#include <gtest/gtest.h>

#include "TestData.hpp"
#include "tread/io/Bag.hpp"

namespace tread {
namespace {

ScanResult scanAt(int64_t stamp_ns) {
  ScanResult r;
  r.stamp_ns = stamp_ns;
  r.has_pose = true;
  r.point_odom = {
      {1.0f, 0.5f, 0.02f}, {std::numeric_limits<float>::quiet_NaN(), 0.0f, 0.0f}, {1.2f, -0.5f, 0.0f}};
  return r;
}

BeamDecisions decisions() {
  BeamDecisions d;
  d.reset(3);
  d.label = {labelCode(PredictedLabel::Obstacle), labelCode(PredictedLabel::Unknown),
             labelCode(PredictedLabel::Traversable)};
  d.score = {-0.3f, std::numeric_limits<float>::quiet_NaN(), 0.4f};
  d.margin = {-0.9f, std::numeric_limits<float>::quiet_NaN(), 0.8f};
  assignLevels(d, LevelParams{});
  return d;
}

float floatAt(const std::vector<uint8_t>& data, size_t at) {
  float v;
  std::memcpy(&v, data.data() + at, sizeof v);
  return v;
}

TEST(ClassifiedBagWriter, TheLabelledCloudHoldsEveryBeamWithAHitPoint) {
  const PointCloud2Message m = labelledPointCloud(scanAt(7), decisions(), "odom");
  EXPECT_EQ(m.width, 2u) << "the beam without a hit point is left out";
  EXPECT_EQ(m.height, 1u);
  EXPECT_EQ(m.row_step, m.width * m.point_step);
  ASSERT_EQ(m.data.size(), m.row_step);
  ASSERT_EQ(m.fields.size(), 6u);
  EXPECT_EQ(m.fields[4].name, "label");
  EXPECT_FLOAT_EQ(floatAt(m.data, 0), 1.0f);
  EXPECT_FLOAT_EQ(floatAt(m.data, 12), -0.3f);
  EXPECT_EQ(m.data[16], labelCode(PredictedLabel::Obstacle));
  EXPECT_EQ(m.data[17], labelCode(TraversabilityLevel::Obstacle));
  EXPECT_EQ(m.data[m.point_step + 16], labelCode(PredictedLabel::Traversable));
  EXPECT_EQ(m.data[m.point_step + 17], labelCode(TraversabilityLevel::Safe));
}

TEST(ClassifiedBagWriter, WritesTheGridAtItsRateAndASelfDescribingBag) {
  test::TempDir dir;
  ObstacleGrid grid;
  auto w = ClassifiedBagWriter::create((dir / "out").string());
  ASSERT_TRUE(w) << w.status().message();
  const BeamDecisions d = decisions();
  for (int k = 0; k < 6; ++k) {  // 10 Hz scans for 0.5 s: grids at 0, 0.2, 0.4 s and the last one at 0.5 s
    const ScanResult r = scanAt(k * 100'000'000LL);
    grid.addScan(r.stamp_ns, {0.0, 0.0}, r.point_odom, d);
    ASSERT_TRUE((*w)->addScan(r, d, grid));
  }
  ASSERT_TRUE((*w)->close(grid));
  EXPECT_EQ((*w)->cloudMessages(), 6);
  EXPECT_EQ((*w)->gridMessages(), 4);
  auto bag = BagReader::open((dir / "out").string());
  ASSERT_TRUE(bag) << bag.status().message();
  int grids = 0, clouds = 0;
  for (const BagTopic& t : (*bag)->topics()) {
    EXPECT_FALSE(t.message_definition.empty()) << t.name;
    EXPECT_EQ(t.definition_encoding, "ros2msg");
  }
  BagMessage msg;
  for (;;) {
    auto more = (*bag)->next(msg);
    ASSERT_TRUE(more);
    if (!*more) break;
    if (msg.topic == "/tread/grid") {
      auto g = decodeOccupancyGrid(msg.data);
      ASSERT_TRUE(g) << g.status().message();
      EXPECT_EQ(g->width, 400u);
      EXPECT_EQ(g->frame_id, "odom");
      EXPECT_EQ(g->data.size(), 400u * 400u);
      ++grids;
    } else {
      auto c = decodePointCloud2(msg.data);
      ASSERT_TRUE(c) << c.status().message();
      EXPECT_EQ(c->width, 2u);
      ++clouds;
    }
  }
  EXPECT_EQ(grids, 4);
  EXPECT_EQ(clouds, 6);
}

TEST(ClassifiedBagWriter, ADroppedWriterLeavesNoBagAndABadRateIsRefused) {
  test::TempDir dir;
  {
    auto w = ClassifiedBagWriter::create((dir / "out").string());
    ASSERT_TRUE(w);
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  ClassifiedBagOptions o;
  o.grid_rate_hz = 0.0;
  EXPECT_EQ(ClassifiedBagWriter::create((dir / "x").string(), o).status().code(), StatusCode::BadInput);
}

}  // namespace
}  // namespace tread
