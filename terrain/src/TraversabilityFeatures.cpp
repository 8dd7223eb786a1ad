#include "tread/terrain/TraversabilityFeatures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "tread/terrain/TerrainClassMap.hpp"

namespace tread {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr int kMaxWindow = 10000;

}  // namespace

std::vector<std::string> traversabilityFeatureNames(int semantic_classes) {
  std::vector<std::string> names(kGeometricTraversabilityFeatureNames.begin(),
                                 kGeometricTraversabilityFeatureNames.end());
  for (int c = 0; c < kTerrainClassCount; ++c)
    names.push_back(std::string("p_") + terrainClassName(static_cast<TerrainClass>(c)));
  for (int c = 0; c < semantic_classes; ++c) names.push_back("semantic_" + std::to_string(c));
  return names;
}

size_t TraversabilityFeatures::validCount() const {
  return static_cast<size_t>(std::count(valid.begin(), valid.end(), uint8_t{1}));
}

Eigen::Vector3d upwardNormalOfSums(uint32_t n, const Eigen::Vector3d& s, const Eigen::Matrix3d& ss,
                                   double min_spread) {
  if (n < 3) return Eigen::Vector3d::Zero();
  const double inv = 1.0 / static_cast<double>(n);
  const Eigen::Vector3d mean = s * inv;
  const Eigen::Matrix3d cov = ss * inv - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  if (eig.info() != Eigen::Success) return Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = eig.eigenvectors().col(0);  // eigenvalues ascending
  // Points along a line (one ring crossing the cell) leave the normal free about it: no normal.
  if (!(eig.eigenvalues()(1) >= min_spread * min_spread) || eig.eigenvalues()(1) <= 0.0)
    return Eigen::Vector3d::Zero();
  return normal.z() < 0 ? Eigen::Vector3d(-normal) : normal;
}

double differenceOfNormals(const Eigen::Vector3d& n_small, const Eigen::Vector3d& n_large) {
  return std::min(1.0, 0.5 * (n_small - n_large).norm());
}

TraversabilityFeatureExtractor::TraversabilityFeatureExtractor(const TraversabilityParams& params)
    : params_(params), ground_(params.ground) {
  if (!(params.resolution > 0.0) || !std::isfinite(params.resolution) || params.window < 1 ||
      params.window > kMaxWindow || !(params.min_normal_spread >= 0.0) || params.step_block < 0 || params.ground_block < 0 || params.don_block < 0)
    throw std::invalid_argument("traversability features: resolution or window out of range");
  cell_of_slot_.assign(static_cast<size_t>(params.window) * static_cast<size_t>(params.window), -1);
}

