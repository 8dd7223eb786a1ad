#pragma once
/// @file BeamClassifier.hpp
/// The one interface every per-beam classifier implements (the conventional baseline now, SVDD next): a
/// pipeline result in, a label and score per beam out.

#include <cstdint>
#include <string>
#include <vector>

#include "tread/core/Labels.hpp"
#include "tread/runtime/ScanPipeline.hpp"
#include "tread/runtime/TraversabilityLevels.hpp"

namespace tread {

/// One scan's decisions, one entry per bin.
struct BeamDecisions {
  std::vector<uint8_t> label;  ///< PredictedLabel values
  std::vector<float> score;    ///< positive = traversable, larger = more confident; NaN = no score
  /// The score normalised by the classifier (doc/runtime.md): 0 on the boundary, -1 as far outside as the
  /// classifier can tell (SVDD: f(z) / rho; baseline: margin / max step height, clamped to [-1, 1]); NaN =
  /// no score. The level rule and the grid's inverse sensor model read this, not the raw score.
  std::vector<float> margin;
  std::vector<uint8_t> level;  ///< TraversabilityLevel values (assignLevels())
  /// Material index under the hit point (-1: none or not known to the classifier).
  std::vector<int16_t> material;
  /// The beam is at least risky whatever its margin: its material is uncertain, unknown, or has no boundary
  /// of its own (set by the classifier).
  std::vector<uint8_t> at_least_risky;

  /// Sizes every vector to n beams: unknown, NaN, level unknown, material -1, not risky.
  void reset(size_t n);
};

/// Fills `level` from label, margin and at_least_risky (TraversabilityLevels.hpp).
void assignLevels(BeamDecisions& decisions, const LevelParams& params);

/// A per-beam classifier. classify() may keep state across scans (it sees them in order) but no global
/// state, so classifiers in different threads are independent.
class BeamClassifier {
 public:
  virtual ~BeamClassifier() = default;
  /// Method name as written into predictions files (`baseline`, `svdd`).
  virtual std::string method() const = 0;
  /// Whether the classifier needs the pipeline's features (ScanPipelineConfig::compute_features).
  virtual bool needsFeatures() const = 0;
  /// Labels every beam of one scan. @param scan the pipeline's result. @param out receives label, score,
  /// margin, material and at_least_risky for every bin (the caller assigns the levels).
  virtual void classify(const ScanResult& scan, BeamDecisions& out) = 0;
};

}  // namespace tread
