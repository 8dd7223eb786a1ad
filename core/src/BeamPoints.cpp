#include "tread/core/BeamPoints.hpp"

#include <limits>

namespace tread {

void BeamPoints::reset(int n) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  point.assign(static_cast<size_t>(n), Eigen::Vector3f::Constant(nan));
  height.assign(static_cast<size_t>(n), nan);
  range.assign(static_cast<size_t>(n), nan);
  valid.assign(static_cast<size_t>(n), 0);
}

}  // namespace tread
