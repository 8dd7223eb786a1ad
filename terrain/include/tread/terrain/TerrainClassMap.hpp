#pragma once
/// @file TerrainClassMap.hpp
/// The terrain-class map (the terrain-adaptive obstacle detection paper, Sec. IV-C): per cell of a rolling
/// grid, the class distribution P(c | f_1..f_n) fused from the forest's votes by Bayes' rule with a uniform
/// prior (eq. 1), cells locked once seen more than 10 times with their best class above 0.9, locked cells
/// reset every t seconds; and TerrainMapper, which registers scans and runs the update every d of travel.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "tread/io/PointDatasets.hpp"
#include "tread/core/RollingGrid.hpp"
#include "tread/terrain/TerrainClass.hpp"
#include "tread/terrain/TerrainFeatureGrid.hpp"
#include "tread/terrain/TerrainForest.hpp"

namespace tread {

/// One cell of the map.
struct ClassCell {
  std::array<float, kTerrainClassCount> p{};  ///< P(c | f_1..f_n); all 0 = never updated
  uint16_t views = 0;                         ///< features fused
  bool locked = false;
};

/// The fused class distributions.
class TerrainClassMap {
 public:
  /// @throw std::invalid_argument for a resolution or size out of range.
  explicit TerrainClassMap(const ClassMapParams& params = {});

  void moveTo(const Eigen::Vector2d& centre) { grid_.moveTo(centre); }
  /// Smoothed inverse sensor model of one feature: (votes_c + 1) / (trees + K) for the K classes in use,
  /// 0 for the others.
  static std::array<float, kTerrainClassCount> smoothedVotes(
      const ForestVotes& votes, int trees, const std::array<bool, kTerrainClassCount>& in_use);
  /// Fuses one feature of a cell (eq. 1): p_c <- eta p_c P(c | f) / P(c), the uniform prior over the classes
  /// in use, starting from that prior; no class falls below 1e-6 (floored, renormalised), so a run of votes
  /// never rules one out for good. A locked cell is left as it is. @return false when the cell lies outside
  /// the window or is locked.
  bool fuse(const Eigen::Vector2i& cell, const std::array<float, kTerrainClassCount>& likelihood);
  /// Resets every locked cell to unknown when t seconds have passed since the last reset (the first call
  /// only starts the clock). @return the cells reset.
  size_t resetLockedIfDue(double now_s);

  /// Replaces a cell's state (offline evaluation). @return false outside the window.
  bool setCell(const Eigen::Vector2i& cell, const ClassCell& state) {
    if (!grid_.inWindow(cell)) return false;
    grid_.at(cell) = state;
    return true;
  }
  /// The cell at a grid-frame point; nullptr outside the window.
  const ClassCell* cellAt(double x, double y) const { return grid_.find(x, y); }
  /// The most likely class at a grid-frame point; std::nullopt outside the window or never updated.
  std::optional<TerrainClass> classAt(double x, double y) const;
  /// The most likely class of a cell; std::nullopt when never updated.
  static std::optional<TerrainClass> best(const ClassCell& c);

  const RollingGrid<ClassCell>& grid() const { return grid_; }
  const ClassMapParams& params() const { return params_; }

 private:
  ClassMapParams params_;
  RollingGrid<ClassCell> grid_;
  std::optional<double> last_reset_;
};

/// What one terrain update did.
struct TerrainUpdateStats {
  size_t features = 0;  ///< cells with a feature
  size_t fused = 0;     ///< of them, fused (not locked)
  size_t reset = 0;     ///< locked cells reset
};

/// Registration, features, forest and fusion: the terrain-analysis side of the paper's two threads (here
/// called in turn; the caller owns the threading).
class TerrainMapper {
 public:
  /// @param forest the trained forest (not owned; must outlive the mapper); nullptr: features only, no
  ///   fusion (training). @throw std::invalid_argument for parameters out of range.
  TerrainMapper(const ClassMapParams& params, const TerrainForest* forest);

  /// Registers one scan and, once the sensor has travelled d since the last update (and at the first scan,
  /// so that the map is not empty before the robot moves), runs the update.
  /// @param points sensor frame. @param sensor_to_grid the sensor pose in the odometry frame. @param stamp_s
  ///   the scan time (for the reset period). @param labels optional per-point terrain class (counted per
  ///   cell, CellFeature::label_counts). @return true if an update ran.
  bool addScan(std::span<const DatasetPoint> points, const Eigen::Isometry3d& sensor_to_grid, double stamp_s,
               std::span<const std::optional<TerrainClass>> labels = {});
  /// Runs an update now: features, votes, fusion, the reset rule (features only without a forest).
  TerrainUpdateStats update(double stamp_s);

  const TerrainClassMap& map() const { return map_; }
  const TerrainFeatureGrid& features() const { return grid_; }
  /// The features and votes of the last update (for reports and tests).
  const std::vector<CellFeature>& lastFeatures() const { return features_; }
  const std::vector<ForestVotes>& lastVotes() const { return votes_; }
  const TerrainUpdateStats& lastUpdate() const { return stats_; }

 private:
  ClassMapParams params_;
  const TerrainForest* forest_;
  TerrainFeatureGrid grid_;
  TerrainClassMap map_;
  std::optional<Eigen::Vector3d> last_position_;
  double travelled_ = 0.0;
  bool updated_once_ = false;
  std::vector<CellFeature> features_;
  std::vector<TerrainFeatureVector> f_;
  std::vector<ForestVotes> votes_;
  TerrainUpdateStats stats_;
};

}  // namespace tread
