#pragma once
/// @file TerrainFeatureGrid.hpp
/// Registration of lidar points by odometry into the rolling terrain-analysis grid and the per-cell feature
/// of the terrain-class map (the terrain-adaptive obstacle detection paper, Sec. IV-A, IV-C): maximum, mean
/// and standard deviation of the remission, roughness (the smallest eigenvalue of the point covariance) and
/// slope (the angle between the vertical and that eigenvalue's eigenvector).

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "tread/io/PointDatasets.hpp"
#include "tread/core/RollingGrid.hpp"
#include "tread/terrain/TerrainClass.hpp"

namespace tread {

/// Parameters of the terrain-class map. Defaults: the paper's grid (0.2 m, 300 x 300, d = 0.5 m, Sec. VI)
/// and its locking rule (more than 10 views, best class above 0.9, Sec. IV-C); min_points and the reset
/// period t, which the paper does not give, are tread's choices (doc/terrain3d.md).
struct ClassMapParams {
  double resolution = 0.2;        ///< cell side [m]
  int size = 300;                 ///< cells per side
  double update_distance = 0.5;   ///< d: travel between two terrain updates [m]
  int min_points = 10;            ///< a cell needs at least this many points for a feature
  int lock_views = 10;            ///< a cell seen more than this many times ...
  double lock_probability = 0.9;  ///< ... with its best class above this is locked
  double reset_period = 10.0;     ///< t: locked cells are reset every t seconds [s]
};

/// The five features, in the paper's order (Sec. IV-A).
inline constexpr int kTerrainFeatureCount = 5;
using TerrainFeatureVector = std::array<float, kTerrainFeatureCount>;
inline constexpr std::array<const char*, kTerrainFeatureCount> kTerrainFeatureNames{
    "max_remission", "mean_remission", "std_remission", "roughness", "slope"};

/// The feature of one cell.
struct CellFeature {
  Eigen::Vector2i cell = Eigen::Vector2i::Zero();  ///< global cell index (grid frame)
  TerrainFeatureVector f{};  ///< remission max, mean, std [sensor units]; roughness [m^2]; slope [rad]
  uint32_t points = 0;
  /// Labelled points of the cell per terrain class (when the registered points carried labels).
  std::array<uint32_t, kTerrainClassCount> label_counts{};
};

/// Running sums of one cell (coordinates relative to its corner, so that double sums stay exact).
struct FeatureCellSums {
  uint32_t n = 0;
  float max_r = 0.0f;
  double sum_r = 0.0, sum_r2 = 0.0;
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  Eigen::Matrix3d ss = Eigen::Matrix3d::Zero();
  std::array<uint32_t, kTerrainClassCount> labels{};
};

/// The grid frame is the odometry frame (KITTI: the lidar frame of frame 0), z up. A cell keeps running
/// sums of its points (count, remission sum, square sum and maximum, coordinate sums and products relative
/// to the cell's corner), which give exactly the statistics of its raw points: the paper's "temporarily
/// store the raw points until we compute a feature", in O(1) memory per cell.
class TerrainFeatureGrid {
 public:
  /// @throw std::invalid_argument for a resolution or size out of range, or min_points below 3.
  explicit TerrainFeatureGrid(const ClassMapParams& params = {});

  /// Centres the window on the robot (grid frame [m]); cells that leave it are dropped.
  void moveTo(const Eigen::Vector2d& centre) { grid_.moveTo(centre); }
  /// Registers one scan. @param points sensor frame. @param sensor_to_grid the sensor pose in the grid frame.
  /// @param labels optional per-point terrain class (counted per cell for training and scoring).
  /// @return the points registered (finite and inside the window).
  size_t add(std::span<const DatasetPoint> points, const Eigen::Isometry3d& sensor_to_grid,
             std::span<const std::optional<TerrainClass>> labels = {});
  /// The feature of every cell with at least min_points points; those cells start empty again, the others
  /// keep their points for the next update. @param out receives the features (cleared first).
  void computeFeatures(std::vector<CellFeature>& out);

  const ClassMapParams& params() const { return params_; }
  const RollingGrid<FeatureCellSums>& grid() const { return grid_; }

 private:
  ClassMapParams params_;
  RollingGrid<FeatureCellSums> grid_;
};

/// The label of a cell for training and scoring: the majority terrain class of its labelled points, when
/// it holds at least kMinLabelledPoints labelled points and at least `purity` of them carry it (the paper
/// labels "only cells for which we could doubtless determine the class"); std::nullopt otherwise. Points of
/// unlabelled frames registered into the cell count for its feature, not for its label.
inline constexpr uint32_t kMinLabelledPoints = 3;
std::optional<TerrainClass> cellLabel(const std::array<uint32_t, kTerrainClassCount>& label_counts,
                                      double purity = 0.8);
inline std::optional<TerrainClass> cellLabel(const CellFeature& cell, double purity = 0.8) {
  return cellLabel(cell.label_counts, purity);
}

/// The feature of a point set from its sums (exposed for tests). @return std::nullopt for fewer than 3
/// points.
std::optional<TerrainFeatureVector> featureOf(const FeatureCellSums& sums);

}  // namespace tread
