#include "tread/io/Nav2MapFile.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tread/core/NumberText.hpp"
#include "tread/io/AtomicFile.hpp"

namespace tread {

uint8_t nav2TrinaryPixel(int8_t value, const Nav2MapOptions& options) {
  const int free_max = static_cast<int>(std::rint(options.free_thresh * 100.0));
  const int occupied_min = static_cast<int>(std::rint(options.occupied_thresh * 100.0));
  if (value < 0 || value > 100) return 205;
  if (value <= free_max) return 254;
  if (value >= occupied_min) return 0;
  return 205;
}

Status writeNav2Map(const std::string& stem, const OccupancyRaster& raster, const Nav2MapOptions& options) {
  if (raster.width <= 0 || raster.height <= 0 ||
      raster.values.size() != static_cast<size_t>(raster.width) * static_cast<size_t>(raster.height))
    return Status::badInput(stem + ".pgm: the map is empty or its values do not match its size");
  if (!(options.free_thresh >= 0.0 && options.free_thresh < options.occupied_thresh &&
        options.occupied_thresh <= 1.0))
    return Status::badInput(stem + ".yaml: need 0 <= free_thresh < occupied_thresh <= 1");
  cv::Mat image(raster.height, raster.width, CV_8UC1);
  for (int row = 0; row < raster.height; ++row)  // raster row 0 is the lowest y, PGM row 0 the largest
    for (int col = 0; col < raster.width; ++col)
      image.at<uint8_t>(raster.height - 1 - row, col) = nav2TrinaryPixel(raster.at(col, row), options);
  std::vector<uint8_t> pgm;
  if (!cv::imencode(".pgm", image, pgm, {cv::IMWRITE_PXM_BINARY, 1}))
    return Status::internal(stem + ".pgm: OpenCV could not encode the map");
  std::ostringstream yaml;
  yaml << "image: " << std::filesystem::path(stem + ".pgm").filename().string() << "\n"
       << "mode: trinary\n"
       << "resolution: " << roundTripText(raster.resolution) << "\n"
       << "origin: [" << roundTripText(raster.origin_x) << ", " << roundTripText(raster.origin_y)
       << ", 0.0]\n"
       << "negate: 0\n"
       << "occupied_thresh: " << roundTripText(options.occupied_thresh) << "\n"
       << "free_thresh: " << roundTripText(options.free_thresh) << "\n";
  if (Status s = writeFileAtomic(stem + ".pgm", pgm); !s) return s;
  return writeFileAtomic(stem + ".yaml", yaml.str());
}

}  // namespace tread
