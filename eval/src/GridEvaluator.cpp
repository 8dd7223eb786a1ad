#include "tread/eval/GridEvaluator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <sstream>

#include "tread/core/Labels.hpp"
#include "tread/core/Polygon.hpp"
#include "tread/io/Bag.hpp"
#include "tread/io/JsonWriter.hpp"
#include "tread/io/RosMessages.hpp"

namespace tread {
namespace {

constexpr uint8_t kCorridor = 1;
constexpr uint8_t kExcluded = 2;
constexpr uint8_t kGridOccupied = 4;
constexpr uint8_t kScanOccupied = 8;
// Sub-poses along the path for the corridor sweep: no footprint corner moves more than this fraction of a
// corridor cell between two of them, so the swept cells have no gaps.
constexpr double kSweepStepCells = 0.5;

Eigen::Isometry2d isometry(const Eigen::Vector3d& p) {
  Eigen::Isometry2d t = Eigen::Isometry2d::Identity();
  t.translation() = p.head<2>();
  t.linear() = Eigen::Rotation2Dd(p.z()).toRotationMatrix();
  return t;
}

std::vector<Eigen::Vector2d> transformed(const Eigen::Isometry2d& t,
                                         const std::vector<Eigen::Vector2d>& poly) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(poly.size());
  for (const auto& p : poly) out.push_back(t * p);
  return out;
}

// Separating-axis test of two convex polygons (either orientation): they overlap unless an edge normal of
// one separates them. Touching is no overlap: a cell that only shares an edge with an object is beside it.
bool convexOverlap(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b) {
  for (const auto* poly : {&a, &b}) {
    const size_t n = poly->size();
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector2d e = (*poly)[(i + 1) % n] - (*poly)[i];
      const Eigen::Vector2d axis(-e.y(), e.x());
      double amin = INFINITY, amax = -INFINITY, bmin = INFINITY, bmax = -INFINITY;
      for (const auto& p : a) {
        const double d = axis.dot(p);
        amin = std::min(amin, d);
        amax = std::max(amax, d);
      }
      for (const auto& p : b) {
        const double d = axis.dot(p);
        bmin = std::min(bmin, d);
        bmax = std::max(bmax, d);
      }
      if (amax <= bmin || bmax <= amin) return false;
    }
  }
  return true;
}

double distanceToPolygon(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  return polygonContains(poly, p) ? 0.0 : distanceToPolygonEdges(poly, p);
}

double yawOf(const std::array<double, 4>& q) {  // x, y, z, w
  return std::atan2(2.0 * (q[3] * q[2] + q[0] * q[1]), 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]));
}

