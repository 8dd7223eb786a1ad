#include "tread/core/RobotModel.hpp"

namespace tread {

bool RobotModel::footprintContains(const Eigen::Vector2d& p) const {
  bool inside = false;
  const size_t n = footprint.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const auto& a = footprint[i];
    const auto& b = footprint[j];
    if (((a.y() > p.y()) != (b.y() > p.y())) &&
        (p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()))
      inside = !inside;
  }
  return inside;
}

}  // namespace tread
