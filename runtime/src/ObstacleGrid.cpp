#include "tread/runtime/ObstacleGrid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tread/core/Labels.hpp"

namespace tread {
namespace {

double probabilityOf(double log_odds) {
  return 1.0 / (1.0 + std::exp(-log_odds));
}

int floorDiv(int a, int b) {
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}

}  // namespace

Status validateObstacleGridParams(const ObstacleGridParams& p) {
  const auto bad = [](const char* what) { return Status::badInput(std::string("grid.") + what); };
  if (!(p.resolution >= 0.005 && p.resolution <= 10.0)) return bad("resolution: must lie in [0.005, 10] m");
  if (p.size < 1 || p.size > RollingGrid<EvidenceCell>::kMaxSize) return bad("size: must lie in 1 .. 10000");
  if (!(p.obstacle_log_odds > 0.0 && p.obstacle_log_odds <= 10.0))
    return bad("obstacle_log_odds: must lie in (0, 10]");
  if (!(p.free_log_odds >= 0.0 && p.free_log_odds <= 10.0)) return bad("free_log_odds: must lie in [0, 10]");
  if (!(p.drop_log_odds >= 0.0 && p.drop_log_odds <= 10.0)) return bad("drop_log_odds: must lie in [0, 10]");
  if (!(p.cloud_obstacle_log_odds >= 0.0 && p.cloud_obstacle_log_odds <= 10.0))
    return bad("cloud_obstacle_log_odds: must lie in [0, 10]");
  if (!(p.margin_saturation > 0.0 && p.margin_saturation <= 1.0))
    return bad("margin_saturation: must lie in (0, 1]");
  if (!(p.risky_material_weight >= 0.0 && p.risky_material_weight <= 1.0))
    return bad("risky_material_weight: must lie in [0, 1]");
  if (!(p.min_log_odds < 0.0 && p.max_log_odds > 0.0 && p.min_log_odds >= -50.0 && p.max_log_odds <= 50.0))
    return bad("min_log_odds / max_log_odds: need -50 <= min < 0 < max <= 50");
  if (!(p.decay_time >= 0.0 && p.decay_time <= 1e6)) return bad("decay_time: must lie in [0, 1e6] s");
  if (!(p.min_looks > 0.0 && p.min_looks <= 1.0)) return bad("min_looks: must lie in (0, 1]");
  if (!(p.occupied_thresh > 0.5 && p.occupied_thresh < 1.0))
    return bad("occupied_thresh: must lie in (0.5, 1)");
  if (p.risky_value < 1 || p.risky_value > 99) return bad("risky_value: must lie in 1 .. 99");
  if (!(p.height_z >= 0.0 && p.height_z <= 10.0)) return bad("height_z: must lie in [0, 10]");
  if (!(p.floor_offset_time_constant >= 0.0 && p.floor_offset_time_constant <= 1e6))
    return bad("floor_offset_time_constant: must lie in [0, 1e6]");
  if (!(p.height_attitude_sigma >= 0.0 && p.height_attitude_sigma <= 0.1))
    return bad("height_attitude_sigma: must lie in [0, 0.1]");
  if (!(p.max_step_up >= 0.0 && p.max_step_up <= 10.0 && p.max_step_down >= 0.0 && p.max_step_down <= 10.0))
    return bad("max_step_up / max_step_down: must lie in [0, 10] m");
  return Status::ok();
}

double beamLogOdds(uint8_t label, float margin, bool at_least_risky, const ObstacleGridParams& p) {
  if (label == labelCode(PredictedLabel::Unknown) || !std::isfinite(margin)) return 0.0;
  const double strength = std::min(1.0, std::abs(static_cast<double>(margin)) / p.margin_saturation);
  const double step = margin < 0.0f ? strength * p.obstacle_log_odds : -strength * p.free_log_odds;
  return at_least_risky ? step * p.risky_material_weight : step;
}

bool heightTestOn(const ObstacleGridParams& p) {
  return p.height_test && (p.max_step_up > 0.0 || p.max_step_down > 0.0);
}

double heightSigma(double range_sigma, double vertical_component, double reach, double attitude_sigma) {
  const double range_part = range_sigma * vertical_component;
  const double attitude_part = attitude_sigma * reach;
  return std::sqrt(range_part * range_part + attitude_part * attitude_part);
}

bool exceedsStepLimit(const EvidenceCell& c, const ObstacleGridParams& p) {
  if (!heightTestOn(p) || !(c.height_information > 0.0f)) return false;
  const double information = c.height_information;
  const double mean = c.height_weighted_sum / information;
  const double sigma = 1.0 / std::sqrt(information);
  return (p.max_step_up > 0.0 && mean - p.max_step_up > p.height_z * sigma) ||
         (p.max_step_down > 0.0 && -mean - p.max_step_down > p.height_z * sigma);
}

int8_t cellValue(const EvidenceCell& c, const ObstacleGridParams& p) {
  if (!(c.looks >= p.min_looks)) return kOccupancyUnknown;
  const double prob = probabilityOf(c.log_odds);
  if (prob >= p.occupied_thresh || exceedsStepLimit(c, p)) return kOccupancyObstacle;
  if (prob < 0.5 && c.risky < 0.5f * c.looks) return kOccupancySafe;
  return static_cast<int8_t>(p.risky_value);
}

ObstacleGrid::ObstacleGrid(ObstacleGridParams params)
    : params_(params), window_(params.resolution > 0.0 ? params.resolution : 1.0, std::max(params.size, 1)) {
  if (Status s = validateObstacleGridParams(params_); !s) throw std::invalid_argument(s.message());
  occupied_log_odds_ = std::log(params_.occupied_thresh / (1.0 - params_.occupied_thresh));
}

EvidenceCell ObstacleGrid::decayed(const EvidenceCell& c, int64_t now_ns) const {
  if (params_.decay_time <= 0.0 || now_ns <= c.stamp_ns) return c;
  const float f =
      static_cast<float>(std::exp(-1e-9 * static_cast<double>(now_ns - c.stamp_ns) / params_.decay_time));
  EvidenceCell out = c;
  out.log_odds *= f;
  out.looks *= f;
  out.risky *= f;
  // Both height sums fade alike: the mean height stays, its standard deviation grows.
  out.height_information *= f;
  out.height_weighted_sum *= f;
  return out;
}

EvidenceCell* ObstacleGrid::globalCell(const Eigen::Vector2i& g, bool create) {
  const int tx = floorDiv(g.x(), kTile), ty = floorDiv(g.y(), kTile);
  auto it = tiles_.find(tileKey(tx, ty));
  if (it == tiles_.end()) {
    if (!create) return nullptr;
    it = tiles_.emplace(tileKey(tx, ty), std::make_unique<Tile>(kTile * kTile)).first;
  }
  return &(*it->second)[static_cast<size_t>((g.y() - ty * kTile) * kTile + (g.x() - tx * kTile))];
}

const EvidenceCell* ObstacleGrid::globalCell(const Eigen::Vector2i& g) const {
  return const_cast<ObstacleGrid*>(this)->globalCell(g, false);
}

template <typename Update>
void ObstacleGrid::updateCell(int64_t stamp_ns, const Eigen::Vector2i& g, const Update& update) {
  EvidenceCell& w = window_.at(g);
  w = decayed(w, stamp_ns);
  const bool was_obstacle = isObstacle(w);
  update(w);
  // Evidence of another sensor may come with an older stamp (a 3D cloud between two scans): the cell's
  // clock never runs back, or its next look would decay it a second time.
  w.stamp_ns = std::max(w.stamp_ns, stamp_ns);
  obstacle_onsets_ += !was_obstacle && isObstacle(w);
  if (!params_.global_map) return;
  EvidenceCell& c = *globalCell(g, true);
  update(c);
  c.stamp_ns = std::max(c.stamp_ns, stamp_ns);
  if (global_max_.x() < global_min_.x()) {
    global_min_ = global_max_ = g;
  } else {
    global_min_ = global_min_.cwiseMin(g);
    global_max_ = global_max_.cwiseMax(g);
  }
}

void ObstacleGrid::addEvidence(int64_t stamp_ns, const Eigen::Vector2i& g, double step, bool risky,
                               uint8_t kind) {
  updateCell(stamp_ns, g, [&](EvidenceCell& c) {
    c.log_odds =
        static_cast<float>(std::clamp(c.log_odds + step, params_.min_log_odds, params_.max_log_odds));
    c.looks += 1.0f;
    c.risky += risky ? 1.0f : 0.0f;
    if (step > 0.0) c.evidence |= kind;
  });
}

bool ObstacleGrid::hasHeightTest() const {
  return heightTestOn(params_);
}

bool ObstacleGrid::isObstacle(const EvidenceCell& c) const {
  return c.looks >= params_.min_looks && (c.log_odds >= occupied_log_odds_ || exceedsStepLimit(c, params_));
}

void ObstacleGrid::addHeights(int64_t stamp_ns, std::span<const Eigen::Vector3f> hits,
                              std::span<const float> heights, std::span<const float> sigmas) {
  if (!hasHeightTest()) return;
  const size_t n = std::min({hits.size(), heights.size(), sigmas.size()});
  for (size_t b = 0; b < n; ++b) {
    const double h = heights[b], sigma = sigmas[b];
    if (!std::isfinite(h) || !(sigma > 0.0) || !std::isfinite(sigma)) continue;
    const auto g = window_.globalIndex(hits[b].x(), hits[b].y());
    if (!g || !window_.inWindow(*g)) continue;
    const double information = 1.0 / (sigma * sigma);
    updateCell(stamp_ns, *g, [&](EvidenceCell& c) {
      c.height_information += static_cast<float>(information);
      c.height_weighted_sum += static_cast<float>(h * information);
      if (exceedsStepLimit(c, params_)) c.evidence |= kEvidenceHeights;
    });
    ++heights_added_;
  }
}

void ObstacleGrid::addScan(int64_t stamp_ns, const Eigen::Vector2d& robot_xy,
                           std::span<const Eigen::Vector3f> hits, const BeamDecisions& d) {
  window_.moveTo(robot_xy.x(), robot_xy.y());
  const size_t n = std::min(hits.size(), d.label.size());
  for (size_t b = 0; b < n; ++b) {
    if (d.label[b] == labelCode(PredictedLabel::Unknown)) continue;
    const auto g = window_.globalIndex(hits[b].x(), hits[b].y());
    if (!g) continue;
    if (!window_.inWindow(*g)) {
      ++beams_outside_;
      continue;
    }
    const bool risky_material = b < d.at_least_risky.size() && d.at_least_risky[b];
    const bool risky_level = b < d.level.size() && d.level[b] == labelCode(TraversabilityLevel::Risky);
    addEvidence(stamp_ns, *g, beamLogOdds(d.label[b], d.margin[b], risky_material, params_), risky_level,
                kEvidenceBeams);
    ++beams_added_;
  }
}

void ObstacleGrid::addDrop(int64_t stamp_ns, double x, double y) {
  const auto g = window_.globalIndex(x, y);
  if (!g || !window_.inWindow(*g)) return;
  addEvidence(stamp_ns, *g, params_.drop_log_odds, false, kEvidenceDrop);
  ++drops_added_;
}

void ObstacleGrid::collectCloudCells(std::span<const Eigen::Vector2d> points) {
  cloud_cells_.clear();
  for (const Eigen::Vector2d& p : points) {
    const auto g = window_.globalIndex(p.x(), p.y());
    if (g && window_.inWindow(*g)) cloud_cells_.push_back(*g);
  }
  // One step per cell and cloud: a wall seen by a thousand points is one observation, not a thousand.
  auto less = [](const Eigen::Vector2i& a, const Eigen::Vector2i& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  };
  std::sort(cloud_cells_.begin(), cloud_cells_.end(), less);
  cloud_cells_.erase(std::unique(cloud_cells_.begin(), cloud_cells_.end()), cloud_cells_.end());
}

void ObstacleGrid::addCloudObstacles(int64_t stamp_ns, std::span<const Eigen::Vector2d> points) {
  collectCloudCells(points);
  for (const Eigen::Vector2i& g : cloud_cells_)
    addEvidence(stamp_ns, g, params_.cloud_obstacle_log_odds, false, kEvidenceCloud);
}

void ObstacleGrid::addCloudRisky(int64_t stamp_ns, std::span<const Eigen::Vector2d> points) {
  collectCloudCells(points);
  for (const Eigen::Vector2i& g : cloud_cells_) addEvidence(stamp_ns, g, 0.0, true, kEvidenceCloud);
}

OccupancyRaster ObstacleGrid::window(int64_t now_ns) const {
  OccupancyRaster r;
  const int n = window_.size();
  r.resolution = params_.resolution;
  r.width = r.height = n;
  r.origin_x = window_.origin().x() * params_.resolution;
  r.origin_y = window_.origin().y() * params_.resolution;
  r.values.resize(static_cast<size_t>(n) * n);
  r.evidence.resize(r.values.size());
  for (int row = 0; row < n; ++row)
    for (int col = 0; col < n; ++col) {
      const EvidenceCell c = decayed(window_.at(window_.origin() + Eigen::Vector2i(col, row)), now_ns);
      const size_t i = static_cast<size_t>(row) * n + col;
      r.values[i] = cellValue(c, params_);
      r.evidence[i] = r.values[i] == kOccupancyObstacle ? c.evidence : 0;
    }
  return r;
}

int64_t ObstacleGrid::globalMapCells() const {
  if (!params_.global_map || global_max_.x() < global_min_.x()) return 0;
  return int64_t{global_max_.x() - global_min_.x() + 1} * int64_t{global_max_.y() - global_min_.y() + 1};
}

OccupancyRaster ObstacleGrid::globalMap() const {
  OccupancyRaster r;
  r.resolution = params_.resolution;
  if (!params_.global_map || global_max_.x() < global_min_.x()) return r;
  r.width = global_max_.x() - global_min_.x() + 1;
  r.height = global_max_.y() - global_min_.y() + 1;
  r.origin_x = global_min_.x() * params_.resolution;
  r.origin_y = global_min_.y() * params_.resolution;
  r.values.assign(static_cast<size_t>(r.width) * r.height, kOccupancyUnknown);
  r.evidence.assign(r.values.size(), 0);
  for (int row = 0; row < r.height; ++row)
    for (int col = 0; col < r.width; ++col) {
      const EvidenceCell* c = globalCell(global_min_ + Eigen::Vector2i(col, row));
      if (!c) continue;
      const size_t i = static_cast<size_t>(row) * r.width + col;
      r.values[i] = cellValue(*c, params_);
      r.evidence[i] = r.values[i] == kOccupancyObstacle ? c->evidence : 0;
    }
  return r;
}

int8_t ObstacleGrid::valueAt(double x, double y, int64_t now_ns) const {
  const auto g = window_.globalIndex(x, y);
  if (!g || !window_.inWindow(*g)) return kOccupancyUnknown;
  return cellValue(decayed(window_.at(*g), now_ns), params_);
}

double ObstacleGrid::occupancyAt(double x, double y, int64_t now_ns) const {
  const auto g = window_.globalIndex(x, y);
  if (!g || !window_.inWindow(*g)) return 0.5;
  return probabilityOf(decayed(window_.at(*g), now_ns).log_odds);
}

double ObstacleGrid::globalOccupancyAt(double x, double y) const {
  const auto g = window_.globalIndex(x, y);
  if (!g) return 0.5;
  const EvidenceCell* c = globalCell(*g);
  return c ? probabilityOf(c->log_odds) : 0.5;
}

}  // namespace tread
