#include "tread/runtime/BeamClassifier.hpp"

#include <limits>

namespace tread {

void BeamDecisions::reset(size_t n) {
  label.assign(n, labelCode(PredictedLabel::Unknown));
  score.assign(n, std::numeric_limits<float>::quiet_NaN());
  margin.assign(n, std::numeric_limits<float>::quiet_NaN());
  level.assign(n, labelCode(TraversabilityLevel::Unknown));
  material.assign(n, -1);
  at_least_risky.assign(n, 0);
}

void assignLevels(BeamDecisions& decisions, const LevelParams& params) {
  const size_t n = decisions.label.size();
  decisions.level.resize(n);
  for (size_t b = 0; b < n; ++b) {
    const float m =
        b < decisions.margin.size() ? decisions.margin[b] : std::numeric_limits<float>::quiet_NaN();
    const bool risky = b < decisions.at_least_risky.size() && decisions.at_least_risky[b];
    decisions.level[b] = levelOf(decisions.label[b], m, risky, params);
  }
}

}  // namespace tread
