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
#include <string>
#include <vector>

#include "tread/core/Labels.hpp"
#include "tread/core/Status.hpp"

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

/// Writes predictions atomically (nothing appears at the path on failure).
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
