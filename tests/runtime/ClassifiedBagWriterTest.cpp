#include "tread/runtime/ClassifiedBagWriter.hpp"

#include <gtest/gtest.h>

#include "TestData.hpp"
#include "tread/io/Bag.hpp"

namespace tread {
namespace {

PointCloud2Message cloudAt(int64_t stamp_ns) {
  PointCloud2Message m;
  m.stamp_ns = stamp_ns;
  m.frame_id = "odom";
  m.height = 1;
  m.width = 1;
  m.point_step = 4;
  m.row_step = 4;
  m.fields = {{"x", 0, 7, 1}};
  m.data = {0, 0, 128, 63};  // 1.0f
  m.is_dense = true;
  return m;
}

OccupancyGridMessage gridAt(int64_t stamp_ns) {
  OccupancyGridMessage m;
  m.stamp_ns = stamp_ns;
  m.frame_id = "odom";
  m.resolution = 0.05f;
  m.width = 3;
  m.height = 2;
  m.data = {-1, 0, 50, 100, 0, -1};
  return m;
}

TEST(ClassifiedBagWriter, WritesTheMessagesItIsGivenIntoASelfDescribingBag) {
  test::TempDir dir;
  auto w = ClassifiedBagWriter::create((dir / "out").string());
  ASSERT_TRUE(w) << w.status().message();
  ASSERT_TRUE((*w)->writeCloud(cloudAt(100)));
  ASSERT_TRUE((*w)->writeGrid(gridAt(100)));
  ASSERT_TRUE((*w)->writeCloud(cloudAt(200)));
  ASSERT_TRUE((*w)->close());
  EXPECT_EQ((*w)->cloudMessages(), 2);
  EXPECT_EQ((*w)->gridMessages(), 1);
  auto bag = BagReader::open((dir / "out").string());
  ASSERT_TRUE(bag) << bag.status().message();
  for (const BagTopic& t : (*bag)->topics()) {
    EXPECT_FALSE(t.message_definition.empty()) << t.name;
    EXPECT_EQ(t.definition_encoding, "ros2msg");
  }
  std::vector<std::pair<std::string, int64_t>> order;
  BagMessage msg;
  for (;;) {
    auto more = (*bag)->next(msg);
    ASSERT_TRUE(more);
    if (!*more) break;
    order.emplace_back(msg.topic, msg.log_time_ns);
    if (msg.topic == "/tread/grid") {
      auto g = decodeOccupancyGrid(msg.data);
      ASSERT_TRUE(g) << g.status().message();
      EXPECT_EQ(g->data, gridAt(100).data);
      EXPECT_EQ(g->width, 3u);
    } else {
      EXPECT_EQ(msg.topic, "/tread/classified_points");
      auto c = decodePointCloud2(msg.data);
      ASSERT_TRUE(c) << c.status().message();
      EXPECT_EQ(c->data, cloudAt(0).data);
    }
  }
  const std::vector<std::pair<std::string, int64_t>> expected = {
      {"/tread/classified_points", 100}, {"/tread/grid", 100}, {"/tread/classified_points", 200}};
  EXPECT_EQ(order, expected) << "logged at the header stamps, in the order written";
}

TEST(ClassifiedBagWriter, ADroppedWriterLeavesNoBag) {
  test::TempDir dir;
  {
    auto w = ClassifiedBagWriter::create((dir / "out").string());
    ASSERT_TRUE(w);
    ASSERT_TRUE((*w)->writeCloud(cloudAt(1)));
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  EXPECT_TRUE(test::strayEntries(dir.path(), {}).empty());
}

}  // namespace
}  // namespace tread
