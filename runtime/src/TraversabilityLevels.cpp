#include "tread/runtime/TraversabilityLevels.hpp"

#include <cmath>

#include "tread/core/Labels.hpp"

namespace tread {

Status validateLevelParams(const LevelParams& params) {
  if (!(params.risky_band >= 0.0 && params.risky_band <= 1.0))
    return Status::badInput("levels.risky_band: must lie in [0, 1]");
  if (!(params.min_material_probability >= 0.0 && params.min_material_probability <= 1.0))
    return Status::badInput("levels.min_material_probability: must lie in [0, 1]");
  return Status::ok();
}

uint8_t levelOf(uint8_t label, float margin, bool at_least_risky, const LevelParams& params) {
  if (label == labelCode(PredictedLabel::Unknown)) return labelCode(TraversabilityLevel::Unknown);
  // A beam labelled obstacle stays an obstacle only outside the band: within it the decision is as likely
  // noise as not, so it is risky either way. A NaN margin (a classifier without scores) has no band.
  const bool in_band = std::isfinite(margin) && std::abs(margin) < params.risky_band;
  if (in_band) return labelCode(TraversabilityLevel::Risky);
  if (label == labelCode(PredictedLabel::Obstacle)) return labelCode(TraversabilityLevel::Obstacle);
  return labelCode(at_least_risky ? TraversabilityLevel::Risky : TraversabilityLevel::Safe);
}

}  // namespace tread
