#include "tread/runtime/BaselineBeamClassifier.hpp"

#include <algorithm>

namespace tread {

BaselineBeamClassifier::BaselineBeamClassifier(const RobotModel& robot, const CascadeParams& params,
                                               double sensor_noise_sigma)
    : cascade_(robot, params),
      sigma_(params.range_noise_sigma > 0.0 ? params.range_noise_sigma : sensor_noise_sigma),
      margin_scale_(std::max({robot.max_step_up, robot.max_step_down, 1e-3})) {}

void BaselineBeamClassifier::classify(const ScanResult& scan, BeamDecisions& out) {
  const auto& v = scan.vertical_component;
  sigma_h_.resize(v.size());
  for (size_t i = 0; i < v.size(); ++i) sigma_h_[i] = static_cast<float>(sigma_ * v[i]);
  out.reset(v.size());
  cascade_.classify(scan.points, sigma_h_, out.label, out.score);
  // The cascade's margin is in metres of height; one step limit of margin is as sure as it gets.
  for (size_t b = 0; b < out.score.size(); ++b)
    out.margin[b] = std::clamp(static_cast<float>(out.score[b] / margin_scale_), -1.0f, 1.0f);
}

}  // namespace tread
