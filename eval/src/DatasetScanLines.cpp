#include "tread/eval/DatasetScanLines.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

#include "tread/io/PointDatasets.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

constexpr int kCasiaRings = 7;     // rings 0-6 carry labels (data README)
constexpr int kCasiaBinSplit = 2;  // azimuth bins per preset step
constexpr int32_t kCasiaUnlabelled = -1;
constexpr int kKittiRings = 64;
// A KITTI ring is one turn (at most ~2,083 points, far fewer where nothing returns: open sky, no target
// behind the car). Within a turn the azimuth steps back by at most 0.12 rad (measured on the shared scans);
// from one ring to the next it drops by nearly a full turn. Right after a turn starts at azimuth 0, a point
// jittering back below 0 looks like such a drop: the first kKittiMinRingPoints of a turn never end it.
constexpr size_t kKittiMinRingPoints = 100;
constexpr float kKittiRingEndDrop = 1.0f;  // [rad]

/// The files of `dir` ending in `ext`, sorted. An entry of that name that is not a regular file (a folder
/// named 000001.bin) is BadInput naming it: skipping it would drop a frame, or its labels, unseen.
Expected<std::vector<std::string>> filesWithExtension(const fs::path& dir, const std::string& ext) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() != ext) continue;
    if (!e.is_regular_file()) return Status::badInput(e.path().string() + ": not a regular file");
    out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// Every label file of `root`/labels must belong to a frame: its labelled points would otherwise go unscored.
Status checkLabelsHaveFrames(const fs::path& root, const std::vector<DatasetFrameFile>& frames) {
  auto labels = filesWithExtension(root / "labels", ".label");
  if (!labels) return labels.status();
  std::vector<std::string> used;
  for (const DatasetFrameFile& f : frames)
    if (!f.label.empty()) used.push_back(fs::path(f.label).lexically_normal().string());
  std::sort(used.begin(), used.end());
  for (const std::string& l : *labels)
    if (!std::binary_search(used.begin(), used.end(), fs::path(l).lexically_normal().string()))
      return Status::badInput(l +
                              ": a label file without its frame (same name, .bin), so its points cannot "
                              "be scored");
  return Status::ok();
}

// KITTI files carry no ring: the HDL-64E writes ring after ring, each a counter-clockwise turn from azimuth
// 0. With the azimuth counted in [0, 2 pi) from there, a ring ends where it drops by more than
// kKittiRingEndDrop: only the step from the end of one turn to the start of the next does. (Requiring the
// turn to have passed the back of the car and to hold 1,200 points merged rings that return only ahead.)
void assignKittiRings(std::vector<DatasetPoint>& pts) {
  constexpr float kTurn = 2.0f * static_cast<float>(M_PI);
  int ring = 0;
  size_t start = 0;
  float prev = 0.0f;
  for (size_t i = 0; i < pts.size(); ++i) {
    float az = std::atan2(pts[i].xyz.y(), pts[i].xyz.x());
    if (az < 0.0f) az += kTurn;
    if (i > 0 && prev - az > kKittiRingEndDrop && i - start >= kKittiMinRingPoints) {
      ring = std::min(ring + 1, kKittiRings - 1);
      start = i;
    }
    pts[i].ring = ring;
    prev = az;
  }
}

/// KITTI's times.txt: one time in seconds per line, line i for scan i. @return BadInput naming the line that
/// is not one finite number (a time is never skipped: the lines after it would shift onto other scans).
Expected<std::vector<double>> readKittiTimes(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return Status::badInput(file.string() + ": cannot be read");
  std::vector<double> times;
  std::string line;
  size_t blank = 0;  // the first blank line: allowed at the end only
  const auto notATime = [&](size_t n, const std::string& text) {
    return Status::badInput(file.string() + ": line " + std::to_string(n) + " '" + text.substr(0, 40) +
                            "' is not a time in seconds");
  };
  for (size_t n = 1; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) {
      if (blank == 0) blank = n;
      continue;
    }
    if (blank != 0) return notATime(blank, "");
    std::istringstream fields(line);
    double t = 0.0;
    std::string rest;
    if (!(fields >> t) || (fields >> rest) || !std::isfinite(t)) return notATime(n, line);
    // Scan i is line i + 1: a time before the line above it reorders the scans (a damaged or spliced file).
    if (!times.empty() && t < times.back())
      return Status::badInput(file.string() + ": line " + std::to_string(n) + " (" + std::to_string(t) +
                              " s) goes back from the line before (" + std::to_string(times.back()) + " s)");
    times.push_back(t);
  }
  return times;
}

bool isDigits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

