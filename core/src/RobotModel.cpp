#include "tread/core/RobotModel.hpp"

#include <algorithm>
#include <limits>

#include "tread/core/Polygon.hpp"

namespace tread {

bool RobotModel::footprintContains(const Eigen::Vector2d& p) const {
  return polygonContains(footprint, p);
}

double RobotModel::frontX() const {
  if (footprint.empty()) return 0.0;
  double front = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& p : footprint) front = std::max(front, p.x());
  return front;
}

double RobotModel::stoppingDistanceAt(double speed) const {
  return stoppingDistance(speed, max_decel, reaction_time);
}

double stoppingDistance(double speed, double decel, double reaction_time) {
  return speed * speed / (2.0 * decel) + speed * reaction_time;
}

}  // namespace tread
