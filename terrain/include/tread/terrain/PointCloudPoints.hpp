#pragma once
/// @file PointCloudPoints.hpp
/// The points of a sensor_msgs/PointCloud2 (io's decoded message) as dataset points, for the organizer:
/// x, y, z required, intensity and ring optional, by field name.

#include <vector>

#include "tread/core/Status.hpp"
#include "tread/io/PointDatasets.hpp"
#include "tread/io/RosMessages.hpp"

namespace tread {

/// What a PointCloud2 held besides its points.
struct PointCloudLayout {
  bool has_intensity = false;  ///< an `intensity` field (else intensity 0)
  bool has_ring =
      false;  ///< a `ring` field (else ring -1: recover it with FiringOrderRings or ElevationRings)
};

/// Reads the points of a PointCloud2, row by row (an organized cloud is flattened in row-major order).
/// Fields: `x`, `y`, `z` FLOAT32 or FLOAT64; `intensity` any numeric type; `ring` any integer type (or
/// FLOAT32 holding an integer); each with count 1. Other fields are skipped. A point with NaN coordinates is
/// kept (the organizer counts it invalid); a ring that is not an integer in 0..65535 reads as -1.
/// @param cloud the decoded message. @param layout receives which optional fields were present (may be null).
/// @return the points, or BadInput naming the problem for an unexpected layout: big-endian data, a missing or
///   repeated x / y / z, an unsupported datatype or count, a field beyond point_step, a row_step shorter than
///   width * point_step, or data shorter than height * row_step.
Expected<std::vector<DatasetPoint>> pointsFromPointCloud2(const PointCloud2Message& cloud,
                                                          PointCloudLayout* layout = nullptr);

}  // namespace tread
