#include "tread/calib/CalibrationPlot.hpp"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

namespace tread {
namespace {

int countColour(const cv::Mat& img, int b, int g, int r) {
  int k = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const auto& p = img.at<cv::Vec3b>(y, x);
      if (p[0] == b && p[1] == g && p[2] == r) ++k;
    }
  return k;
}

TEST(CalibrationPlot, DrawsBeforeInRedAndAfterInBlue) {
  const SensorModel s = SensorModel::fromPreset(*findSensorPreset("urg04lx"), "front");
  std::vector<double> before(682, std::nan("")), after(682, std::nan(""));
  for (int i = 100; i < 500; ++i) {
    before[static_cast<size_t>(i)] = 0.01 * std::sin(i * 0.05);
    after[static_cast<size_t>(i)] = 0.0005 * std::sin(i * 0.3);
  }
  auto png = CalibrationPlot(640, 360).render(s, before, after);
  ASSERT_TRUE(png) << png.status().message();
  const cv::Mat img = cv::imdecode(*png, cv::IMREAD_COLOR);
  ASSERT_EQ(img.cols, 640);
  ASSERT_EQ(img.rows, 360);
  EXPECT_GT(countColour(img, 0, 0, 220), 200);
  EXPECT_GT(countColour(img, 220, 0, 0), 200);
}

TEST(CalibrationPlot, RejectsMismatchedSizes) {
  const SensorModel s = SensorModel::fromPreset(*findSensorPreset("urg04lx"), "front");
  std::vector<double> a(10, 0.0);
  auto png = CalibrationPlot().render(s, a, a);
  ASSERT_FALSE(png);
  EXPECT_EQ(png.status().code(), StatusCode::BadInput);
}

}  // namespace
}  // namespace tread
