#pragma once
/// @file TraversabilityFeatures.hpp
/// The per-point inputs of the safe / risky / obstacle forest (the geometric and visual paper, Sec. III-B and
/// III-C; doc/terrain3d.md, "Safe / risky / obstacle"): geometric features of the point's grid cell (the
/// largest step height, the slope from PCA, the roughness as a Difference of Normals at two supports), the
/// point's height above the local ground, the terrain-class probabilities of the cell, and optionally the
/// point's semantic class probabilities from the user's own camera segmentation.

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "tread/core/Status.hpp"
#include "tread/io/PointDatasets.hpp"
#include "tread/terrain/ConcentricZoneGround.hpp"
#include "tread/terrain/TerrainClass.hpp"

namespace tread {

class TerrainClassMap;

/// Grid and supports of the geometric features. The cells are squares in the grid frame (z up); the
/// supports are blocks of (2 h + 1)^2 cells around a point's cell.
struct TraversabilityParams {
  double resolution = 0.2;  ///< cell side [m]; cells are the grid frame's floor(x / resolution), so with the
                            ///< terrain-class map's resolution (0.2 m) a cell is one map cell with one class
  int window = 600;         ///< cells per side of the window around the sensor (120 m); points beyond: none
  int step_block = 1;       ///< half width of the block of the block step height (3 x 3 cells, 0.6 m)
  int ground_block = 2;     ///< half width of the block whose lowest point is the local ground (1 m)
  int don_block = 2;        ///< half width of the DoN's large support; the small support is the cell
  double min_normal_spread = 0.01;  ///< a support thinner than this across has no normal [m]
  GroundParams ground;              ///< the ground planes of height_above_plane (the detectors' defaults)
};

/// height_above_plane where the point's bin has no plane (too sparse, outside the zones) and where the bin's
/// plane is too steep to be ground: values outside the clamped range of real heights, so a tree can split them
/// off [m].
inline constexpr float kNoGroundPlaneHeight = -20.0f;
inline constexpr float kSteepGroundPlaneHeight = 20.0f;
inline constexpr float kMaxGroundPlaneHeight = 10.0f;  ///< real heights are clamped to +-this

/// The geometric columns, then the four terrain-class probabilities (TerrainClass order), then
/// `semantic_classes` semantic probabilities named "semantic_0" ...
inline constexpr int kGeometricTraversabilityFeatureCount = 6;
inline constexpr std::array<const char*, kGeometricTraversabilityFeatureCount> kGeometricTraversabilityFeatureNames{
    "cell_step", "block_step", "height_above_ground", "height_above_plane", "slope", "don"};
inline constexpr int kTraversabilityTerrainColumns = kTerrainClassCount;
/// The column names for a number of semantic classes.
std::vector<std::string> traversabilityFeatureNames(int semantic_classes);

/// Per-point feature rows of one scan.
struct TraversabilityFeatures {
  int columns = 0;          ///< features per point
  std::vector<float> rows;  ///< point-major, `columns` per point (all NaN where the point has none)
  std::vector<uint8_t> valid;  ///< 1 where the point has features (finite, inside the window)
  size_t validCount() const;
  std::span<const float> row(size_t point) const {
    return {rows.data() + point * static_cast<size_t>(columns), static_cast<size_t>(columns)};
  }
};

/// Computes the features of one scan. Per cell: its points' count, lowest and highest z and the sums of the
/// coordinates and their products (relative to the sensor's position, in double). From those:
/// - cell_step = highest - lowest z of the cell; block_step the same over the step block [m];
/// - height_above_ground = the point's z - the lowest z of the ground block [m];
/// - height_above_plane = the point's height above its bin's ground plane (ConcentricZoneGround, in the sensor
///   frame levelled by sensor_to_grid's roll and pitch), clamped to +-kMaxGroundPlaneHeight; kNoGroundPlaneHeight
///   without a plane, kSteepGroundPlaneHeight in a steep bin [m];
/// - slope = the angle between the vertical and the normal of the cell's points (the eigenvector of the
///   smallest eigenvalue of their covariance), or of the DoN block's points when the cell's points fix no
///   plane (fewer than 3, or thinner than min_normal_spread), 0 when neither does [rad];
/// - don = |n_cell - n_block| / 2 with both normals pointing up: the Difference of Normals magnitude [26] in
///   [0, 1], with the cell and the DoN block as the small and the large support (0 without a cell normal).
class TraversabilityFeatureExtractor {
 public:
  /// @throw std::invalid_argument for a resolution or window out of range or a negative block.
  explicit TraversabilityFeatureExtractor(const TraversabilityParams& params = {});

  /// @param points sensor frame. @param sensor_to_grid the sensor pose in the grid frame (z up; the
  ///   terrain-class map's frame). @param map the terrain-class map, or nullptr: a cell the map has not
  ///   classified (or no map) gets the uniform 1/4 per class. @param semantic optional, point-major
  ///   `semantic_classes` probabilities per point (empty: none); a point with a non-finite one has no
  ///   features. @param plane_heights optional, the points' heights above their ground planes when the
  ///   caller has fitted them in the same levelled frame (the obstacle detector's); empty: fitted here.
  /// @return BadInput when `semantic` is not empty and not points x semantic_classes long, or
  ///   `plane_heights` is not empty and not one per point.
  [[nodiscard]] Status compute(std::span<const DatasetPoint> points, const Eigen::Isometry3d& sensor_to_grid,
               const TerrainClassMap* map, std::span<const float> semantic, int semantic_classes,
               TraversabilityFeatures& out, std::span<const float> plane_heights = {});

  const TraversabilityParams& params() const { return params_; }

 private:
  struct CellSums {
    uint32_t n = 0;
    double z_min = 0.0, z_max = 0.0;
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    Eigen::Matrix3d ss = Eigen::Matrix3d::Zero();
  };
  TraversabilityParams params_;
  std::vector<int32_t> cell_of_slot_;   // window slot -> occupied cell, -1 empty (kept between scans)
  std::vector<int32_t> slot_of_point_;  // per point, -1 outside
  std::vector<int32_t> occupied_slots_;
  std::vector<CellSums> cells_;
  std::vector<Eigen::Vector3d> relative_;  // per point: grid-frame position - sensor position
  ConcentricZoneGround ground_;
  std::vector<float> plane_height_;        // per point: ConcentricZoneGround::fit
  Eigen::Vector2d origin_cell_ = Eigen::Vector2d::Zero();  // global index of the window's first cell
};

/// The upward unit normal of a point set's sums (the smallest eigenvalue's eigenvector of the covariance),
/// or a zero vector for fewer than 3 points or a set that is too thin to fix a plane: a standard deviation
/// below `min_spread` [m] across its main direction (the middle eigenvalue), as one ring crossing a cell.
Eigen::Vector3d upwardNormalOfSums(uint32_t n, const Eigen::Vector3d& s, const Eigen::Matrix3d& ss,
                                   double min_spread);

/// The Difference of Normals magnitude |n_small - n_large| / 2 of two upward unit normals, in [0, 1].
double differenceOfNormals(const Eigen::Vector3d& n_small, const Eigen::Vector3d& n_large);

}  // namespace tread
