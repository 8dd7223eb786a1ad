#include "tread/terrain/TerrainClassMap.hpp"

#include <algorithm>
#include <stdexcept>

namespace tread {
namespace {

constexpr float kFloor = 1e-6f;

}  // namespace

TerrainClassMap::TerrainClassMap(const ClassMapParams& params)
    : params_(params), grid_(params.resolution, params.size) {}

std::array<float, kTerrainClassCount> TerrainClassMap::smoothedVotes(
    const ForestVotes& votes, int trees, const std::array<bool, kTerrainClassCount>& in_use) {
  int k = 0;
  for (bool b : in_use) k += b;
  std::array<float, kTerrainClassCount> out{};
  for (size_t c = 0; c < out.size(); ++c)
    if (in_use[c]) out[c] = static_cast<float>(votes[c] + 1) / static_cast<float>(trees + k);
  return out;
}

bool TerrainClassMap::fuse(const Eigen::Vector2i& g,
                           const std::array<float, kTerrainClassCount>& likelihood) {
  if (!grid_.inWindow(g)) return false;
  ClassCell& c = grid_.at(g);
  if (c.locked) return false;
  if (c.views == 0) {
    // The uniform prior over the classes in use (those with a likelihood).
    int k = 0;
    for (float l : likelihood) k += l > 0.0f;
    for (size_t i = 0; i < c.p.size(); ++i)
      c.p[i] = likelihood[i] > 0.0f ? 1.0f / static_cast<float>(k) : 0.0f;
  }
  // Eq. 1: p_c <- eta P(c | f_n) p_c / P(c); with a uniform prior P(c) is a constant and goes into eta.
  float sum = 0.0f;
  for (size_t i = 0; i < c.p.size(); ++i) sum += c.p[i] *= likelihood[i];
  if (!(sum > 0.0f)) return false;
  float floored = 0.0f;
  for (size_t i = 0; i < c.p.size(); ++i) {
    if (likelihood[i] > 0.0f) c.p[i] = std::max(c.p[i] / sum, kFloor);
    floored += c.p[i];
  }
  for (float& v : c.p) v /= floored;
  if (c.views < UINT16_MAX) ++c.views;
  const float top = *std::max_element(c.p.begin(), c.p.end());
  if (c.views > params_.lock_views && top > params_.lock_probability) c.locked = true;
  return true;
}

size_t TerrainClassMap::resetLockedIfDue(double now_s) {
  if (!last_reset_) {
    last_reset_ = now_s;
    return 0;
  }
  if (now_s - *last_reset_ < params_.reset_period) return 0;
  last_reset_ = now_s;
  size_t n = 0;
  grid_.forEach([&](const Eigen::Vector2i&, ClassCell& c) {
    if (!c.locked) return;
    c = ClassCell{};
    ++n;
  });
  return n;
}

std::optional<TerrainClass> TerrainClassMap::best(const ClassCell& c) {
  if (c.views == 0) return std::nullopt;
  return static_cast<TerrainClass>(std::max_element(c.p.begin(), c.p.end()) - c.p.begin());
}

std::optional<TerrainClass> TerrainClassMap::classAt(double x, double y) const {
  const ClassCell* c = grid_.find(x, y);
  return c ? best(*c) : std::nullopt;
}

TerrainMapper::TerrainMapper(const ClassMapParams& params, const TerrainForest* forest)
    : params_(params), forest_(forest), grid_(params), map_(params) {
  if (!(params.update_distance > 0.0))
    throw std::invalid_argument("TerrainMapper: update_distance must be positive");
}

bool TerrainMapper::addScan(std::span<const DatasetPoint> points, const Eigen::Isometry3d& sensor_to_grid,
                            double stamp_s, std::span<const std::optional<TerrainClass>> labels) {
  const Eigen::Vector3d pos = sensor_to_grid.translation();
  if (last_position_) travelled_ += (pos - *last_position_).norm();
  last_position_ = pos;
  grid_.moveTo(pos.head<2>());
  map_.moveTo(pos.head<2>());
  grid_.add(points, sensor_to_grid, labels);
  if (updated_once_ && travelled_ < params_.update_distance) return false;
  update(stamp_s);
  return true;
}

TerrainUpdateStats TerrainMapper::update(double stamp_s) {
  updated_once_ = true;
  travelled_ = 0.0;
  stats_ = TerrainUpdateStats{};
  stats_.reset = map_.resetLockedIfDue(stamp_s);
  grid_.computeFeatures(features_);
  stats_.features = features_.size();
  if (!forest_) {
    votes_.clear();
    return stats_;
  }
  f_.resize(features_.size());
  for (size_t i = 0; i < features_.size(); ++i) f_[i] = features_[i].f;
  forest_->votes(f_, votes_);
  for (size_t i = 0; i < features_.size(); ++i)
    stats_.fused += map_.fuse(features_[i].cell, TerrainClassMap::smoothedVotes(votes_[i], forest_->trees(),
                                                                                forest_->classesInUse()));
  return stats_;
}

}  // namespace tread
