#pragma once
/// @file ObstacleGrid.hpp
/// The planner's obstacle grid (doc/runtime.md, "Obstacle grid"): log-odds occupancy evidence from the
/// classified beams, in a rolling window around the robot (with decay) and, optionally, in a global map of
/// the whole drive (no decay). Only the cell a beam hits gets evidence: nothing is cleared along the beam,
/// because a tilted beam passes over low obstacles before it reaches the floor.

#include <cstdint>
#include <memory>
#include <span>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "tread/core/OccupancyRaster.hpp"
#include "tread/core/RollingGrid.hpp"
#include "tread/core/Status.hpp"
#include "tread/runtime/BeamClassifier.hpp"

namespace tread {

/// Parameters (runtime/config/runtime.yaml documents the defaults and their reasons).
struct ObstacleGridParams {
  double resolution = 0.05;  ///< cell side [m]
  int size = 400;            ///< rolling window side [cells] (20 m at 0.05 m)
  /// Inverse sensor model: a beam of normalised margin m steps its cell's log-odds by
  ///   -m / margin_saturation * free_log_odds   for m >= 0 (traversable side), at most free_log_odds,
  ///   -m / margin_saturation * obstacle_log_odds for m < 0 (obstacle side), at most obstacle_log_odds,
  /// so a beam on the boundary says nothing and one at |m| >= margin_saturation says all it can.
  double obstacle_log_odds = 0.85;  ///< one sure obstacle beam: p 0.5 -> 0.70 (occupied_thresh 0.65)
  double free_log_odds = 0.4;       ///< one sure floor beam: p 0.5 -> 0.40
  double margin_saturation = 0.5;
  /// A beam that is at least risky for its material (uncertain, unknown, borrowed) steps by this fraction.
  double risky_material_weight = 0.5;
  double drop_log_odds = 0.85;  ///< a negative obstacle (missing or over-long return where floor is expected)
  /// A cell the 3D lidar's terrain-adaptive detector marks obstacle (step height and incline over its terrain
  /// class's limits), once per cloud: like one sure obstacle beam, one cloud makes it occupied (p 0.70).
  double cloud_obstacle_log_odds = 0.85;
  double min_log_odds = -2.0, max_log_odds = 3.5;  ///< clamp: how much evidence it takes to change a cell
  double decay_time = 30.0;  ///< [s] time constant of the rolling window's decay to the prior; 0: none
  /// Below this decayed weight of looks a cell is unknown again.
  double min_looks = 0.05;
  /// A seen cell is an obstacle at p >= occupied_thresh (nav2's default); safe at p < 0.5 unless half its
  /// looks or more were risky; risky otherwise (ambiguous evidence, or mostly risky looks).
  double occupied_thresh = 0.65;
  int risky_value = 50;    ///< published value of a risky cell (1 .. 99)
  bool global_map = true;  ///< keep the whole drive's map as well
  /// Height test (doc/runtime.md, "Height evidence"): every beam with a ground residual h of standard
  /// deviation sigma adds h / sigma^2 and 1 / sigma^2 to its cell, and a cell whose weighted mean height lies
  /// more than height_z of its standard deviations above max_step_up (or below -max_step_down) is an obstacle
  /// whatever its log-odds. height_z 3.09: one-sided 0.1 % for a cell exactly at the limit, since a cell is
  /// tested again at every scan that sees it (about ten), which keeps its chance of ever passing near 1 %.
  bool height_test = true;
  double height_z = 3.09;
  /// [s] time constant of each floor material's learned read offset, which the height test's floor line
  /// leaves out (MaterialFloorOffsets, doc/runtime.md "Floor offsets"); 0: none.
  double floor_offset_time_constant = 5.0;
  /// [rad] the attitude error the scan's floor line leaves (vibration within a sweep, the IMU's noise): a
  /// beam's height above the line errs by it times the beam's horizontal reach, which the range noise
  /// sigma |d_z| leaves out; 0.0015 is what the flat-floor height noise says on the simulated scenes
  /// (doc/svdd.md, "Height noise on the flat floor": 0.9-1.8 mrad beyond the range noise in the bins
  /// that reach 1.9 m and farther).
  double height_attitude_sigma = 0.0015;
  /// The robot's step limits [m] (RobotModel's max_step_up / max_step_down, set by the setup); 0: no test.
  double max_step_up = 0.0, max_step_down = 0.0;
};

/// @return BadInput naming the first parameter out of range.
[[nodiscard]] Status validateObstacleGridParams(const ObstacleGridParams& params);

/// EvidenceCell::evidence bits.
inline constexpr uint8_t kEvidenceBeams = 1;    ///< classified beams said obstacle
inline constexpr uint8_t kEvidenceDrop = 2;     ///< a drop (negative obstacle)
inline constexpr uint8_t kEvidenceHeights = 4;  ///< the heights passed the height test
inline constexpr uint8_t kEvidenceCloud = 8;    ///< the 3D lidar's obstacle detector said obstacle

/// What a cell has seen. Decayed weights: `looks` of every beam, `risky` of the risky ones, and the height
/// test's information sums.
struct EvidenceCell {
  float log_odds = 0.0f;  ///< occupancy, prior 0 (p = 0.5)
  float looks = 0.0f;
  float risky = 0.0f;
  float height_information = 0.0f;   ///< sum of 1 / sigma^2 over the heights added [1/m^2]
  float height_weighted_sum = 0.0f;  ///< sum of h / sigma^2 [1/m]
  uint8_t evidence = 0;              ///< kEvidence* bits: what made the cell an obstacle
  int64_t stamp_ns = 0;              ///< of the last update (decay reference)
};

/// Whether the parameters ask for the height test: on, with at least one step limit set.
bool heightTestOn(const ObstacleGridParams& params);

/// The height test of ObstacleGridParams on a cell's sums: whether its information-weighted mean height
/// h = sum(h / sigma^2) / sum(1 / sigma^2), of standard deviation 1 / sqrt(sum(1 / sigma^2)), exceeds a step
/// limit by more than height_z standard deviations.
bool exceedsStepLimit(const EvidenceCell& cell, const ObstacleGridParams& params);

/// The standard deviation of a beam's height above its scan's floor line (doc/runtime.md, "Height evidence"):
/// sqrt((range_sigma |d_z|)^2 + (attitude_sigma reach)^2), the range noise along the beam's vertical
/// direction and the attitude error times its horizontal reach from the sensor.
double heightSigma(double range_sigma, double vertical_component, double reach, double attitude_sigma);

/// The log-odds step of one classified beam (the inverse sensor model of ObstacleGridParams), 0 for an
/// unknown beam or a NaN margin.
double beamLogOdds(uint8_t label, float margin, bool at_least_risky, const ObstacleGridParams& params);

/// The published value of a cell: unknown, safe, risky or obstacle (OccupancyRaster's values).
int8_t cellValue(const EvidenceCell& cell, const ObstacleGridParams& params);

/// The rolling log-odds grid and the global map of the drive (file comment).
class ObstacleGrid {
 public:
  /// @throw std::invalid_argument when validateObstacleGridParams fails.
  explicit ObstacleGrid(ObstacleGridParams params = {});

