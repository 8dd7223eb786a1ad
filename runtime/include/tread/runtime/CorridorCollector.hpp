#pragma once
/// @file CorridorCollector.hpp
/// The dataset stand-in for the footprint rule (doc/collect.md): a vehicle that stands still drives over
/// nothing, so its training samples are the beams inside a fixed corridor ahead of it in the base frame,
/// where its own footprint would go. The corridor is geometry, never read off labels; labelled frames are
/// left out so that nothing is trained on what is scored.

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tread/core/Status.hpp"
#include "tread/eval/DatasetScanLines.hpp"
#include "tread/io/SamplesFile.hpp"
#include "tread/runtime/BeamSamples.hpp"
#include "tread/runtime/ScanPipeline.hpp"

namespace tread {

/// The corridor (data/casia/corridor.yaml): base-frame x in [x_min, x_max], |y| <= half_width, rings up to
/// max_ring.
struct CorridorConfig {
  double x_min = 2.5;                ///< near end: the edge of the vehicle's body in the points [m]
  double x_max = 13.0;               ///< far end: where the highest ring used meets the road [m]
  double half_width = 0.9;           ///< half the vehicle's footprint width [m]
  int max_ring = 6;                  ///< rings 0..max_ring are scan lines
  bool skip_labelled_frames = true;  ///< leave out every frame that has a label file
};

/// Loads a corridor YAML (every key optional, defaults above).
/// @return BadInput naming the file, line and key (unknown key, x_max <= x_min, half_width <= 0, ...).
[[nodiscard]] Expected<CorridorConfig> loadCorridorConfig(const std::string& path);

/// Run totals.
struct CorridorCollectorStats {
  int64_t lines = 0;                   ///< scan lines seen
  int64_t lines_skipped_labelled = 0;  ///< of those, from labelled frames (left out)
  int64_t frames_used = 0;             ///< distinct unlabelled frames that gave samples
  int64_t beams_hit = 0;               ///< beams with valid features on the lines used
  int64_t samples = 0;                 ///< of those, inside the corridor
  int64_t samples_with_d = 0;
};

/// Collects the beams inside the corridor, from unlabelled frames only.
class CorridorCollector {
 public:
  /// @param material index of the terrain (`--terrain`). @param labelled_frames stamps of the frames with a
  /// label file (DatasetFrameFile::stamp_ns), left out when the config says so.
  CorridorCollector(CorridorConfig config, uint8_t material, std::set<int64_t> labelled_frames);

  /// Adds the samples of one scan line (DatasetReplay's callback). @param source index of the folder.
  void addLine(const ScanResult& result, const DatasetScanLine& line, uint32_t source);
  /// True if a base-frame point lies inside the corridor.
  bool inside(const Eigen::Vector3f& p) const;

  const std::vector<Sample>& samples() const { return samples_; }
  std::vector<Sample> takeSamples() { return std::move(samples_); }
  const CorridorCollectorStats& stats() const { return stats_; }
  const CorridorConfig& config() const { return config_; }

 private:
  CorridorConfig config_;
  uint8_t material_;
  std::set<int64_t> labelled_;
  std::set<int64_t> frames_used_;
  std::vector<Sample> samples_;
  CorridorCollectorStats stats_;
};

}  // namespace tread
