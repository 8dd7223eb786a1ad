#pragma once
/// @file TraversabilityLevels.hpp
/// Safe / risky / obstacle (the geometric and visual paper's three levels) from a binary decision, defined
/// here for every classifier (doc/runtime.md, "Levels"): a beam is risky when its normalised margin lies in
/// a band around the boundary, or when the material under it is uncertain or has no boundary of its own.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "tread/core/Status.hpp"

namespace tread {

/// Parameters of the level rule (runtime/config/runtime.yaml documents the defaults).
struct LevelParams {
  /// |margin| below this is risky. The margin is the classifier's normalised signed distance to its
  /// boundary (BeamDecisions::margin: -1 = as far outside as a beam can be for SVDD).
  double risky_band = 0.1;
  /// A material estimate below this probability is uncertain: its beams are at least risky.
  double min_material_probability = 0.7;
};

/// @return BadInput naming the parameter when risky_band is not in [0, 1] or min_material_probability not
///   in [0, 1].
[[nodiscard]] Status validateLevelParams(const LevelParams& params);

/// The level of one beam. @param label PredictedLabel code. @param margin normalised margin (NaN: none).
/// @param at_least_risky the material is uncertain, unknown or borrowed. @return TraversabilityLevel code.
uint8_t levelOf(uint8_t label, float margin, bool at_least_risky, const LevelParams& params);

}  // namespace tread
