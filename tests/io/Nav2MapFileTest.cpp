#include "tread/io/Nav2MapFile.hpp"

#include <filesystem>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include <opencv2/imgcodecs.hpp>

#include "TestData.hpp"

namespace tread {
namespace {

TEST(Nav2MapFile, TrinaryPixelsFollowMapSaver) {
  const Nav2MapOptions o;  // 0.65 / 0.196 -> 65 / 20
  EXPECT_EQ(nav2TrinaryPixel(kOccupancyUnknown, o), 205);
  EXPECT_EQ(nav2TrinaryPixel(0, o), 254);
  EXPECT_EQ(nav2TrinaryPixel(20, o), 254);
  EXPECT_EQ(nav2TrinaryPixel(21, o), 205);
  EXPECT_EQ(nav2TrinaryPixel(50, o), 205) << "risky is neither free nor occupied for nav2";
  EXPECT_EQ(nav2TrinaryPixel(65, o), 0);
  EXPECT_EQ(nav2TrinaryPixel(100, o), 0);
}

TEST(Nav2MapFile, RowZeroOfThePgmIsTheLargestYAndTheOriginTheLowerLeftPixel) {
  test::TempDir dir;
  OccupancyRaster r;
  r.resolution = 0.05;
  r.origin_x = -1.25;
  r.origin_y = 2.5;
  r.width = 3;
  r.height = 2;
  r.values = {100, 0, -1,  // row 0: lowest y
              50,  0, 0};
  ASSERT_TRUE(writeNav2Map((dir / "map").string(), r));
  const cv::Mat img = cv::imread((dir / "map.pgm").string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(img.empty());
  ASSERT_EQ(img.type(), CV_8UC1);
  ASSERT_EQ(img.cols, 3);
  ASSERT_EQ(img.rows, 2);
  EXPECT_EQ(img.at<uint8_t>(1, 0), 0) << "the occupied lowest-y cell is the bottom-left pixel";
  EXPECT_EQ(img.at<uint8_t>(1, 1), 254);
  EXPECT_EQ(img.at<uint8_t>(1, 2), 205);
  EXPECT_EQ(img.at<uint8_t>(0, 0), 205);
  EXPECT_EQ(test::readBytes(dir / "map.pgm").substr(0, 2), "P5");
  const YAML::Node y = YAML::LoadFile((dir / "map.yaml").string());
  EXPECT_EQ(y["image"].as<std::string>(), "map.pgm");
  EXPECT_EQ(y["mode"].as<std::string>(), "trinary");
  EXPECT_DOUBLE_EQ(y["resolution"].as<double>(), 0.05);
  EXPECT_DOUBLE_EQ(y["origin"][0].as<double>(), -1.25);
  EXPECT_DOUBLE_EQ(y["origin"][1].as<double>(), 2.5);
  EXPECT_DOUBLE_EQ(y["origin"][2].as<double>(), 0.0);
  EXPECT_EQ(y["negate"].as<int>(), 0);
  EXPECT_DOUBLE_EQ(y["occupied_thresh"].as<double>(), 0.65);
  EXPECT_DOUBLE_EQ(y["free_thresh"].as<double>(), 0.196);
}

TEST(Nav2MapFile, AnEmptyOrInconsistentMapWritesNothing) {
  test::TempDir dir;
  OccupancyRaster r;
  EXPECT_EQ(writeNav2Map((dir / "m").string(), r).code(), StatusCode::BadInput);
  r.width = 2;
  r.height = 2;
  r.values = {0, 0, 0};
  EXPECT_EQ(writeNav2Map((dir / "m").string(), r).code(), StatusCode::BadInput);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

}  // namespace
}  // namespace tread
