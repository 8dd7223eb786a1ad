#include "tread/svdd/BoundaryPlot.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tread/io/AtomicFile.hpp"

namespace tread {

namespace {

constexpr int kPanel = 520;           ///< panel side [px]
constexpr int kMargin = 70;           ///< room for the axis labels [px]
constexpr double kTitleScale = 0.45;  ///< a panel title's font scale when it fits over the panel
constexpr int kTitle = 40;            ///< room for the panel title [px]
constexpr int kGrid = 200;            ///< boundary evaluation grid per axis

const cv::Scalar kColours[] = {{200, 60, 20}, {30, 120, 230}, {40, 160, 40}, {150, 40, 160}, {20, 170, 200}};
const cv::Scalar kBlack{0, 0, 0};

/// The heights (residual, step, score) are shown in cm; d and r are ratios.
double displayUnit(const FeatureScale& s) {
  return (s.name == "d" || s.name == "r") ? 1.0 : 100.0;
}
/// The plotted value of a raw feature: t(x) in display units.
double display(const FeatureScale& s, double raw) {
  const double x = displayUnit(s) * raw;
  return s.transform == FeatureTransform::Sqrt ? std::sqrt(std::max(x, 0.0)) : x;
}
double rawOf(const FeatureScale& s, double shown) {
  return (s.transform == FeatureTransform::Sqrt ? shown * shown : shown) / displayUnit(s);
}
std::string axisLabel(const FeatureScale& s) {
  if (s.name == "d") return "sqrt(d) [window sigmas]";
  if (s.name == "r") return "sqrt(r) [scan sigmas]";
  if (s.name == "score") return "score c [cm]";
  if (s.transform == FeatureTransform::Sqrt) return "sqrt(" + s.name + " [cm])";
  return s.name + " [cm]";
}

struct Axis {
  double lo = 0, hi = 1;
};

/// The axis spans the boundary's box B (converted back to display units), which holds 99.9 % of the
/// training samples with room around them.
Axis axisOf(const Boundary& b, BoundaryKind kind, int k) {
  const FeatureScale& s = b.scaler(kind).scales()[static_cast<size_t>(k)];
  const auto& e = b.manifest().entry(kind);
  const double lo = e.box_lower[static_cast<size_t>(k)] * s.scale;
  const double hi = e.box_upper[static_cast<size_t>(k)] * s.scale;
  // t is the transformed raw value; display() applies the unit before the transform.
  auto shown = [&](double t) {
    return s.transform == FeatureTransform::Sqrt ? std::sqrt(displayUnit(s)) * t : displayUnit(s) * t;
  };
  return {shown(lo), shown(hi)};
}

struct Panel {
  int fx = 0, fy = -1;  ///< feature indices (fy < 0: a 1-D strip)
  cv::Point origin;     ///< top-left of the plotting area
};

cv::Point toPixel(const Panel& p, const Axis& ax, const Axis& ay, double x, double y) {
  const double u = (x - ax.lo) / (ax.hi - ax.lo);
  const double v = p.fy < 0 ? 0.5 : (y - ay.lo) / (ay.hi - ay.lo);
  return {p.origin.x + static_cast<int>(std::lround(u * kPanel)),
          p.origin.y + kPanel - static_cast<int>(std::lround(v * kPanel))};
}

void drawAxes(cv::Mat& img, const Panel& p, const Axis& ax, const Axis& ay, const std::string& xl,
              const std::string& yl, const std::string& title) {
  cv::rectangle(img, p.origin, p.origin + cv::Point(kPanel, kPanel), kBlack, 1);
  char buf[32];
  for (int i = 0; i <= 4; ++i) {
    const double fx = ax.lo + (ax.hi - ax.lo) * i / 4.0;
    std::snprintf(buf, sizeof buf, "%.2g", fx);
    cv::putText(img, buf, p.origin + cv::Point(i * kPanel / 4 - 10, kPanel + 18), cv::FONT_HERSHEY_SIMPLEX,
                0.4, kBlack, 1, cv::LINE_AA);
    if (p.fy < 0) continue;
    const double fy = ay.lo + (ay.hi - ay.lo) * i / 4.0;
    std::snprintf(buf, sizeof buf, "%.2g", fy);
    cv::putText(img, buf, p.origin + cv::Point(-44, kPanel - i * kPanel / 4 + 4), cv::FONT_HERSHEY_SIMPLEX,
                0.4, kBlack, 1, cv::LINE_AA);
  }
  cv::putText(img, xl, p.origin + cv::Point(kPanel / 2 - 90, kPanel + 40), cv::FONT_HERSHEY_SIMPLEX, 0.5,
              kBlack, 1, cv::LINE_AA);
  if (p.fy >= 0) {
    // A vertical label: draw horizontally on a strip, then rotate it into place.
    cv::Mat strip(22, kPanel, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(strip, yl, cv::Point(kPanel / 2 - 90, 16), cv::FONT_HERSHEY_SIMPLEX, 0.5, kBlack, 1,
                cv::LINE_AA);
    cv::Mat rotated;
    cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    rotated.copyTo(img(cv::Rect(p.origin.x - kMargin + 2, p.origin.y, rotated.cols, rotated.rows)));
  }
  // The title's font shrinks until it fits over its panel, so that no panel's title runs into the next one or
  // off the image's right edge.
  int base = 0;
  const int width = cv::getTextSize(title, cv::FONT_HERSHEY_SIMPLEX, kTitleScale, 1, &base).width;
  const double scale = width > kPanel ? kTitleScale * kPanel / width : kTitleScale;
  cv::putText(img, title, p.origin + cv::Point(0, -12), cv::FONT_HERSHEY_SIMPLEX, scale, kBlack, 1,
              cv::LINE_AA);
}

/// The boundary R^2 - F = 0 as the cells of a grid where the sign changes.
void drawBoundary(cv::Mat& img, const Panel& p, const Axis& ax, const Axis& ay, const Boundary& b,
                  BoundaryKind kind, const BeamFeatureRow& held, const cv::Scalar& colour) {
  const auto& scales = b.scaler(kind).scales();
  const auto& cols = b.columns(kind);
  const int ny = p.fy < 0 ? 1 : kGrid;
  cv::Mat sign(ny, kGrid, CV_8U);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < kGrid; ++i) {
      BeamFeatureRow row = held;
      const double x = ax.lo + (ax.hi - ax.lo) * (i + 0.5) / kGrid;
      row[static_cast<size_t>(cols[static_cast<size_t>(p.fx)])] =
          static_cast<float>(rawOf(scales[static_cast<size_t>(p.fx)], x));
      if (p.fy >= 0) {
        const double y = ay.lo + (ay.hi - ay.lo) * (j + 0.5) / kGrid;
        row[static_cast<size_t>(cols[static_cast<size_t>(p.fy)])] =
            static_cast<float>(rawOf(scales[static_cast<size_t>(p.fy)], y));
      }
      sign.at<uint8_t>(j, i) = b.score(kind, row) >= 0.0 ? 1 : 0;
    }
  const double cw = static_cast<double>(kPanel) / kGrid;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < kGrid; ++i) {
      const uint8_t s = sign.at<uint8_t>(j, i);
      const bool edge = (i + 1 < kGrid && sign.at<uint8_t>(j, i + 1) != s) ||
                        (j + 1 < ny && sign.at<uint8_t>(j + 1, i) != s);
      if (p.fy < 0 && s) {
        const cv::Point a(p.origin.x + static_cast<int>(i * cw), p.origin.y + kPanel / 2 + 20);
        cv::rectangle(img, a, a + cv::Point(static_cast<int>(cw) + 1, 6), colour, cv::FILLED);
      } else if (edge && p.fy >= 0) {
        const cv::Point c(p.origin.x + static_cast<int>((i + 1) * cw),
                          p.origin.y + kPanel - static_cast<int>((j + 1) * cw));
        cv::circle(img, c, 1, colour, cv::FILLED, cv::LINE_AA);
      }
    }
}

BeamFeatureRow medianRow(const std::vector<BeamFeatureRow>& samples) {
  BeamFeatureRow m{};
  if (samples.empty()) return m;
  for (size_t k = 0; k < m.size(); ++k) {
    std::vector<float> v;
    v.reserve(samples.size());
    for (const auto& s : samples) v.push_back(s[k]);
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    m[k] = v[v.size() / 2];
  }
  return m;
}

void drawLegend(cv::Mat& img, const std::vector<BoundaryPlotLayer>& layers) {
  int widest = 0;
  for (const auto& l : layers) {
    int base = 0;
    widest = std::max(widest, cv::getTextSize(l.label, cv::FONT_HERSHEY_SIMPLEX, 0.5, 1, &base).width);
  }
  // Inside the first panel's top-right corner, sized to its text, so no label leaves the image.
  const int w = widest + 50, h = 22 * static_cast<int>(layers.size()) + 10;
  const cv::Point at(kMargin + kPanel - w - 6, kTitle + 6);
  cv::rectangle(img, at, at + cv::Point(w, h), cv::Scalar(255, 255, 255), cv::FILLED);
  cv::rectangle(img, at, at + cv::Point(w, h), kBlack, 1);
  for (size_t i = 0; i < layers.size(); ++i) {
    const cv::Point row = at + cv::Point(10, 20 + 22 * static_cast<int>(i));
    cv::line(img, row + cv::Point(0, -5), row + cv::Point(26, -5), kColours[i % 5], 3);
    cv::putText(img, layers[i].label, row + cv::Point(34, 0), cv::FONT_HERSHEY_SIMPLEX, 0.5, kBlack, 1,
                cv::LINE_AA);
  }
}

Status checkLayers(const std::vector<BoundaryPlotLayer>& layers, BoundaryKind kind) {
  if (layers.empty()) return Status::badInput("no boundary to plot");
  for (const auto& l : layers) {
    if (!l.boundary || !l.boundary->has(kind))
      return Status::badInput(
          l.label + ": the boundary has no " + boundaryKindName(kind) + " model (its training had too few " +
          (kind == BoundaryKind::Moving ? "samples with d; plot the other with --model single_scan)"
                                        : "samples without d; plot the other with --model moving)"));
    if (l.boundary->scaler(kind).names() != layers[0].boundary->scaler(kind).names())
      return Status::badInput(l.label + ": its " + boundaryKindName(kind) +
                              " model uses other features than " + layers[0].label +
                              "'s; they cannot share a plane");
  }
  return Status::ok();
}

}  // namespace

