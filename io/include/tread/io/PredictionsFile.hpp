#pragma once
/// @file PredictionsFile.hpp
/// Per-beam classification results written by `tread classify` and read by `tread eval` (doc/eval.md).
///
/// A BeamTableFile of kind "predictions" with two columns: `label` (u8: 0 traversable, 1 obstacle, 2 unknown)
/// and `score` (f32: positive = traversable, larger = more confident, NaN = no score). Scans are keyed by
/// their stamp, never by index (empty scans shift indices). Header meta carries `method` and provenance.
/// An optional third column `sigma_h` (f32) holds each beam's height noise sigma_h,i = sigma |d_z,i| [m], so
/// that `tread eval` can score obstacles by their height in units of the beam's own noise. An optional column
/// `level` (u8: 0 safe, 1 risky, 2 obstacle, 3 unknown) holds the three-level traversability
/// (doc/runtime.md).

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "tread/core/Labels.hpp"
#include "tread/core/Status.hpp"
#include "tread/io/BeamTableFile.hpp"

namespace tread {

/// One scan's predictions, one entry per beam bin.
struct PredictionScan {
  int64_t stamp_ns = 0;
  std::vector<uint8_t> label;  ///< PredictedLabel values
  std::vector<float> score;    ///< NaN where the method gives no score
  std::vector<float> sigma_h;  ///< empty, or per beam height noise [m] (NaN: none)
  std::vector<uint8_t> level;  ///< empty, or TraversabilityLevel values
};

/// A whole predictions file in memory.
struct Predictions {
  int beam_count = 0;
  std::map<std::string, std::string> meta;  ///< "method" (baseline, svdd, ...), inputs, parameters
  bool has_sigma_h = false;                 ///< every scan carries sigma_h (the optional column)
  bool has_level = false;                   ///< every scan carries level (the optional column)
  std::vector<PredictionScan> scans;
  std::map<int64_t, int> by_stamp;  ///< filled by readPredictions()

  /// @return the index of the scan with this stamp, or -1.
  int find(int64_t stamp_ns) const;
};

/// Writes a predictions file scan by scan, so that a long run holds no scan in memory (`tread classify` on a
/// 10-minute bag would otherwise keep about 13 bytes per beam until the end). The file appears at its path
/// only on close(): a failed or abandoned writer leaves nothing there.
class PredictionsFileWriter {
 public:
  PredictionsFileWriter() = default;

  /// @param path target file. @param beam_count bins per scan (> 0). @param meta header provenance.
  /// @param has_sigma_h, has_level whether every scan carries the optional column.
  /// @return BadInput for a beam_count below 1; IoError if the folder does not exist or the file cannot be
  /// created.
  [[nodiscard]] static Expected<PredictionsFileWriter> create(const std::string& path, int beam_count,
                                                              const std::map<std::string, std::string>& meta,
                                                              bool has_sigma_h, bool has_level);
  /// @return BadInput naming the file, the scan and its stamp for a wrong size, a label above 2, a level
  /// above 3 or a stamp already appended; IoError on write failure.
  [[nodiscard]] Status append(const PredictionScan& scan);
  /// Flushes and renames into place. @return IoError naming the file on failure (nothing at the path then).
  [[nodiscard]] Status close();
  /// Scans appended so far.
  int64_t scans() const { return scans_; }

 private:
  std::string path_;
  int beam_count_ = 0;
  bool has_sigma_h_ = false, has_level_ = false;
  BeamTableWriter writer_;
  BeamTableRecord record_;
  std::set<int64_t> stamps_;
  int64_t scans_ = 0;
};

/// Writes predictions atomically (nothing appears at the path on failure): a PredictionsFileWriter fed every
/// scan, so a beam_count below 1 is BadInput as there.
/// @param path target file. @param predictions scans whose label/score sizes equal beam_count.
/// @return BadInput naming the scan for a wrong size, a label above 2 or a duplicate stamp; IoError on write
/// failure.
Status writePredictions(const std::string& path, const Predictions& predictions);

/// Reads a predictions file.
/// @param path the file.
/// @return BadInput naming the file when it is not a beam table of kind "predictions", lacks the label or
/// score
///   column, holds a label above 2 (naming scan and beam) or repeats a stamp.
Expected<Predictions> readPredictions(const std::string& path);

}  // namespace tread
