#include "tread/eval/RocCurve.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tread/io/AtomicFile.hpp"

namespace tread {

RocCurve RocCurve::compute(std::vector<std::pair<float, bool>> samples) {
  RocCurve c;
  for (const auto& s : samples) ++(s.second ? c.positives_ : c.negatives_);
  if (c.positives_ == 0 || c.negatives_ == 0) {
    c.auc_ = std::numeric_limits<double>::quiet_NaN();
    return c;
  }
  std::sort(samples.begin(), samples.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  const double np = static_cast<double>(c.positives_);
  const double nn = static_cast<double>(c.negatives_);
  int64_t tp = 0;
  int64_t fp = 0;
  c.points_.emplace_back(0.0, 0.0);
  double auc = 0.0;
  for (size_t i = 0; i < samples.size();) {
    // One step per distinct score: ties move diagonally, which gives them half credit.
    size_t j = i;
    while (j < samples.size() && samples[j].first == samples[i].first) {
      ++(samples[j].second ? tp : fp);
      ++j;
    }
    const auto [x0, y0] = c.points_.back();
    const double x1 = static_cast<double>(fp) / nn;
    const double y1 = static_cast<double>(tp) / np;
    auc += (x1 - x0) * 0.5 * (y0 + y1);
    c.points_.emplace_back(x1, y1);
    i = j;
  }
  c.auc_ = auc;
  return c;
}

Status writeRocPng(const std::string& path, const std::vector<RocCurve>& curves,
                   const std::vector<std::string>& names) {
  if (curves.size() != names.size()) return Status::badInput(path + ": one name per ROC curve needed");
  constexpr int kSize = 640;
  constexpr int kMargin = 60;
  constexpr int kPlot = kSize - 2 * kMargin;
  cv::Mat img(kSize, kSize, CV_8UC3, cv::Scalar(255, 255, 255));
  auto px = [&](double fpr, double tpr) {
    return cv::Point(kMargin + static_cast<int>(std::lround(fpr * kPlot)),
                     kSize - kMargin - static_cast<int>(std::lround(tpr * kPlot)));
  };
  const cv::Scalar grid(220, 220, 220);
  const cv::Scalar black(0, 0, 0);
  for (int t = 0; t <= 10; ++t) {
    const double v = t / 10.0;
    cv::line(img, px(v, 0), px(v, 1), grid, 1);
    cv::line(img, px(0, v), px(1, v), grid, 1);
    char buf[16];
    std::snprintf(buf, sizeof buf, "%.1f", v);
    if (t % 2 == 0) {
      cv::putText(img, buf, px(v, 0) + cv::Point(-12, 20), cv::FONT_HERSHEY_SIMPLEX, 0.4, black, 1,
                  cv::LINE_AA);
      cv::putText(img, buf, px(0, v) + cv::Point(-35, 5), cv::FONT_HERSHEY_SIMPLEX, 0.4, black, 1,
                  cv::LINE_AA);
    }
  }
  cv::rectangle(img, px(0, 1), px(1, 0), black, 1);
  cv::line(img, px(0, 0), px(1, 1), cv::Scalar(160, 160, 160), 1, cv::LINE_AA);
  cv::putText(img, "false positive rate (1 - specificity: obstacles missed)", cv::Point(kMargin, kSize - 18),
              cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
  cv::putText(img, "true positive rate (recall, traversable)", cv::Point(kMargin, 30),
              cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
  const cv::Scalar colours[] = {{200, 80, 0},  {0, 0, 200},   {0, 150, 0},
                                {150, 0, 150}, {0, 140, 200}, {90, 90, 90}};
  for (size_t c = 0; c < curves.size(); ++c) {
    const cv::Scalar col = colours[c % std::size(colours)];
    const auto& pts = curves[c].points();
    for (size_t i = 1; i < pts.size(); ++i)
      cv::line(img, px(pts[i - 1].first, pts[i - 1].second), px(pts[i].first, pts[i].second), col, 2,
               cv::LINE_AA);
    char buf[64];
    std::snprintf(buf, sizeof buf, "AUC %.4f", curves[c].auc());
    const cv::Point at = px(0.45, 0.05) + cv::Point(0, -22 * static_cast<int>(curves.size() - 1 - c));
    cv::line(img, at + cv::Point(0, -4), at + cv::Point(20, -4), col, 2, cv::LINE_AA);
    cv::putText(img, names[c] + "  " + buf, at + cv::Point(26, 0), cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1,
                cv::LINE_AA);
  }
  std::vector<uint8_t> png;
  try {
    if (!cv::imencode(".png", img, png)) return Status::ioError(path + ": PNG encoding failed");
  } catch (const cv::Exception& e) {
    return Status::ioError(path + ": PNG encoding failed: " + e.what());
  }
  return writeFileAtomic(path, std::span<const uint8_t>(png.data(), png.size()));
}

}  // namespace tread
