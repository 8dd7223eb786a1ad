#include "tread/calib/CalibrationPlot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace tread {

Expected<std::vector<uint8_t>> CalibrationPlot::render(const SensorModel& sensor,
                                                       std::span<const double> before,
                                                       std::span<const double> after) const {
  const int n = sensor.beamCount();
  if (static_cast<int>(before.size()) != n || static_cast<int>(after.size()) != n)
    return Status::badInput("plot: per-beam heights do not match the beam count " + std::to_string(n));
  const int w = std::max(200, width_), h = std::max(150, height_);
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 70, right = 20, top = 30, bottom = 50;
  double lim = 0.005;
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<size_t>(i);
    if (std::isfinite(before[ii])) lim = std::max(lim, std::abs(before[ii]));
    if (std::isfinite(after[ii])) lim = std::max(lim, std::abs(after[ii]));
  }
  lim = std::ceil(lim * 1000.0 / 5.0) * 5.0 / 1000.0;  // round the axis up to 5 mm
  const double a0 = sensor.angles().front(), a1 = sensor.angles().back();
  auto px = [&](double angle) {
    return left + static_cast<int>(
                      std::lround((angle - a0) / (a1 - a0 == 0.0 ? 1.0 : a1 - a0) * (w - left - right)));
  };
  auto py = [&](double z) {
    return top + static_cast<int>(std::lround((lim - z) / (2.0 * lim) * (h - top - bottom)));
  };
  cv::rectangle(img, {left, top}, {w - right, h - bottom}, cv::Scalar(0, 0, 0), 1);
  cv::line(img, {left, py(0.0)}, {w - right, py(0.0)}, cv::Scalar(160, 160, 160), 1);
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  char buf[64];
  for (double z : {-lim, -lim / 2, 0.0, lim / 2, lim}) {
    std::snprintf(buf, sizeof buf, "%+.1f", z * 1000.0);
    cv::putText(img, buf, {5, py(z) + 4}, font, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  for (int k = 0; k <= 4; ++k) {
    const double a = a0 + (a1 - a0) * k / 4.0;
    std::snprintf(buf, sizeof buf, "%.0f", a * 180.0 / std::numbers::pi);
    cv::putText(img, buf, {px(a) - 12, h - bottom + 18}, font, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  cv::putText(img, "beam angle [deg]", {w / 2 - 60, h - 10}, font, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(img, "floor height [mm]: before (red), after (blue)", {left, 20}, font, 0.5,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  auto curve = [&](std::span<const double> z, const cv::Scalar& colour) {
    for (int i = 0; i < n; ++i) {
      const auto ii = static_cast<size_t>(i);
      if (!std::isfinite(z[ii])) continue;
      cv::circle(img, {px(sensor.angles()[ii]), py(z[ii])}, 1, colour, cv::FILLED);
    }
  };
  curve(before, cv::Scalar(0, 0, 220));  // BGR: red
  curve(after, cv::Scalar(220, 0, 0));   // blue
  std::vector<uint8_t> png;
  if (!cv::imencode(".png", img, png)) return Status::internal("plot: PNG encoding failed");
  return png;
}

}  // namespace tread
