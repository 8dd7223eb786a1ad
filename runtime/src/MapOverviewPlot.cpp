#include "tread/runtime/MapOverviewPlot.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tread/io/AtomicFile.hpp"
#include "tread/runtime/ObstacleGrid.hpp"

namespace tread {
namespace {

const cv::Scalar kUnknown(128, 128, 128), kSafe(255, 255, 255), kRisky(0, 170, 255);  // BGR
const cv::Scalar kBeams(0, 0, 220), kDrops(220, 60, 0), kBoth(200, 0, 200), kPath(0, 160, 0);

cv::Scalar cellColour(int8_t value, uint8_t evidence, int risky_value) {
  if (value == kOccupancyObstacle) {
    // Beams: classified obstacle beams, beam heights over the step limit, or the 3D lidar's detector.
    const bool beams = (evidence & (kEvidenceBeams | kEvidenceHeights | kEvidenceCloud)) != 0;
    const bool drops = (evidence & kEvidenceDrop) != 0;
    return beams && drops ? kBoth : drops ? kDrops : kBeams;
  }
  if (value == kOccupancySafe) return kSafe;
  if (value == risky_value) return kRisky;
  return kUnknown;
}

}  // namespace

Status writeMapOverview(const std::string& path, const OccupancyRaster& map,
                        const std::vector<Eigen::Vector2d>& trajectory, int risky_value) {
  if (map.width <= 0 || map.height <= 0 || map.values.size() != static_cast<size_t>(map.width) * map.height)
    return Status::badInput(path + ": the map is empty");
  // Small maps are enlarged so that the legend fits; large ones are drawn one pixel per cell.
  const int scale = std::clamp(900 / std::max(map.width, map.height), 1, 8);
  const int legend_h = 110;
  const int w = std::max(map.width * scale, 420), h = map.height * scale + legend_h;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(60, 60, 60));
  for (int row = 0; row < map.height; ++row)
    for (int col = 0; col < map.width; ++col) {
      const size_t i = static_cast<size_t>(row) * map.width + col;
      const uint8_t ev = map.evidence.size() == map.values.size() ? map.evidence[i] : 1;
      const int y = (map.height - 1 - row) * scale;  // image row 0 is the largest y
      cv::rectangle(img, cv::Rect(col * scale, y, scale, scale), cellColour(map.values[i], ev, risky_value),
                    cv::FILLED);
    }
  const auto pixel = [&](const Eigen::Vector2d& p) {
    const double cx = (p.x() - map.origin_x) / map.resolution, cy = (p.y() - map.origin_y) / map.resolution;
    return cv::Point(static_cast<int>(std::lround(cx * scale)),
                     static_cast<int>(std::lround((map.height - cy) * scale)));
  };
  for (size_t k = 1; k < trajectory.size(); ++k)
    cv::line(img, pixel(trajectory[k - 1]), pixel(trajectory[k]), kPath, 2, cv::LINE_AA);
  const std::pair<const char*, cv::Scalar> legend[] = {{"safe", kSafe},
                                                       {"risky", kRisky},
                                                       {"unknown", kUnknown},
                                                       {"obstacle: beams", kBeams},
                                                       {"obstacle: drops", kDrops},
                                                       {"obstacle: both", kBoth},
                                                       {"trajectory", kPath}};
  int x = 8, y = map.height * scale + 22;
  for (const auto& [text, colour] : legend) {
    const int width = 30 + cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.5, 1, nullptr).width;
    if (x + width > w - 8) {  // wrap, so that every label stays inside the image
      x = 8;
      y += 26;
    }
    cv::rectangle(img, cv::Rect(x, y - 12, 16, 16), colour, cv::FILLED);
    cv::putText(img, text, cv::Point(x + 22, y + 2), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255),
                1, cv::LINE_AA);
    x += width + 16;
  }
  const std::string scale_text = std::to_string(map.width) + " x " + std::to_string(map.height) +
                                 " cells of " +
                                 std::to_string(static_cast<int>(std::lround(map.resolution * 1000))) + " mm";
  cv::putText(img, scale_text, cv::Point(8, h - 10), cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(220, 220, 220), 1, cv::LINE_AA);
  std::vector<uint8_t> png;
  if (!cv::imencode(".png", img, png)) return Status::internal(path + ": OpenCV could not encode the PNG");
  return writeFileAtomic(path, png);
}

}  // namespace tread