  /// Adds one scan. @param stamp_ns scan time. @param robot_xy the robot's position in the odometry frame
  /// (centres the rolling window). @param hits odometry-frame hit point per beam (NaN: none).
  /// @param decisions the classifier's output for the same beams (levels assigned).
  void addScan(int64_t stamp_ns, const Eigen::Vector2d& robot_xy, std::span<const Eigen::Vector3f> hits,
               const BeamDecisions& decisions);
  /// Adds a negative obstacle (a drop) at an odometry-frame point.
  void addDrop(int64_t stamp_ns, double x, double y);
  /// The obstacle points of one 3D cloud (odometry frame): each cell they fall in gets
  /// cloud_obstacle_log_odds once, however many points it holds. Points outside the window say nothing.
  void addCloudObstacles(int64_t stamp_ns, std::span<const Eigen::Vector2d> points);
  /// The risky points of one 3D cloud (odometry frame; the safe / risky / obstacle forest's): each cell they
  /// fall in gets one risky look with no occupancy step, once per cloud. A cell is risky while at least half
  /// its looks are risky and its occupancy stays below occupied_thresh (cellValue).
  void addCloudRisky(int64_t stamp_ns, std::span<const Eigen::Vector2d> points);
  /// Adds the heights of one scan to the height test. @param heights per beam: height above the local ground
  /// [m] (NaN: none); @param sigmas its standard deviation [m]. The window must have been moved by addScan()
  /// for the same scan. No effect when the test is off (hasHeightTest()).
  void addHeights(int64_t stamp_ns, std::span<const Eigen::Vector3f> hits, std::span<const float> heights,
                  std::span<const float> sigmas);
  /// The height test is on and the robot's step limits are set.
  bool hasHeightTest() const;
  /// Forgets the rolling window's evidence (the global map keeps it): time started over (a looped log, a
  /// restarted driver; ScanPipeline's jump_back_restart), so the window's decay has no reference.
  void clearWindow() { window_.clear(); }
  /// Cells of the rolling window that turned into obstacles since construction (counted as evidence arrives):
  /// a change of this tells a publisher that a new obstacle appeared.
  int64_t obstacleOnsets() const { return obstacle_onsets_; }