double ratio(int64_t num, int64_t den) {
  return den > 0 ? static_cast<double>(num) / static_cast<double>(den)
                 : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

double GridEvaluation::gridFalseOccupiedFraction() const {
  return ratio(grid_false_occupied, corridor_cells);
}

double GridEvaluation::scanFalseOccupiedFraction() const {
  return ratio(scan_false_occupied, corridor_cells);
}

GridEvaluator::GridEvaluator(const GridTruth& truth, GridEvaluatorParams params)
    : params_(params), robot_(truth.robot), truth_objects_(truth.objects), labels_(&truth.labels) {
  // The path: arc length and speed (central differences; 0 while standing or turning in place).
  for (const GridTruthPose& p : truth.poses) {
    const double s =
        path_.empty() ? 0.0 : path_.back().s + (p.world.head<2>() - path_.back().world.head<2>()).norm();
    path_.push_back({p.stamp_ns, p.world, p.odom, s, 0.0});
  }
  for (size_t i = 0; i < path_.size(); ++i) {
    const size_t a = i > 0 ? i - 1 : i, b = i + 1 < path_.size() ? i + 1 : i;
    const double dt = 1e-9 * static_cast<double>(path_[b].stamp_ns - path_[a].stamp_ns);
    path_[i].v = dt > 0.0 ? (path_[b].s - path_[a].s) / dt : 0.0;
  }
  // Where the front reaches each object.
  const double front = robot_.frontX();
  double side_min = INFINITY, side_max = -INFINITY;
  for (const auto& p : robot_.footprint) {
    side_min = std::min(side_min, p.y());
    side_max = std::max(side_max, p.y());
  }
  for (const GridTruthObject& t : truth_objects_) {
    GridObjectOutcome o;
    o.id = t.id;
    o.type = t.type;
    o.height = t.height;
    o.obstacle = t.obstacle;
    bool was_ahead = false, reached = false;
    for (const PathPose& p : path_) {
      const Eigen::Isometry2d robot_T_world = isometry(p.world).inverse();
      double ahead = INFINITY, lmin = INFINITY, lmax = -INFINITY;
      for (const auto& v : t.footprint) {
        const Eigen::Vector2d r = robot_T_world * v;
        ahead = std::min(ahead, r.x() - front);
        lmin = std::min(lmin, r.y());
        lmax = std::max(lmax, r.y());
      }
      if (ahead > 0.0) {
        was_ahead = true;
        continue;
      }
      if (!was_ahead) continue;
      const double beside = std::max({lmin - side_max, side_min - lmax, 0.0});
      if (beside <= params_.lateral_reach) {
        reached = true;
        o.reach_s = p.s;
        o.reach_stamp_ns = p.stamp_ns;
        break;
      }
      was_ahead = false;  // passed beside the path: wait until it lies ahead again
    }
    if (!t.obstacle)
      o.not_scored = "not an obstacle";
    else if (!reached)
      o.not_scored = was_ahead ? "never reached" : "never ahead";
    objects_.push_back(o);
  }
  // An object passed only beside the path is "beside the path", not "never ahead": tell them apart.
  for (size_t k = 0; k < objects_.size(); ++k) {
    GridObjectOutcome& o = objects_[k];
    if (o.not_scored != "never ahead") continue;
    for (const PathPose& p : path_) {
      const Eigen::Isometry2d robot_T_world = isometry(p.world).inverse();
      double ahead = INFINITY;
      for (const auto& v : truth_objects_[k].footprint)
        ahead = std::min(ahead, (robot_T_world * v).x() - front);
      if (ahead > 0.0) {
        o.not_scored = "beside the path";
        break;
      }
    }
  }
  buildCorridor();
}

void GridEvaluator::buildCorridor() {
  const double cell = params_.corridor_cell;
  double reach = 0.0;
  for (const auto& p : robot_.footprint) reach = std::max(reach, p.norm());
  Eigen::Vector2d lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
  for (const PathPose& p : path_) {
    lo = lo.cwiseMin(p.world.head<2>());
    hi = hi.cwiseMax(p.world.head<2>());
  }
  // Cell edges on multiples of the cell size, so that corridor cells line up with a grid of the same size
  // laid out from the world origin.
  corridor_origin_ =
      ((lo - Eigen::Vector2d::Constant(reach + 2.0 * cell)) / cell).array().floor().matrix() * cell;
  const Eigen::Vector2d top = hi + Eigen::Vector2d::Constant(reach + 2.0 * cell);
  corridor_w_ = static_cast<int>(std::ceil((top.x() - corridor_origin_.x()) / cell));
  corridor_h_ = static_cast<int>(std::ceil((top.y() - corridor_origin_.y()) / cell));
  corridor_.assign(static_cast<size_t>(corridor_w_) * corridor_h_, 0);
  cell_min_score_.assign(corridor_.size(), std::numeric_limits<float>::infinity());
  auto mark = [&](const Eigen::Vector3d& pose) {
    const auto poly = transformed(isometry(pose), robot_.footprint);
    Eigen::Vector2d a = poly.front(), b = a;
    for (const auto& p : poly) {
      a = a.cwiseMin(p);
      b = b.cwiseMax(p);
    }
    const int c0 = static_cast<int>(std::floor((a.x() - corridor_origin_.x()) / cell));
    const int c1 = static_cast<int>(std::floor((b.x() - corridor_origin_.x()) / cell));
    const int r0 = static_cast<int>(std::floor((a.y() - corridor_origin_.y()) / cell));
    const int r1 = static_cast<int>(std::floor((b.y() - corridor_origin_.y()) / cell));
    for (int r = std::max(r0, 0); r <= std::min(r1, corridor_h_ - 1); ++r)
      for (int c = std::max(c0, 0); c <= std::min(c1, corridor_w_ - 1); ++c) {
        const Eigen::Vector2d centre = corridor_origin_ + Eigen::Vector2d((c + 0.5) * cell, (r + 0.5) * cell);
        if (polygonContains(poly, centre)) corridor_[static_cast<size_t>(r) * corridor_w_ + c] |= kCorridor;
      }
  };
  for (size_t i = 0; i < path_.size(); ++i) {
    if (i == 0) {
      mark(path_[0].world);
      continue;
    }
    const Eigen::Vector3d& a = path_[i - 1].world;
    const Eigen::Vector3d& b = path_[i].world;
    const double dyaw = std::remainder(b.z() - a.z(), 2.0 * std::numbers::pi);
    const double move = (b.head<2>() - a.head<2>()).norm() + std::abs(dyaw) * reach;
    const int n = std::max(1, static_cast<int>(std::ceil(move / (kSweepStepCells * cell))));
    for (int k = 1; k <= n; ++k) {
      const double u = static_cast<double>(k) / n;
      mark(Eigen::Vector3d(a.x() + u * (b.x() - a.x()), a.y() + u * (b.y() - a.y()), a.z() + u * dyaw));
    }
  }
  // Cells near an object are not "traversable floor": the per-beam truth counts the floor within a wheel of
  // a step as obstacle, so a cell whose square may come within a wheel radius of an outline is left out.
  const double keep_out = robot_.wheel_radius + cell * std::sqrt(0.5);
  for (int r = 0; r < corridor_h_; ++r)
    for (int c = 0; c < corridor_w_; ++c) {
      uint8_t& f = corridor_[static_cast<size_t>(r) * corridor_w_ + c];
      if (!(f & kCorridor)) continue;
      const Eigen::Vector2d centre = corridor_origin_ + Eigen::Vector2d((c + 0.5) * cell, (r + 0.5) * cell);
      for (const GridTruthObject& t : truth_objects_)
        if (distanceToPolygon(t.footprint, centre) <= keep_out) {
          f |= kExcluded;
          break;
        }
    }
}

int64_t GridEvaluator::cellIndex(const Eigen::Vector2d& world) const {
  const double cell = params_.corridor_cell;
  const int c = static_cast<int>(std::floor((world.x() - corridor_origin_.x()) / cell));
  const int r = static_cast<int>(std::floor((world.y() - corridor_origin_.y()) / cell));
  if (c < 0 || r < 0 || c >= corridor_w_ || r >= corridor_h_) return -1;
  return static_cast<int64_t>(r) * corridor_w_ + c;
}

int64_t GridEvaluator::corridorCells() const {
  int64_t n = 0;
  for (uint8_t f : corridor_) n += (f & (kCorridor | kExcluded)) == kCorridor;
  return n;
}

int GridEvaluator::poseIndexAt(int64_t stamp_ns) const {
  const auto it = std::upper_bound(path_.begin(), path_.end(), stamp_ns,
                                   [](int64_t t, const PathPose& p) { return t < p.stamp_ns; });
  return it == path_.begin() ? 0 : static_cast<int>(it - path_.begin()) - 1;
}

double GridEvaluator::spare(const GridObjectOutcome& o, int pose) const {
  const PathPose& p = path_[static_cast<size_t>(pose)];
  const double v = params_.stop_at_max_speed ? robot_.max_speed : p.v;
  return o.reach_s - p.s - robot_.stoppingDistanceAt(v);
}

bool GridEvaluator::inTime(const GridObjectOutcome& o, int pose) const {
  return path_[static_cast<size_t>(pose)].stamp_ns < o.reach_stamp_ns && spare(o, pose) >= 0.0;
}

Status GridEvaluator::addGrid(const GridFrame& g) {
  if (g.stamp_ns < last_grid_stamp_)
    return Status::badInput("grid at stamp " + std::to_string(g.stamp_ns) + " comes before the previous one");
  if (g.width < 0 || g.height < 0 || g.data.size() != static_cast<size_t>(g.width) * g.height ||
      !(g.resolution > 0.0))
    return Status::badInput("grid at stamp " + std::to_string(g.stamp_ns) + ": " +
                            std::to_string(g.data.size()) + " values for " + std::to_string(g.width) + " x " +
                            std::to_string(g.height) + " cells of " + std::to_string(g.resolution) + " m");
  last_grid_stamp_ = g.stamp_ns;
  ++grids_;
  const int pose = poseIndexAt(g.stamp_ns);
  const PathPose& p = path_[static_cast<size_t>(pose)];
  // world_T_odom at this moment; grid cell (c, r) -> odometry frame -> world.
  const Eigen::Isometry2d world_T_grid = isometry(p.world) * isometry(p.odom).inverse() * isometry(g.origin);
  const Eigen::Isometry2d grid_T_world = world_T_grid.inverse();
  const int threshold = static_cast<int>(std::ceil(params_.occupied_threshold * 100.0 - 1e-9));
  const double res = g.resolution;
  auto occupied = [&](int c, int r) { return g.data[static_cast<size_t>(r) * g.width + c] >= threshold; };
  for (size_t k = 0; k < objects_.size(); ++k) {
    GridObjectOutcome& o = objects_[k];
    if (!o.not_scored.empty() || o.grid_detected) continue;
    // The outline in cell units of this grid.
    std::vector<Eigen::Vector2d> poly = transformed(grid_T_world, truth_objects_[k].footprint);
    Eigen::Vector2d a(INFINITY, INFINITY), b(-INFINITY, -INFINITY);
    for (auto& v : poly) {
      v /= res;
      a = a.cwiseMin(v);
      b = b.cwiseMax(v);
    }
    bool hit = false;
    for (int r = std::max(0, static_cast<int>(std::floor(a.y())));
         !hit && r <= std::min(g.height - 1, static_cast<int>(std::floor(b.y()))); ++r)
      for (int c = std::max(0, static_cast<int>(std::floor(a.x())));
           c <= std::min(g.width - 1, static_cast<int>(std::floor(b.x()))); ++c) {
        if (!occupied(c, r)) continue;
        const std::vector<Eigen::Vector2d> square = {{c, r}, {c + 1.0, r}, {c + 1.0, r + 1.0}, {c, r + 1.0}};
        if (convexOverlap(square, poly)) {
          hit = true;
          break;
        }
      }
    if (!hit) continue;
    if (std::isnan(o.grid_first_distance)) {
      o.grid_first_distance = o.reach_s - p.s;
      o.grid_first_late = p.stamp_ns >= o.reach_stamp_ns;
    }
    if (inTime(o, pose)) {
      o.grid_detected = true;
      o.grid_spare = spare(o, pose);
    }
  }
  // Corridor cells occupied in this grid.
  for (int r = 0; r < g.height; ++r)
    for (int c = 0; c < g.width; ++c) {
      if (!occupied(c, r)) continue;
      const int64_t idx = cellIndex(world_T_grid * Eigen::Vector2d((c + 0.5) * res, (r + 0.5) * res));
      if (idx >= 0) corridor_[static_cast<size_t>(idx)] |= kGridOccupied;
    }
  return Status::ok();
}

Status GridEvaluator::addBag(const std::string& bag_path, const std::string& topic) {
  auto reader = BagReader::open(bag_path);
  if (!reader) return reader.status();
  return addBag(**reader, bag_path, topic);
}

Status GridEvaluator::addBag(BagReader& reader, const std::string& bag_path, const std::string& topic) {
  BagMessage msg;
  int64_t count = 0;
  for (;;) {
    auto more = reader.next(msg);
    if (!more) return more.status();
    if (!*more) break;
    if (msg.topic != topic) continue;
    auto grid = decodeOccupancyGrid(msg.data);
    if (!grid)
      return Status::badInput(bag_path + ": " + topic + " message " + std::to_string(count) + ": " +
                              grid.status().message());
    GridFrame f;
    f.stamp_ns = grid->stamp_ns;
    f.resolution = grid->resolution;
    f.width = static_cast<int>(grid->width);
    f.height = static_cast<int>(grid->height);
    f.origin =
        Eigen::Vector3d(grid->origin_position[0], grid->origin_position[1], yawOf(grid->origin_orientation));
    f.data = std::move(grid->data);
    if (Status s = addGrid(f); !s.isOk()) return Status::badInput(bag_path + ": " + s.message());
    ++count;
  }
  if (count == 0)
    return Status::badInput(bag_path + ": no " + topic + " message (not a `tread classify --map-out` bag?)");
  return Status::ok();
}

Status GridEvaluator::addPredictions(const Predictions& pred, const std::string& file) {
  const BeamTable& labels = *labels_;
  if (pred.beam_count != labels.header.beam_count)
    return Status::badInput(file + ": " + std::to_string(pred.beam_count) +
                            " beams per scan, the truth has " + std::to_string(labels.header.beam_count));
  const int c_cls = labels.header.columnIndex("class");
  const int c_x = labels.header.columnIndex("hit_x");
  const int c_y = labels.header.columnIndex("hit_y");
  has_scans_ = true;
  for (const PredictionScan& scan : pred.scans) {
    const int rec = labels.find(scan.stamp_ns);
    if (rec < 0)
      return Status::badInput(file + ": scan at stamp " + std::to_string(scan.stamp_ns) +
                              " is not in the truth");
    const BeamTableRecord& t = labels.records[static_cast<size_t>(rec)];
    const int pose = poseIndexAt(scan.stamp_ns);
    for (size_t b = 0; b < scan.label.size(); ++b) {
      const float score = scan.score[b];
      const Eigen::Vector2d hit(t.columns[static_cast<size_t>(c_x)][b],
                                t.columns[static_cast<size_t>(c_y)][b]);
      if (t.columns[static_cast<size_t>(c_cls)][b] == labelCode(TruthClass::NoReturn) || !hit.allFinite() ||
          std::isnan(score) || scan.label[b] == labelCode(PredictedLabel::Unknown))
        continue;
      const bool obstacle = scan.label[b] == labelCode(PredictedLabel::Obstacle);
      if (const int64_t idx = cellIndex(hit); idx >= 0) {
        cell_min_score_[static_cast<size_t>(idx)] =
            std::min(cell_min_score_[static_cast<size_t>(idx)], score);
        if (obstacle) corridor_[static_cast<size_t>(idx)] |= kScanOccupied;
      }
      for (size_t k = 0; k < objects_.size(); ++k) {
        GridObjectOutcome& o = objects_[k];
        if (!o.not_scored.empty() || !inTime(o, pose)) continue;
        if (distanceToPolygon(truth_objects_[k].footprint, hit) > params_.hit_tolerance) continue;
        o.scan_min_score = std::min(o.scan_min_score, score);
        o.scan_detected = o.scan_detected || obstacle;
      }
    }
  }
  return Status::ok();
}

GridEvaluation GridEvaluator::result(const std::string& name) const {
  GridEvaluation e;
  e.name = name;
  e.grids = grids_;
  e.objects = objects_;
  e.has_scans = has_scans_;
  std::vector<float> cell_scores;
  for (size_t i = 0; i < corridor_.size(); ++i) {
    const uint8_t f = corridor_[i];
    if ((f & (kCorridor | kExcluded)) != kCorridor) continue;
    ++e.corridor_cells;
    if ((f & kGridOccupied) != 0) {
      ++e.grid_false_occupied;
      const auto row = static_cast<int>(i / static_cast<size_t>(corridor_w_));
      const auto col = static_cast<int>(i % static_cast<size_t>(corridor_w_));
      e.grid_false_cells.push_back({corridor_origin_.x() + (col + 0.5) * params_.corridor_cell,
                                    corridor_origin_.y() + (row + 0.5) * params_.corridor_cell});
    }
    e.scan_false_occupied += (f & kScanOccupied) != 0;
    cell_scores.push_back(cell_min_score_[i]);
  }
  // The single-scan threshold at the grid's false-occupied rate: a cell is occupied at threshold c when a
  // beam of score below c hit it, so the k-th smallest cell score (k = the grid's false-occupied cells)
  // occupies at most k cells.
  if (has_scans_ && !cell_scores.empty()) {
    std::sort(cell_scores.begin(), cell_scores.end());
    const size_t k = static_cast<size_t>(e.grid_false_occupied);
    e.threshold_at_grid_rate =
        k < cell_scores.size() ? cell_scores[k] : std::numeric_limits<double>::infinity();
    for (float s : cell_scores) e.scan_false_occupied_at_threshold += s < e.threshold_at_grid_rate;
  }
  std::map<std::pair<std::string, double>, GridDetectionRow> rows;
  for (const GridObjectOutcome& o : e.objects) {
    if (!o.not_scored.empty()) continue;
    GridDetectionRow& row = rows[{o.type, o.height}];
    row.type = o.type;
    row.height = o.height;
    ++row.objects;
    row.grid_detected += o.grid_detected;
    row.scan_detected += o.scan_detected;
    row.scan_detected_at_grid_rate += o.scan_min_score < e.threshold_at_grid_rate;
  }
  for (auto& [key, row] : rows) e.rows.push_back(row);
  return e;
}

namespace {

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return std::isnan(v) ? "-" : (v > 0 ? "inf" : "-inf");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string fraction(int64_t num, int64_t den, int digits) {
  return fixed(ratio(num, den), digits) + " (" + std::to_string(num) + "/" + std::to_string(den) + ")";
}

std::string heightText(double h) {
  return fixed(100.0 * h, std::abs(100.0 * h - std::round(100.0 * h)) < 1e-6 ? 0 : 1) + " cm";
}

std::string stopText(const GridTruth& truth, const GridEvaluatorParams& params) {
  const RobotModel& r = truth.robot;
  std::ostringstream s;
  s << "robot " << r.name << ": front x " << fixed(r.frontX(), 3) << " m, max_speed " << fixed(r.max_speed, 2)
    << " m/s, max_decel " << fixed(r.max_decel, 2) << " m/s^2, reaction_time " << fixed(r.reaction_time, 2)
    << " s; s_stop at max_speed " << fixed(r.stoppingDistanceAt(r.max_speed), 3) << " m; in time = s_stop at "
    << (params.stop_at_max_speed ? "max_speed" : "the true speed") << "\n";
  return s.str();
}

}  // namespace

std::string gridEvaluationText(const std::vector<GridEvaluation>& results, const GridTruth& truth,
                               const GridEvaluatorParams& params) {
  std::ostringstream out;
  out << "grid evaluation against " << truth.dir << "\n" << stopText(truth, params);
  if (results.empty()) return out.str();
  out << "occupied = occupancy >= " << fixed(params.occupied_threshold, 2)
      << "; corridor: " << results.front().corridor_cells << " traversable cells of "
      << fixed(params.corridor_cell, 3) << " m\n\n";
  const int label_w = 50, col_w = 22;
  auto row = [&](const std::string& label, const std::vector<std::string>& cells) {
    std::string line = label;
    line.resize(std::max<size_t>(line.size() + 1, label_w), ' ');
    for (const auto& c : cells) {
      std::string cell = c;
      cell.resize(std::max<size_t>(cell.size() + 1, col_w), ' ');
      line += cell;
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out << line << "\n";
  };
  std::vector<std::string> names;
  for (const auto& r : results) names.push_back(r.name);
  row("", names);
  std::vector<std::string> cells;
  for (const auto& r : results) cells.push_back(std::to_string(r.grids));
  row("grids", cells);
  cells.clear();
  for (const auto& r : results) cells.push_back(fraction(r.grid_false_occupied, r.corridor_cells, 4));
  row("false-occupied, grid", cells);
  cells.clear();
  for (const auto& r : results)
    cells.push_back(r.has_scans ? fraction(r.scan_false_occupied, r.corridor_cells, 4) : "-");
  row("false-occupied, single scan (labels)", cells);
  cells.clear();
  for (const auto& r : results)
    cells.push_back(r.has_scans ? fraction(r.scan_false_occupied_at_threshold, r.corridor_cells, 4) : "-");
  row("false-occupied, single scan (at grid rate)", cells);
  cells.clear();
  for (const auto& r : results) cells.push_back(r.has_scans ? fixed(r.threshold_at_grid_rate, 4) : "-");
  row("  score threshold at the grid's rate", cells);
  // Detection rows: the union of the groups of every column.
  std::map<std::pair<std::string, double>, int> groups;
  for (const auto& r : results)
    for (const auto& g : r.rows) groups[{g.type, g.height}] = 1;
  for (const auto& [key, unused] : groups) {
    const std::string what = key.first + " " + heightText(key.second);
    for (int kind = 0; kind < 3; ++kind) {
      cells.clear();
      for (const auto& r : results) {
        const GridDetectionRow* g = nullptr;
        for (const auto& x : r.rows)
          if (x.type == key.first && x.height == key.second) g = &x;
        if (!g) {
          cells.push_back("-");
          continue;
        }
        const int n = kind == 0   ? g->grid_detected
                      : kind == 1 ? g->scan_detected
                                  : g->scan_detected_at_grid_rate;
        cells.push_back(kind > 0 && !r.has_scans ? "-" : fraction(n, g->objects, 2));
      }
      row((kind == 0   ? "detected, grid: "
           : kind == 1 ? "  single scan (labels): "
                       : "  single scan (at grid rate): ") +
              what,
          cells);
    }
  }
  out << "\nobjects (" << results.front().name
      << "): id type height: reached at s | grid spare / first seen | single scan\n";
  for (const auto& o : results.front().objects) {
    out << "  " << o.id << " " << o.type << " " << heightText(o.height) << ": ";
    if (!o.not_scored.empty()) {
      out << "not scored (" << o.not_scored << ")\n";
      continue;
    }
    out << "s " << fixed(o.reach_s, 2) << " m | "
        << (o.grid_detected ? "in time, " + fixed(o.grid_spare, 3) + " m to spare" : "missed")
        << ", first occupied "
        << (std::isnan(o.grid_first_distance) ? "never"
            : o.grid_first_late               ? "after the front reached it"
                                              : fixed(o.grid_first_distance, 3) + " m before")
        << " | "
        << (results.front().has_scans ? (o.scan_detected ? "detected" : "missed") +
                                            std::string(", min score ") + fixed(o.scan_min_score, 4)
                                      : "-")
        << "\n";
  }
  return out.str();
}

std::string gridEvaluationJson(const std::vector<GridEvaluation>& results, const GridTruth& truth,
                               const GridEvaluatorParams& params) {
  const RobotModel& r = truth.robot;
  JsonWriter j;
  j.beginObject()
      .field("truth", truth.dir)
      .field("occupied_threshold", params.occupied_threshold)
      .field("corridor_cell", params.corridor_cell)
      .field("lateral_reach", params.lateral_reach)
      .field("stop_speed", std::string(params.stop_at_max_speed ? "max_speed" : "true_speed"));
  j.key("robot")
      .beginObject()
      .field("name", r.name)
      .field("front_x", r.frontX())
      .field("max_speed", r.max_speed)
      .field("max_decel", r.max_decel)
      .field("reaction_time", r.reaction_time)
      .field("s_stop_at_max_speed", r.stoppingDistanceAt(r.max_speed))
      .endObject();
  j.key("grids").beginArray();
  for (const auto& e : results) {
    j.beginObject()
        .field("name", e.name)
        .field("grids", e.grids)
        .field("corridor_cells", e.corridor_cells)
        .field("grid_false_occupied", e.grid_false_occupied)
        .field("grid_false_occupied_fraction", e.gridFalseOccupiedFraction());
    j.key("grid_false_cells").beginArray();
    for (const auto& c : e.grid_false_cells) j.beginArray().value(c[0]).value(c[1]).endArray();
    j.endArray();
    if (e.has_scans) {
      j.field("scan_false_occupied", e.scan_false_occupied)
          .field("scan_false_occupied_fraction", e.scanFalseOccupiedFraction())
          .field("threshold_at_grid_rate", e.threshold_at_grid_rate)
          .field("scan_false_occupied_at_threshold", e.scan_false_occupied_at_threshold);
    }
    j.key("by_height").beginArray();
    for (const auto& g : e.rows) {
      j.beginObject()
          .field("type", g.type)
          .field("height", g.height)
          .field("objects", g.objects)
          .field("grid_detected", g.grid_detected);
      if (e.has_scans)
        j.field("scan_detected", g.scan_detected)
            .field("scan_detected_at_grid_rate", g.scan_detected_at_grid_rate);
      j.endObject();
    }
    j.endArray();
    j.key("objects").beginArray();
    for (const auto& o : e.objects) {
      j.beginObject()
          .field("id", o.id)
          .field("type", o.type)
          .field("height", o.height)
          .field("obstacle", o.obstacle);
      if (!o.not_scored.empty()) {
        j.field("not_scored", o.not_scored).endObject();
        continue;
      }
      j.field("reach_s", o.reach_s)
          .field("reach_stamp_ns", o.reach_stamp_ns)
          .field("grid_detected", o.grid_detected)
          .field("grid_spare", o.grid_spare)
          .field("grid_first_distance", o.grid_first_distance)
          .field("grid_first_late", o.grid_first_late);
      if (e.has_scans)
        j.field("scan_detected", o.scan_detected)
            .field("scan_min_score", static_cast<double>(o.scan_min_score));
      j.endObject();
    }
    j.endArray().endObject();
  }
  j.endArray().endObject();
  return j.str();
}

}  // namespace tread
