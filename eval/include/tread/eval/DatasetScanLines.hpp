#pragma once
/// @file DatasetScanLines.hpp
/// A labelled 3D lidar dataset folder (CASIA, SemanticKITTI) seen as tilted 2D scan lines: each ring of a
/// frame is one scan, its points binned by azimuth onto the ring preset's beam table.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tread/core/SensorModel.hpp"
#include "tread/core/Status.hpp"

namespace tread {

/// One frame file of a dataset folder.
struct DatasetFrameFile {
  int64_t stamp_ns = 0;  ///< frame time (CASIA: the file name in microseconds; KITTI: times.txt)
  std::string bin;       ///< point file
  std::string label;     ///< label file, empty when the frame is unlabelled
};

/// One ring of one frame on the azimuth bin grid.
struct DatasetScanLine {
  int64_t stamp_ns = 0;  ///< frame stamp + ring (ns): unique per scan line, documented in doc/eval.md
  int ring = 0;
  std::vector<Eigen::Vector3f> point;  ///< sensor frame [m]; NaN where no point fell in the bin
  std::vector<uint8_t> valid;          ///< 1 where the bin holds a point
  std::vector<int32_t> label;          ///< dataset class id, or kNoLabel
  /// Labels of this ring's labelled points that no bin carries: the second point in an azimuth bin (the one
  /// farther from the bin centre), or a point without a valid return (not finite, or its range outside the
  /// grid's [range_min, range_max]); on the first line also those of points with a faulty ring field.
  /// `tread eval` scores them as errors (doc/eval.md).
  std::vector<int32_t> lost_label;
  static constexpr int32_t kNoLabel = INT32_MIN;
};

/// Faulty points of one frame, kept off the scan lines and counted (a faulty beam inside good data).
struct DatasetFrameFaults {
  int64_t points_without_ring = 0;    ///< CASIA: a ring field that is no ring of the sensor
  int64_t points_without_return = 0;  ///< on a scan line's ring, but not finite or outside the range limits
  /// Labelled points (a label other than the dataset's "unlabelled" -1 of CASIA) on rings that are no scan
  /// line (CASIA rings 7-15, which the data's README says carry none): not scored.
  int64_t labelled_off_the_lines = 0;
};

/// Lists a dataset folder and reads its frames as scan lines, in the order of their stamps.
class DatasetScanLines {
 public:
  /// @param dir the dataset folder (CASIA: frames/ and labels/; SemanticKITTI: velodyne/, labels/,
  /// times.txt).
  /// @param kind "casia" or "semantickitti".
  /// @return BadInput naming the folder when it holds no frames or the kind is unknown; naming times.txt
  ///   when a line is not a time or the file has no line for a scan.
  static Expected<DatasetScanLines> open(const std::string& dir, const std::string& kind);
  /// The azimuth bin table of a dataset kind (mount zero): CASIA 3,600 bins of 0.1 deg from -180 deg, half
  /// the VLP-16's nominal step, so that two returns of one turn rarely share a bin; SemanticKITTI the
  /// `hdl64e_ring` preset's 2,083 bins. A sensor description used with such a folder must have this table.
  /// @return BadInput for an unknown kind.
  static Expected<SensorModel> gridOf(const std::string& kind);

  const std::string& dir() const { return dir_; }
  const std::string& kind() const { return kind_; }
  const std::vector<DatasetFrameFile>& frames() const { return frames_; }
  /// The azimuth bin table (beam count and angles) every scan line is binned onto.
  const SensorModel& grid() const { return grid_; }
  /// Rings used as scan lines (CASIA: 0-6, the labelled low rings; SemanticKITTI: all 64).
  int ringCount() const { return ring_count_; }
  /// True for a SemanticKITTI folder without times.txt: the stamps are KITTI's nominal 10 Hz (scan i at
  /// 0.1 i s), which a command says once.
  bool nominalTimes() const { return nominal_times_; }

  /// Reads frame k as scan lines. A point whose range lies outside the grid's [range_min, range_max] (a
  /// corrupt coordinate, a return at the origin) is no return: its bin stays invalid. A CASIA point whose
  /// ring field is no ring (readCasiaFrame) is on no line; its label, when it has one, is lost on the first
  /// line (scored as an error like every lost point).
  /// @param k frame index. @param with_labels also read the label file (when the frame has one).
  /// @param faults when given, set to the frame's faulty points.
  /// @return BadInput naming the file for a malformed frame or label file.
  Expected<std::vector<DatasetScanLine>> read(size_t k, bool with_labels,
                                              DatasetFrameFaults* faults = nullptr) const;

 private:
  std::string dir_, kind_;
  std::vector<DatasetFrameFile> frames_;
  SensorModel grid_;
  int ring_count_ = 0;
  bool nominal_times_ = false;
};

}  // namespace tread
