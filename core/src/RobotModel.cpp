#include "tread/core/RobotModel.hpp"

#include "tread/core/Polygon.hpp"

namespace tread {

bool RobotModel::footprintContains(const Eigen::Vector2d& p) const {
  return polygonContains(footprint, p);
}

}  // namespace tread
