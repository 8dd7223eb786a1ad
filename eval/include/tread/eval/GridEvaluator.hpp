#pragma once
/// @file GridEvaluator.hpp
/// Scores a published obstacle grid against the simulator's objects (doc/eval.md, "Grid evaluation"): which
/// truth obstacles a cell overlapping them marked occupied while the robot could still stop before them, the
/// false-occupied fraction of the swept corridor, and the same figures for the single-scan labels.

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tread/core/Status.hpp"
#include "tread/eval/GridTruth.hpp"
#include "tread/io/Bag.hpp"
#include "tread/io/PredictionsFile.hpp"

namespace tread {

/// Parameters of the grid evaluation.
struct GridEvaluatorParams {
  double occupied_threshold = 0.65;  ///< a cell is occupied at occupancy (value / 100) >= this (nav2's)
  /// An object counts only when the robot's path leads to it: when its front reaches the object, the object
  /// lies at most this far beside the footprint [m]. Farther objects (walls along the hall) are off the path.
  double lateral_reach = 0.5;
  /// s_stop from the robot's max_speed instead of its true speed at each moment.
  bool stop_at_max_speed = false;
  double hit_tolerance = 0.005;  ///< a beam's true hit this close to an object's outline hit it [m]
  double corridor_cell = 0.05;   ///< world cells of the swept corridor [m]
};

/// One published grid (nav_msgs/OccupancyGrid), in the odometry frame.
struct GridFrame {
  int64_t stamp_ns = 0;
  double resolution = 0.05;         ///< [m]
  int width = 0, height = 0;        ///< cells
  Eigen::Vector3d origin{0, 0, 0};  ///< lower-left corner of cell (0, 0): x, y, yaw
  std::vector<int8_t> data;         ///< row-major from the origin, -1 unknown, 0..100
};

/// What became of one object.
struct GridObjectOutcome {
  int id = 0;
  std::string type;
  double height = 0.0;
  bool obstacle = false;
  /// "" (scored), "not an obstacle", "never ahead" (the front was never clear of it), "never reached" (still
  /// ahead when the drive ended) or "beside the path" (farther than lateral_reach when the front reached it).
  std::string not_scored;
  double reach_s = 0.0;  ///< arc length of the path when the front reaches it [m]
  int64_t reach_stamp_ns = 0;
  /// Grid: detected in time, and the along-path distance left beyond s_stop then [m] (NaN if not).
  bool grid_detected = false;
  double grid_spare = std::numeric_limits<double>::quiet_NaN();
  /// Grid: the along-path distance s_reach - s from the front to the object when a cell on it was first
  /// occupied at all [m] (NaN: never), and whether that was only when or after the front reached it.
  double grid_first_distance = std::numeric_limits<double>::quiet_NaN();
  bool grid_first_late = false;
  /// Single scan: a beam labelled obstacle hit it in time; the lowest score of the beams that hit it in time.
  bool scan_detected = false;
  float scan_min_score = std::numeric_limits<float>::infinity();
};

/// Detections of one (type, height) group of scored truth obstacles.
struct GridDetectionRow {
  std::string type;
  double height = 0.0;
  int objects = 0;
  int grid_detected = 0;
  int scan_detected = 0;  ///< single scan, at the labels
  int scan_detected_at_grid_rate =
      0;  ///< single scan, at the score threshold of the grid's false-occupied rate
};

/// The figures of one grid (and its predictions).
struct GridEvaluation {
  std::string name;
  int64_t grids = 0;
  std::vector<GridObjectOutcome> objects;
  std::vector<GridDetectionRow> rows;  ///< by type, then height
  int64_t corridor_cells = 0;          ///< traversable cells of the swept corridor
  int64_t grid_false_occupied = 0;     ///< of those, occupied in some published grid
  /// Their centres in the world frame [m], row by row: where the grid was wrong.
  std::vector<std::array<double, 2>> grid_false_cells;
  bool has_scans = false;
  int64_t scan_false_occupied = 0;  ///< corridor cells hit by a beam labelled obstacle
  double threshold_at_grid_rate = std::numeric_limits<double>::quiet_NaN();  ///< score threshold
  int64_t scan_false_occupied_at_threshold = 0;
  double gridFalseOccupiedFraction() const;
  double scanFalseOccupiedFraction() const;
};

/// Accumulates grids in time order and the per-beam predictions of the same drive, then scores them.
///
/// Frames: objects and true poses are in the world frame, grids in the odometry frame; each grid is carried
/// into the world frame by world_T_odom = true pose * odometry pose^-1 of the scan at or before its stamp.
/// Path: the arc length s of the true base positions; the robot's front is the footprint's largest x. An
/// object is reached at the first pose where the smallest forward coordinate (robot frame) of its outline is
/// at or behind the front, after a pose where it lay ahead. In time: at a pose i before that, with
/// s_reach - s_i >= s_stop(v_i) (RobotModel::stoppingDistanceAt, v_i the true speed or max_speed).
class GridEvaluator {
 public:
  /// @param truth the truth folder's objects, poses and labels; its labels are read by addPredictions, so it
  ///   must outlive the evaluator. @param params the parameters.
  explicit GridEvaluator(const GridTruth& truth, GridEvaluatorParams params = {});

