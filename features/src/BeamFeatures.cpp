#include "tread/features/BeamFeatures.hpp"

namespace tread {

void BeamFeatures::reset(int n) {
  const auto sz = static_cast<size_t>(n);
  d.assign(sz, 0.0f);
  r.assign(sz, 0.0f);
  residual.assign(sz, 0.0f);
  step.assign(sz, 0.0f);
  score.assign(sz, 0.0f);
  slope.assign(sz, 0.0f);
  height.assign(sz, 0.0f);
  point.assign(sz, Eigen::Vector3f::Zero());
  valid.assign(sz, 0);
  d_valid.assign(sz, 0);
  ground.assign(sz, 0);
  reason.assign(sz, FeatureReason::InvalidRange);
  residual_median = 0.0;
  residual_sigma = 0.0;
  ground_count = 0;
}

}  // namespace tread
