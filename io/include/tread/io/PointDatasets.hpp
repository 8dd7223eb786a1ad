#pragma once
/// @file PointDatasets.hpp
/// Readers of labelled 3D lidar datasets: KITTI / SemanticKITTI and the CASIA VLP-16 frames.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tread/core/Status.hpp"

namespace tread {

/// One lidar point of a dataset frame, in the sensor frame (x forward, y left, z up) [m].
struct DatasetPoint {
  Eigen::Vector3f xyz;
  float intensity = 0.0f;  ///< remission (KITTI 0..1) or intensity (CASIA 0..~120)
  /// Laser ring when the format carries it (CASIA), else -1; also -1 for a CASIA point whose ring field is no
  /// ring of the sensor (not a number, outside 0..15): a faulty point, counted in DatasetFrame.
  int ring = -1;
};

/// A frame with optional per-point labels.
struct DatasetFrame {
  std::string path;
  std::vector<DatasetPoint> points;
  std::vector<int32_t> labels;  ///< one per point when a label file was read, else empty
  /// CASIA points whose ring field is no ring of the sensor: kept with ring -1 (on no scan line), not a
  /// refused file, as a faulty beam inside good data is.
  int64_t points_without_ring = 0;
};

/// Reads a KITTI velodyne `.bin` (float32 x, y, z, remission). @return BadInput if the size is not a whole
/// number of points.
Expected<DatasetFrame> readKittiScan(const std::string& bin_path);
/// Adds SemanticKITTI labels (uint32 per point; the lower 16 bits are the class id, stored in labels).
/// @return BadInput naming the file if the count differs from the frame's points.
Status readSemanticKittiLabels(const std::string& label_path, DatasetFrame& frame);

/// Per-point class probabilities of the user's own camera segmentation (the safe / risky / obstacle forest's
/// optional channel, doc/terrain3d.md): `classes` float32 values per point, point-major.
struct PointProbabilities {
  int classes = 0;
  std::vector<float> values;
};

/// Reads a `.prob` file: little-endian float32, the same number of values for every point of the frame, in
/// the frame's point order (the class count is the file size / (4 x points), 1 .. 256). A non-finite value is
/// kept (that point gets no features). @return BadInput naming the file for a size that is not a whole number
/// of values per point, or a value outside [0, 1] (naming the point).
Expected<PointProbabilities> readPointProbabilities(const std::string& path, size_t points);

/// Reads a CASIA frame (float32 x, y, z, intensity, ring). A ring field that is not a number or outside
/// 0..15 (rounded) gives the point ring -1, counted in points_without_ring. @return BadInput on a partial
/// point.
Expected<DatasetFrame> readCasiaFrame(const std::string& bin_path);
/// Adds CASIA labels (int8: -1 unlabelled, 0 road, 1 curb, 2 noise). @return BadInput on a count mismatch.
Status readCasiaLabels(const std::string& label_path, DatasetFrame& frame);

/// CASIA label values.
enum class CasiaLabel : int32_t { Unlabelled = -1, Road = 0, Curb = 1, Noise = 2 };

}  // namespace tread