/// A frame name that is a number: digits only (a copy named "000003 (copy)" is no frame name), at most
/// `max`. std::nullopt otherwise.
std::optional<int64_t> nameNumber(const std::string& stem, int64_t max) {
  if (stem.size() > 18 || !isDigits(stem)) return std::nullopt;
  const int64_t v = std::stoll(stem);  // 18 digits fit an int64_t
  if (v > max) return std::nullopt;
  return v;
}

/// Two frame files with one stamp would be one scan twice: a copy, "7.bin" beside "007.bin", or (KITTI)
/// two equal lines of times.txt.
Status checkStampsDiffer(const std::vector<DatasetFrameFile>& sorted) {
  for (size_t k = 1; k < sorted.size(); ++k)
    if (sorted[k].stamp_ns == sorted[k - 1].stamp_ns)
      return Status::badInput(sorted[k].bin + ": has the same stamp as " + sorted[k - 1].bin + " (" +
                              std::to_string(sorted[k].stamp_ns) +
                              " ns): one scan twice, or two frames the stamps cannot tell apart");
  return Status::ok();
}

}  // namespace

Expected<SensorModel> DatasetScanLines::gridOf(const std::string& kind) {
  if (kind == "casia") {
    auto preset = findSensorPreset("vlp16_ring");
    if (!preset) return preset.status();
    // Half the preset's 0.2 deg step: the firing azimuths of a turn jitter around that step, and on the
    // 0.2 deg table 50 labelled points of the shared frames met a nearer point in their bin and were lost;
    // on 0.1 deg bins each return keeps a bin of its own (doc/features.md measures the kerbs on this grid).
    preset->angle_increment /= kCasiaBinSplit;
    preset->beam_count *= kCasiaBinSplit;
    return SensorModel::fromPreset(*preset, "casia", 0);
  }
  if (kind == "semantickitti") {
    auto preset = findSensorPreset("hdl64e_ring");
    if (!preset) return preset.status();
    return SensorModel::fromPreset(*preset, "kitti", 0);
  }
  return Status::badInput("unknown dataset kind '" + kind + "' (known: casia, semantickitti)");
}

Expected<DatasetScanLines> DatasetScanLines::open(const std::string& dir, const std::string& kind) {
  DatasetScanLines d;
  d.dir_ = dir;
  d.kind_ = kind;
  const fs::path root(dir);
  auto grid = gridOf(kind);
  if (!grid) return Status::badInput(dir + ": " + grid.status().message());
  d.grid_ = std::move(*grid);
  if (kind == "casia") {
    d.ring_count_ = kCasiaRings;
    auto bins = filesWithExtension(root / "frames", ".bin");
    if (!bins) return bins.status();
    for (const auto& bin : *bins) {
      DatasetFrameFile f;
      const std::string stem = fs::path(bin).stem().string();
      // Microseconds: the stamp in nanoseconds must fit an int64_t (a 19-digit name is nanoseconds already).
      const auto us = nameNumber(stem, std::numeric_limits<int64_t>::max() / 1000);
      if (!us)
        return Status::badInput(bin + ": CASIA frame names are <timestamp_us>.bin, digits only" +
                                (isDigits(stem) && stem.size() > 16
                                     ? std::string(" (this one has ") + std::to_string(stem.size()) +
                                           " digits: not microseconds?)"
                                     : std::string()));
      f.stamp_ns = *us * 1000;
      f.bin = bin;
      const fs::path label = root / "labels" / (stem + ".label");
      if (fs::exists(label)) f.label = label.string();
      d.frames_.push_back(f);
    }
  } else if (kind == "semantickitti") {
    d.ring_count_ = kKittiRings;
    const fs::path times_file = root / "times.txt";
    std::error_code tec;
    d.nominal_times_ = !fs::exists(times_file, tec);
    if (tec) return Status::badInput(times_file.string() + ": cannot be examined (" + tec.message() + ")");
    std::vector<double> times;
    if (!d.nominal_times_) {
      auto read = readKittiTimes(times_file);
      if (!read) return read.status();
      times = std::move(*read);
    }
    const auto bins = filesWithExtension(root / "velodyne", ".bin");
    if (!bins) return bins.status();
    for (const auto& bin : *bins) {
      DatasetFrameFile f;
      const std::string stem = fs::path(bin).stem().string();
      const auto number = nameNumber(stem, std::numeric_limits<int32_t>::max());
      if (!number) return Status::badInput(bin + ": KITTI scan names are NNNNNN.bin, digits only");
      const auto index = static_cast<size_t>(*number);
      // Without times.txt, KITTI's nominal 10 Hz. With it, every scan needs its line: a short file would
      // otherwise give the later scans nominal stamps out of step with the rest (and reorder them).
      if (!d.nominal_times_ && index >= times.size())
        return Status::badInput(times_file.string() + ": " + std::to_string(times.size()) +
                                " lines, but scan " + bin + " needs line " + std::to_string(index + 1));
      const double t = d.nominal_times_ ? 0.1 * static_cast<double>(index) : times[index];
      f.stamp_ns = static_cast<int64_t>(std::llround(t * 1e9));
      f.bin = bin;
      const fs::path label = root / "labels" / (stem + ".label");
      if (fs::exists(label)) f.label = label.string();
      d.frames_.push_back(f);
    }
  }
  if (d.frames_.empty()) return Status::badInput(dir + ": no " + kind + " frames found");
  // By stamp, not by file name: names of different lengths ("7.bin", "14.bin") sort otherwise as text.
  std::stable_sort(
      d.frames_.begin(), d.frames_.end(),
      [](const DatasetFrameFile& a, const DatasetFrameFile& b) { return a.stamp_ns < b.stamp_ns; });
  if (Status s = checkStampsDiffer(d.frames_); !s) return s;
  if (Status s = checkLabelsHaveFrames(root, d.frames_); !s) return s;
  return d;
}

