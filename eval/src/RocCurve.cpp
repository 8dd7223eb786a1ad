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

namespace {

constexpr int kRocSize = 640;   // image width and height [px]
constexpr int kRocMargin = 60;  // plot area inset from every image edge [px]
constexpr int kLegendPad = 8;   // inside the legend box, and its gap to the plot frame [px]
constexpr int kSwatch = 20;     // colour swatch length [px]
constexpr int kSwatchGap = 6;   // swatch to text [px]
constexpr int kLineGap = 8;     // between entries [px]
constexpr int kImageInset = 2;  // the box never touches the image edge [px]
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kLegendScales[] = {0.45, 0.4, 0.35, 0.3};  // tried in order until the widest label fits

}  // namespace

RocLegendLayout rocLegendLayout(const std::vector<std::string>& labels, int image_width, int image_height) {
  RocLegendLayout out;
  const int max_width = image_width - 2 * kImageInset;
  const int max_text = max_width - 2 * kLegendPad - kSwatch - kSwatchGap;
  std::vector<std::string> text = labels;
  auto widest = [&](double scale, int& ascent, int& descent) {
    int w = 0;
    ascent = descent = 0;
    for (const std::string& t : text) {
      int base = 0;
      const cv::Size sz = cv::getTextSize(t, kFont, scale, 1, &base);
      w = std::max(w, sz.width);
      ascent = std::max(ascent, sz.height);
      descent = std::max(descent, base);
    }
    return w;
  };
  int ascent = 0, descent = 0, text_width = 0;
  for (double scale : kLegendScales) {
    out.font_scale = scale;
    text_width = widest(scale, ascent, descent);
    const int n = static_cast<int>(text.size());
    const int height = 2 * kLegendPad + n * (ascent + descent) + std::max(0, n - 1) * kLineGap;
    if (text_width <= max_text && height <= image_height - 2 * kImageInset) break;
  }
  // Even the smallest font is too wide: shorten the long labels in the middle (a name's start and the AUC at
  // its end are what tells the curves apart), keeping as many characters as fit.
  for (std::string& t : text) {
    int base = 0;
    const std::string whole = t;
    for (size_t keep = whole.size(); cv::getTextSize(t, kFont, out.font_scale, 1, &base).width > max_text;) {
      if (keep == 0) break;
      --keep;
      t = whole.substr(0, keep / 2) + "..." + whole.substr(whole.size() - (keep - keep / 2));
    }
  }
  text_width = widest(out.font_scale, ascent, descent);
  const int line = ascent + descent + kLineGap;
  const int n = static_cast<int>(text.size());
  out.width = 2 * kLegendPad + kSwatch + kSwatchGap + text_width;
  out.height = 2 * kLegendPad + n * (ascent + descent) + std::max(0, n - 1) * kLineGap;
  // Lower right of the plot, moved left (then up) as far as needed to stay inside the image.
  const int plot_right = image_width - kRocMargin, plot_bottom = image_height - kRocMargin;
  out.left = std::max(kImageInset,
                      std::min(plot_right - kLegendPad - out.width, image_width - kImageInset - out.width));
  out.top = std::max(
      kImageInset, std::min(plot_bottom - kLegendPad - out.height, image_height - kImageInset - out.height));
  for (int i = 0; i < n; ++i) {
    RocLegendEntry e;
    e.text = text[static_cast<size_t>(i)];
    int base = 0;
    const cv::Size sz = cv::getTextSize(e.text, kFont, out.font_scale, 1, &base);
    e.text_width = sz.width;
    e.text_ascent = sz.height;
    e.text_descent = base;
    e.swatch_x = out.left + kLegendPad;
    e.text_x = e.swatch_x + kSwatch + kSwatchGap;
    e.baseline = out.top + kLegendPad + ascent + i * line;
    out.entries.push_back(std::move(e));
  }
  return out;
}

Status writeRocPng(const std::string& path, const std::vector<RocCurve>& curves,
                   const std::vector<std::string>& names) {
  if (curves.size() != names.size()) return Status::badInput(path + ": one name per ROC curve needed");
  constexpr int kSize = kRocSize;
  constexpr int kMargin = kRocMargin;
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
  std::vector<std::string> labels;
  for (size_t c = 0; c < curves.size(); ++c) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "  AUC %.4f", curves[c].auc());
    labels.push_back(names[c] + buf);
  }
  for (size_t c = 0; c < curves.size(); ++c) {
    const auto& pts = curves[c].points();
    for (size_t i = 1; i < pts.size(); ++i)
      cv::line(img, px(pts[i - 1].first, pts[i - 1].second), px(pts[i].first, pts[i].second),
               colours[c % std::size(colours)], 2, cv::LINE_AA);
  }
  // The legend over the curves, on white, so that it stays readable where a curve passes under it.
  const RocLegendLayout legend = rocLegendLayout(labels, kSize, kSize);
  if (!legend.entries.empty()) {
    const cv::Rect box(legend.left, legend.top, legend.width, legend.height);
    cv::rectangle(img, box, cv::Scalar(255, 255, 255), cv::FILLED);
    cv::rectangle(img, box, cv::Scalar(160, 160, 160), 1);
  }
  for (size_t c = 0; c < legend.entries.size(); ++c) {
    const RocLegendEntry& e = legend.entries[c];
    const int y = e.baseline - e.text_ascent / 2;
    cv::line(img, {e.swatch_x, y}, {e.swatch_x + kSwatch, y}, colours[c % std::size(colours)], 2,
             cv::LINE_AA);
    cv::putText(img, e.text, {e.text_x, e.baseline}, kFont, legend.font_scale, black, 1, cv::LINE_AA);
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