  /// Adds one published grid. @return BadInput for a stamp before the previous grid's or a data size that
  ///   is not width x height.
  [[nodiscard]] Status addGrid(const GridFrame& frame);
  /// Adds every /tread/grid message of a bag (`tread classify --map-out DIR`: DIR/classified).
  /// @return the reader's status, BadInput naming the bag for an undecodable message or no grid at all.
  [[nodiscard]] Status addBag(const std::string& bag_path, const std::string& topic = "/tread/grid");
  /// The same from a bag already open (read from its current position to its end); `bag_path` names it in
  /// messages.
  [[nodiscard]] Status addBag(BagReader& reader, const std::string& bag_path,
                              const std::string& topic = "/tread/grid");
  /// Adds the single-scan predictions of the same drive (truth hit points from labels.tbt).
  /// @return BadInput naming the file for a beam count other than the truth's or a scan the truth lacks.
  [[nodiscard]] Status addPredictions(const Predictions& predictions, const std::string& file);

  /// The figures so far, named `name`.
  GridEvaluation result(const std::string& name) const;
  /// Traversable cells of the swept corridor (for tests).
  int64_t corridorCells() const;

 private:
  struct PathPose {
    int64_t stamp_ns;
    Eigen::Vector3d world, odom;
    double s, v;
  };
  int poseIndexAt(int64_t stamp_ns) const;
  bool inTime(const GridObjectOutcome& o, int pose) const;
  double spare(const GridObjectOutcome& o, int pose) const;
  void buildCorridor();
  int64_t cellIndex(const Eigen::Vector2d& world) const;

  GridEvaluatorParams params_;
  RobotModel robot_;
  std::vector<GridTruthObject> truth_objects_;
  const BeamTable* labels_;
  std::vector<PathPose> path_;
  std::vector<GridObjectOutcome> objects_;
  // Swept corridor: a dense world grid over the path's bounding box.
  Eigen::Vector2d corridor_origin_{0, 0};
  int corridor_w_ = 0, corridor_h_ = 0;
  std::vector<uint8_t> corridor_;  ///< kCorridor | kExcluded | kGridOccupied | kScanOccupied bits
  std::vector<float> cell_min_score_;
  int64_t grids_ = 0;
  int64_t last_grid_stamp_ = std::numeric_limits<int64_t>::min();
  bool has_scans_ = false;
};

/// The text table of one or more evaluations side by side (columns by name).
std::string gridEvaluationText(const std::vector<GridEvaluation>& results, const GridTruth& truth,
                               const GridEvaluatorParams& params);
/// The same as JSON (doc/eval.md, "Grid evaluation").
std::string gridEvaluationJson(const std::vector<GridEvaluation>& results, const GridTruth& truth,
                               const GridEvaluatorParams& params);

}  // namespace tread
