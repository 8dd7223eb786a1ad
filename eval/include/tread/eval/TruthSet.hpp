#pragma once
/// @file TruthSet.hpp
/// Per-beam ground truth in memory, from a simulator `truth/` folder or a labelled real dataset.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace tread {

/// Ground-truth class of one beam, as scored by `tread eval`.
enum class TruthLabel : uint8_t {
  Traversable = 0,  ///< the positive class
  Obstacle = 1,
  Ignored = 2  ///< no return (simulator) or an ignored / unlabelled class (datasets): left out of all figures
};

/// One scan's truth, one entry per beam bin.
struct TruthScan {
  int64_t stamp_ns = 0;
  std::vector<uint8_t> cls;   ///< TruthLabel values
  std::vector<uint8_t> type;  ///< obstacle type id (names in TruthSet::type_names); 0 = none
  std::vector<uint8_t>
      material;  ///< material id of the surface hit (names in TruthSet::material_names); 0 if none
  std::vector<float> height;  ///< obstacle height [m]: the simulator's nominal obstacle height (negative =
                              ///< depth), else the hit height; NaN when unknown
  /// The beam's own hit height above the local support surface [m] (simulator truth `height`): what a
  /// per-beam feature can see, unlike the nominal height of the obstacle beside it. Empty when unknown.
  std::vector<float> own_height;
  /// A labelled point that no beam of this scan carries (datasets: the second point in an azimuth bin, or a
  /// point without a valid return). It is scored as an error (doc/eval.md).
  struct LostPoint {
    uint8_t cls = 0;   ///< TruthLabel::Traversable or TruthLabel::Obstacle
    uint8_t type = 0;  ///< obstacle type id
  };
  std::vector<LostPoint> lost;
  /// Datasets: the index of the frame file this scan line (or record) comes from in TruthSet::frame_files;
  /// -1 for simulator truth.
  int frame = -1;
};

/// Ground truth of a whole log or dataset.
struct TruthSet {
  std::string source;  ///< the folder it was read from (used in messages)
  bool dataset =
      false;  ///< true for a real labelled dataset: predictions may then hold extra, unlabelled scans
  int beam_count = 0;
  /// Datasets scored point by point (meta `layout: points`): each scan is a record of beam_count points.
  bool point_records = false;
  std::vector<TruthScan> scans;
  /// Datasets: the labelled frames' point files, named in messages (TruthScan::frame indexes them).
  std::vector<std::string> frame_files;
  /// Datasets: points with a label on rings that are no scan line (CASIA rings 7-15, which should carry
  /// none): not scored, counted so that eval can say so.
  int64_t labelled_off_the_lines = 0;
  std::map<int64_t, int> by_stamp;
  std::map<int, std::string> type_names;  ///< obstacle type id -> name
  std::map<int, std::string>
      material_names;  ///< material id -> name (simulator truth only; empty for datasets)

  /// @return the index of the scan with this stamp, or -1.
  int find(int64_t stamp_ns) const;
  /// Name of an obstacle type ("type N" when unnamed).
  std::string typeName(int type) const;
  /// How a message names scan k: "truth scan k (stamp S)", for a dataset with its frame file.
  std::string scanName(size_t k) const;
  /// Rebuilds by_stamp from scans. @param repeated if not null, set to the two scans (scanName) that share a
  /// stamp. @return false if a stamp repeats.
  bool index(std::string* repeated = nullptr);
};

}  // namespace tread
