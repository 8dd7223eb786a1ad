#include "tread/runtime/DatasetReplay.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "tread/core/NumberText.hpp"

namespace tread {

namespace {

std::string tableText(const SensorModel& s) {
  return std::to_string(s.beamCount()) + " bins of " + messageText(s.angleIncrement() * 180.0 / M_PI) +
         " deg from " + messageText(s.angleMin() * 180.0 / M_PI) + " deg";
}

}  // namespace

Status checkDescribesDatasetGrid(const SensorModel& sensor, const SensorModel& grid,
                                 const std::string& kind) {
  // The bins of a boundary, a samples file and the truth must be one table; the folder's is fixed.
  if (sensor.table().sameAs(grid.table())) return Status::ok();
  // Nine digits of degrees show any difference beyond sameAs's tolerances (1e-9 rad is 6e-8 deg).
  return Status::badInput("a " + kind + " folder is binned onto " + tableText(grid) + ", but sensor '" +
                          sensor.id() + "' describes " + tableText(sensor) +
                          ": give a description with the folder's table (angle_min, angle_increment, "
                          "beam_count; doc/eval.md)");
}

Expected<std::unique_ptr<DatasetReplay>> DatasetReplay::open(const std::string& dir, const std::string& kind,
                                                             const SensorModel& sensor,
                                                             const ScanPipelineConfig& config) {
  auto ds = DatasetScanLines::open(dir, kind);
  if (!ds) return ds.status();
  if (Status s = checkDescribesDatasetGrid(sensor, ds->grid(), kind); !s) return s.withContext(dir);
  auto replay = std::unique_ptr<DatasetReplay>(new DatasetReplay(std::move(*ds)));
  SensorModel grid = replay->dataset_.grid();
  grid.setMount(sensor.mount());
  for (int r = 0; r < replay->dataset_.ringCount(); ++r)
    replay->pipelines_.push_back(std::make_unique<ScanPipeline>(grid, config));
  return replay;
}

Status DatasetReplay::run(const LineCallback& on_line, bool with_labels) {
  ScanResult result;
  const auto total = static_cast<int64_t>(dataset_.frames().size());
  frames_without_points_ = 0;
  faults_ = {};
  frames_with_faulty_rings_ = 0;
  for (size_t k = 0; k < dataset_.frames().size(); ++k) {
    DatasetFrameFaults faults;
    auto lines = dataset_.read(k, with_labels, &faults);
    if (!lines) return lines.status();
    faults_.points_without_ring += faults.points_without_ring;
    faults_.points_without_return += faults.points_without_return;
    faults_.labelled_off_the_lines += faults.labelled_off_the_lines;
    frames_with_faulty_rings_ += faults.points_without_ring > 0;
    frames_without_points_ += std::none_of(lines->begin(), lines->end(), [](const DatasetScanLine& l) {
      return std::find(l.valid.begin(), l.valid.end(), uint8_t{1}) != l.valid.end();
    });
    for (const DatasetScanLine& line : *lines) {
      if (line.ring < 0 || line.ring >= static_cast<int>(pipelines_.size())) continue;
      ScanPipeline& p = *pipelines_[static_cast<size_t>(line.ring)];
      if (Status s = p.onSensorPoints(line.stamp_ns, line.point, line.valid, result); !s)
        return s.withContext(dataset_.frames()[k].bin);
      if (result.skipped) continue;
      if (Status s = on_line(result, line); !s) return s;
    }
    if (progress_cb_) progress_cb_(static_cast<int64_t>(k + 1), total);
  }
  return Status::ok();
}

}  // namespace tread