Status plotBoundaries(const std::string& png, const std::vector<BoundaryPlotLayer>& layers, BoundaryKind kind,
                      const std::vector<BeamFeatureRow>& samples) {
  if (Status s = checkLayers(layers, kind); !s) return s;
  const Boundary& first = *layers[0].boundary;
  const auto& scales = first.scaler(kind).scales();
  const int dim = static_cast<int>(scales.size());
  std::vector<Panel> panels;
  if (dim == 1) panels.push_back({0, -1, {}});
  for (int a = 0; a < dim; ++a)
    for (int b = a + 1; b < dim; ++b) panels.push_back({a, b, {}});
  const int cols = std::min<int>(static_cast<int>(panels.size()), 3);
  const int rows = (static_cast<int>(panels.size()) + cols - 1) / cols;
  cv::Mat img(rows * (kPanel + kMargin + kTitle) + 10, cols * (kPanel + kMargin + 20), CV_8UC3,
              cv::Scalar(255, 255, 255));
  const BeamFeatureRow held = medianRow(samples);
  const auto& cidx = first.columns(kind);
  for (size_t n = 0; n < panels.size(); ++n) {
    Panel& p = panels[n];
    p.origin = {kMargin + static_cast<int>(n % cols) * (kPanel + kMargin + 20),
                kTitle + static_cast<int>(n / cols) * (kPanel + kMargin + kTitle)};
    const Axis ax = axisOf(first, kind, p.fx);
    const Axis ay = p.fy < 0 ? Axis{} : axisOf(first, kind, p.fy);
    for (const auto& s : samples) {
      const double x =
          display(scales[static_cast<size_t>(p.fx)], s[static_cast<size_t>(cidx[static_cast<size_t>(p.fx)])]);
      const double y = p.fy < 0 ? 0.0
                                : display(scales[static_cast<size_t>(p.fy)],
                                          s[static_cast<size_t>(cidx[static_cast<size_t>(p.fy)])]);
      const cv::Point px = toPixel(p, ax, ay, x, y);
      if (cv::Rect(p.origin, cv::Size(kPanel, kPanel)).contains(px))
        cv::circle(img, px, 1, cv::Scalar(150, 150, 150), cv::FILLED);
    }
    for (size_t l = 0; l < layers.size(); ++l)
      drawBoundary(img, p, ax, ay, *layers[l].boundary, kind, held, kColours[l % 5]);
    std::string title = std::string(boundaryKindName(kind)) + " model: boundary R^2 - F(z) = 0";
    // Without samples the held features are 0 (medianRow), and the title says so.
    if (dim > 2)
      title += samples.empty() ? " (other features at 0)" : " (other features at the samples' median)";
    drawAxes(img, p, ax, ay, axisLabel(scales[static_cast<size_t>(p.fx)]),
             p.fy < 0 ? "" : axisLabel(scales[static_cast<size_t>(p.fy)]), title);
  }
  drawLegend(img, layers);
  std::vector<uint8_t> bytes;
  try {
    if (!cv::imencode(".png", img, bytes)) return Status::ioError(png + ": PNG encoding failed");
  } catch (const cv::Exception& e) {
    return Status::ioError(png + ": PNG encoding failed: " + e.what());
  }
  return writeFileAtomic(png, std::span<const uint8_t>(bytes.data(), bytes.size()));
}

}  // namespace tread