Status TraversabilityFeatureExtractor::compute(std::span<const DatasetPoint> points,
                                             const Eigen::Isometry3d& sensor_to_grid, const TerrainClassMap* map,
                                             std::span<const float> semantic, int semantic_classes,
                                             TraversabilityFeatures& out, std::span<const float> plane_heights) {
  const size_t n = points.size();
  if (!semantic.empty() && (semantic_classes < 1 || semantic.size() != n * static_cast<size_t>(semantic_classes)))
    return Status::badInput("traversability features: " + std::to_string(semantic.size()) +
                            " semantic probabilities for " + std::to_string(n) + " points of " +
                            std::to_string(semantic_classes) + " classes");
  if (!plane_heights.empty() && plane_heights.size() != n)
    return Status::badInput("traversability features: " + std::to_string(plane_heights.size()) +
                            " ground plane heights for " + std::to_string(n) + " points");
  const int w = params_.window;
  const int semantic_columns = semantic.empty() ? 0 : semantic_classes;
  out.columns = kGeometricTraversabilityFeatureCount + kTraversabilityTerrainColumns + semantic_columns;
  out.rows.assign(n * static_cast<size_t>(out.columns), kNaN);
  out.valid.assign(n, 0);
  // The cells are the grid frame's global cells (floor(x / resolution), as RollingGrid and so the terrain-class
  // map index them), in a window of w x w around the sensor's cell. Coordinates are kept relative to the sensor
  // in double, so that the sums stay small and a position far from the origin loses nothing to float.
  const double res = params_.resolution;
  const Eigen::Vector3d t = sensor_to_grid.translation();
  const Eigen::Matrix3d rot = sensor_to_grid.linear();
  const double lo_x = std::floor(t.x() / res) - w / 2, lo_y = std::floor(t.y() / res) - w / 2;
  origin_cell_ = Eigen::Vector2d(lo_x, lo_y);
  relative_.resize(n);
  slot_of_point_.assign(n, -1);
  for (int32_t slot : occupied_slots_) cell_of_slot_[static_cast<size_t>(slot)] = -1;
  occupied_slots_.clear();
  cells_.clear();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f& p = points[i].xyz;
    if (!p.allFinite()) continue;
    const Eigen::Vector3d r = rot * p.cast<double>();
    relative_[i] = r;
    const double cx = std::floor((r.x() + t.x()) / res) - lo_x, cy = std::floor((r.y() + t.y()) / res) - lo_y;
    if (!(cx >= 0 && cx < w && cy >= 0 && cy < w)) continue;
    const int32_t slot = static_cast<int32_t>(cy) * w + static_cast<int32_t>(cx);
    int32_t& cell = cell_of_slot_[static_cast<size_t>(slot)];
    if (cell < 0) {
      cell = static_cast<int32_t>(cells_.size());
      cells_.push_back(CellSums{0, r.z(), r.z()});
      occupied_slots_.push_back(slot);
    }
    CellSums& c = cells_[static_cast<size_t>(cell)];
    ++c.n;
    c.z_min = std::min(c.z_min, r.z());
    c.z_max = std::max(c.z_max, r.z());
    c.s += r;
    c.ss.noalias() += r * r.transpose();
    slot_of_point_[i] = slot;
  }
  // Per occupied cell: the block aggregates and the cell's geometric features.
  struct CellFeatureValues {
    float cell_step, block_step, slope, don;
    double ground_z;
    std::array<float, kTerrainClassCount> p;
  };
  std::vector<CellFeatureValues> values(cells_.size());
  const auto forBlock = [&](int32_t slot, int h, auto&& f) {
    const int x0 = slot % w, y0 = slot / w;
    for (int y = std::max(0, y0 - h); y <= std::min(w - 1, y0 + h); ++y)
      for (int x = std::max(0, x0 - h); x <= std::min(w - 1, x0 + h); ++x) {
        const int32_t c = cell_of_slot_[static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x)];
        if (c >= 0) f(cells_[static_cast<size_t>(c)]);
      }
  };
  for (size_t k = 0; k < cells_.size(); ++k) {
    const int32_t slot = occupied_slots_[k];
    const CellSums& c = cells_[k];
    CellFeatureValues& v = values[k];
    v.cell_step = static_cast<float>(c.z_max - c.z_min);
    double lo = c.z_min, hi = c.z_max;
    forBlock(slot, params_.step_block, [&](const CellSums& b) {
      lo = std::min(lo, b.z_min);
      hi = std::max(hi, b.z_max);
    });
    v.block_step = static_cast<float>(hi - lo);
    double ground = c.z_min;
    forBlock(slot, params_.ground_block, [&](const CellSums& b) { ground = std::min(ground, b.z_min); });
    v.ground_z = ground;
    CellSums block;
    forBlock(slot, params_.don_block, [&](const CellSums& b) {
      block.n += b.n;
      block.s += b.s;
      block.ss += b.ss;
    });
    const Eigen::Vector3d n_cell = upwardNormalOfSums(c.n, c.s, c.ss, params_.min_normal_spread);
    const Eigen::Vector3d n_block = upwardNormalOfSums(block.n, block.s, block.ss, params_.min_normal_spread);
    // A zero vector is "no normal"; a unit normal may be horizontal (a wall cell).
    const bool cell_plane = n_cell.squaredNorm() > 0.0, block_plane = n_block.squaredNorm() > 0.0;
    const Eigen::Vector3d& n_slope = cell_plane ? n_cell : n_block;
    v.slope = cell_plane || block_plane ? static_cast<float>(std::acos(std::clamp(n_slope.z(), 0.0, 1.0))) : 0.0f;
    v.don = cell_plane && block_plane ? static_cast<float>(differenceOfNormals(n_cell, n_block)) : 0.0f;
    v.p.fill(1.0f / kTerrainClassCount);
    if (map) {
      // The cell's centre in the grid frame: the map's cell of the same global index (equal resolutions).
      const double mx = (origin_cell_.x() + slot % w + 0.5) * res, my = (origin_cell_.y() + slot / w + 0.5) * res;
      const ClassCell* cc = map->cellAt(mx, my);
      if (cc && std::any_of(cc->p.begin(), cc->p.end(), [](float x) { return x > 0.0f; })) v.p = cc->p;
    }
  }
  if (plane_heights.empty()) {
    // The ground planes bin around the sensor in its levelled frame: sensor_to_grid without its yaw.
    const double yaw = std::atan2(rot(1, 0), rot(0, 0));
    const Eigen::Matrix3f levelling =
        (Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * rot).cast<float>();
    ground_.fit(points, levelling, plane_height_);
    plane_heights = plane_height_;
  }
  for (size_t i = 0; i < n; ++i) {
    const int32_t slot = slot_of_point_[i];
    if (slot < 0) continue;
    const CellFeatureValues& v = values[static_cast<size_t>(cell_of_slot_[static_cast<size_t>(slot)])];
    float* row = out.rows.data() + i * static_cast<size_t>(out.columns);
    row[0] = v.cell_step;
    row[1] = v.block_step;
    row[2] = static_cast<float>(relative_[i].z() - v.ground_z);
    const float h = plane_heights[i];
    row[3] = std::isnan(h)   ? kNoGroundPlaneHeight
             : std::isinf(h) ? kSteepGroundPlaneHeight
                             : std::clamp(h, -kMaxGroundPlaneHeight, kMaxGroundPlaneHeight);
    row[4] = v.slope;
    row[5] = v.don;
    std::copy(v.p.begin(), v.p.end(), row + kGeometricTraversabilityFeatureCount);
    bool ok = true;
    for (int s = 0; s < semantic_columns; ++s) {
      const float x = semantic[i * static_cast<size_t>(semantic_columns) + static_cast<size_t>(s)];
      ok = ok && std::isfinite(x);
      row[kGeometricTraversabilityFeatureCount + kTraversabilityTerrainColumns + s] = x;
    }
    out.valid[i] = ok;
    if (!ok) std::fill(row, row + out.columns, kNaN);
  }
  return Status::ok();
}

}  // namespace tread
