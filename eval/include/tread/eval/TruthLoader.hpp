#pragma once
/// @file TruthLoader.hpp
/// Reads ground truth for `tread eval`: a simulator truth folder or a labelled real dataset via a label map.

#include <map>
#include <string>

#include "tread/core/Status.hpp"
#include "tread/eval/LabelMap.hpp"
#include "tread/eval/TruthSet.hpp"

namespace tread {

/// Reads a simulator truth folder (`BAG/truth/` or the bag folder holding it): `labels.tbt` (kind "truth",
/// columns class, obstacle_type, height) and, when present, `classes.yaml` naming the obstacle types and
/// materials (read strictly, doc/eval.md).
/// @param dir the truth folder or its bag folder.
/// @return BadInput naming the file when the table is not a truth table or lacks a column; BadInput naming
///   the file, line and key for an unknown key, a wrong type or shape or an id outside [0, 255] in
///   classes.yaml.
Expected<TruthSet> loadSimTruth(const std::string& dir);

/// Reads the labelled frames of a real dataset (the label map's `dataset` says which reader), one scan per
/// ring as DatasetScanLines bins them; bins without a point are Ignored.
/// @param dir the dataset folder. @param map the label map.
/// @return BadInput naming the label map and the label file for a class the map does not list.
Expected<TruthSet> loadDatasetTruth(const std::string& dir, const LabelMap& map);

/// Per-point predictions of a 3D dataset (`tread terrain3d classify`, doc/terrain3d.md): a predictions beam
/// table whose meta has `layout: points`; frame f's points i go to record stamp f_stamp + i /
/// kPointsPerRecord, beam i % kPointsPerRecord, the rest of its last record padded with unknown predictions.
/// Meta `frames` lists `stamp:points` of every frame, comma-separated.
inline constexpr int kPointsPerRecord = 65536;
/// True if a predictions file's meta says it holds per-point predictions.
bool isPointLayout(const std::map<std::string, std::string>& meta);

/// Reads the labelled frames of a dataset point by point, in the per-point layout above (bins beyond a
/// frame's points are Ignored).
/// @param frame_points the `frames` meta of the predictions (checked against each labelled frame's size).
/// @return BadInput naming the label map and the label file for a class the map does not list; BadInput
///   naming the folder and the frame when the predictions hold another point count for a labelled frame, or
///   when the label map's dataset is not semantickitti.
Expected<TruthSet> loadDatasetPointTruth(const std::string& dir, const LabelMap& map,
                                         const std::string& frame_points);

/// True if `dir` looks like a simulator truth folder (or a bag folder holding one).
bool isSimTruthFolder(const std::string& dir);

}  // namespace tread