  /// The rolling window at time now_ns (decay applied to the picture, not to the cells).
  OccupancyRaster window(int64_t now_ns) const;
  /// The whole drive's map (empty raster when global_map is off or nothing was seen).
  OccupancyRaster globalMap() const;
  /// Width x height of globalMap()'s raster [cells], without making it: the bounding box of the cells seen.
  int64_t globalMapCells() const;
  /// The value of the cell under a point in the rolling window (unknown outside it).
  int8_t valueAt(double x, double y, int64_t now_ns) const;
  /// Occupancy probability of the cell under a point in the rolling window (0.5 outside it or unseen).
  double occupancyAt(double x, double y, int64_t now_ns) const;
  /// Occupancy probability of a global-map cell (0.5 when unseen or global_map is off).
  double globalOccupancyAt(double x, double y) const;

  const ObstacleGridParams& params() const { return params_; }
  /// Beams that added evidence, beams outside the window (no evidence), drops added.
  int64_t beamsAdded() const { return beams_added_; }
  int64_t beamsOutside() const { return beams_outside_; }
  int64_t dropsAdded() const { return drops_added_; }
  int64_t heightsAdded() const { return heights_added_; }

 private:
  static constexpr int kTile = 64;  ///< global map tile side [cells]
  using Tile = std::vector<EvidenceCell>;

  void addEvidence(int64_t stamp_ns, const Eigen::Vector2i& g, double step, bool risky, uint8_t kind);
  /// The window cells of a cloud's points, each once (into cloud_cells_).
  void collectCloudCells(std::span<const Eigen::Vector2d> points);
  /// Applies one update to the window cell and the global cell, and counts an obstacle onset.
  template <typename Update>
  void updateCell(int64_t stamp_ns, const Eigen::Vector2i& g, const Update& update);
  EvidenceCell decayed(const EvidenceCell& cell, int64_t now_ns) const;
  /// cellValue(cell) == obstacle, without the exp(): the occupancy threshold as log-odds.
  bool isObstacle(const EvidenceCell& cell) const;
  EvidenceCell* globalCell(const Eigen::Vector2i& g, bool create);
  const EvidenceCell* globalCell(const Eigen::Vector2i& g) const;
  static int64_t tileKey(int tx, int ty) { return (static_cast<int64_t>(tx) << 32) ^ (ty & 0xffffffffLL); }

  ObstacleGridParams params_;
  RollingGrid<EvidenceCell> window_;
  std::unordered_map<int64_t, std::unique_ptr<Tile>> tiles_;
  Eigen::Vector2i global_min_{0, 0}, global_max_{-1, -1};  ///< bounds of the cells seen (empty: max < min)
  int64_t beams_added_ = 0, beams_outside_ = 0, drops_added_ = 0, heights_added_ = 0;
  std::vector<Eigen::Vector2i> cloud_cells_;  ///< addCloudObstacles' scratch
  int64_t obstacle_onsets_ = 0;
  double occupied_log_odds_ = 0.0;  ///< log(occupied_thresh / (1 - occupied_thresh))
};

}  // namespace tread