Expected<std::vector<DatasetScanLine>> DatasetScanLines::read(size_t k, bool with_labels,
                                                              DatasetFrameFaults* faults) const {
  const DatasetFrameFile& f = frames_.at(k);
  auto frame = kind_ == "casia" ? readCasiaFrame(f.bin) : readKittiScan(f.bin);
  if (!frame) return frame.status();
  if (with_labels && !f.label.empty()) {
    Status s = kind_ == "casia" ? readCasiaLabels(f.label, *frame) : readSemanticKittiLabels(f.label, *frame);
    if (!s.isOk()) return s;
  }
  if (kind_ == "semantickitti") assignKittiRings(frame->points);
  DatasetFrameFaults counted;
  counted.points_without_ring = frame->points_without_ring;
  const int n = grid_.beamCount();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<DatasetScanLine> lines(static_cast<size_t>(ring_count_));
  std::vector<std::vector<float>> best(static_cast<size_t>(ring_count_),
                                       std::vector<float>(static_cast<size_t>(n), 1e9f));
  for (int r = 0; r < ring_count_; ++r) {
    auto& l = lines[static_cast<size_t>(r)];
    l.stamp_ns = f.stamp_ns + r;
    l.ring = r;
    l.point.assign(static_cast<size_t>(n), Eigen::Vector3f(nan, nan, nan));
    l.valid.assign(static_cast<size_t>(n), 0);
    l.label.assign(static_cast<size_t>(n), DatasetScanLine::kNoLabel);
  }
  const bool labelled = !frame->labels.empty();
  const auto lose = [](DatasetScanLine& l, int32_t label) {
    if (label != DatasetScanLine::kNoLabel) l.lost_label.push_back(label);
  };
  for (size_t i = 0; i < frame->points.size(); ++i) {
    const DatasetPoint& p = frame->points[i];
    const int32_t label = labelled ? frame->labels[i] : DatasetScanLine::kNoLabel;
    // A faulty ring field: the point's line is unknown, but a labelled point is still scored, as an error.
    if (p.ring < 0) {
      lose(lines.front(), label);
      continue;
    }
    if (p.ring >= ring_count_) {  // not one of the scan lines
      counted.labelled_off_the_lines += label != DatasetScanLine::kNoLabel && label != kCasiaUnlabelled;
      continue;
    }
    auto& l = lines[static_cast<size_t>(p.ring)];
    const double range = p.xyz.cast<double>().norm();
    const bool returned = p.xyz.allFinite() && range >= grid_.rangeMin() && range <= grid_.rangeMax();
    const double az = returned ? std::atan2(p.xyz.y(), p.xyz.x()) : 0.0;
    const int bin = returned ? grid_.binOf(az) : -1;
    counted.points_without_return += !returned;
    if (bin < 0) {
      lose(l, label);
      continue;
    }
    // Two points in one bin: keep the one nearer the bin centre, as ScanBinner does for raw scans.
    const auto k = static_cast<size_t>(bin);
    const auto off = static_cast<float>(std::abs(std::remainder(az - grid_.angles()[k], 2 * M_PI)));
    auto& b = best[static_cast<size_t>(p.ring)][k];
    if (off >= b) {
      lose(l, label);
      continue;
    }
    if (l.valid[k]) lose(l, l.label[k]);
    b = off;
    l.point[k] = p.xyz;
    l.valid[k] = 1;
    l.label[k] = label;
  }
  if (faults) *faults = counted;
  return lines;
}

}  // namespace tread
