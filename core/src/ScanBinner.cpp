#include "tread/core/ScanBinner.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

namespace tread {

bool ScanBinner::rangeValid(float r, float scan_min, float scan_max, double sensor_min, double sensor_max,
                            BeamFault& fault) {
  if (std::isnan(r)) {
    fault = BeamFault::NotANumber;
  } else if (std::isinf(r)) {
    fault = BeamFault::Infinite;
  } else if (r < 0.0f) {
    fault = BeamFault::Negative;
  } else if (r < scan_min || r < sensor_min) {
    fault = BeamFault::BelowMin;
  } else if ((scan_max > 0.0f && r > scan_max) || r > sensor_max) {
    fault = BeamFault::AboveMax;
  } else {
    fault = BeamFault::None;
  }
  return fault == BeamFault::None;
}

ScanBinner::ScanBinner(SensorModel sensor) : sensor_(std::move(sensor)) {
  angle_masked_.assign(static_cast<size_t>(sensor_.beamCount()), 0);
  for (int i = 0; i < sensor_.beamCount(); ++i)
    angle_masked_[static_cast<size_t>(i)] =
        sensor_.selfMask().masksAngle(sensor_.angles()[static_cast<size_t>(i)]);
}

Status ScanBinner::bin(const LaserScan& scan, BinnedScan& out) const {
  const int n_bins = sensor_.beamCount();
  out.reset(n_bins);
  out.stamp_ns = scan.stamp_ns;
  out.raw_beam_count = static_cast<int>(scan.ranges.size());
  if (scan.ranges.empty()) return Status::ok();  // an empty scan is valid data with no beams

  const double inc = scan.angle_increment;
  const double step = std::abs(sensor_.angleIncrement());
  if (!std::isfinite(scan.angle_min))
    return Status::badInput("angle_min " + std::to_string(scan.angle_min) + " is not a finite angle");
  if (!std::isfinite(inc) || inc == 0.0 || std::abs(inc) < step / 4.0 || std::abs(inc) > step * 4.0) {
    return Status::badInput("angle_increment " + std::to_string(inc) + " fits no bin grid of step " +
                            std::to_string(step) + " rad");
  }
  best_offset_.assign(static_cast<size_t>(n_bins), std::numeric_limits<float>::infinity());
  const bool has_int = scan.intensities.size() == scan.ranges.size();
  for (size_t k = 0; k < scan.ranges.size(); ++k) {
    const double a = scan.angle_min + static_cast<double>(k) * inc;
    const int b = sensor_.binOf(a);
    if (b < 0) {
      ++out.faults.unbinned;
      continue;
    }
    // Distance to the bin centre in steps, to keep the nearest beam when several share a bin.
    const double d = std::remainder(a - sensor_.angles()[static_cast<size_t>(b)], 2.0 * std::numbers::pi);
    const float off = static_cast<float>(std::abs(d) / step);
    const auto bi = static_cast<size_t>(b);
    if (off >= best_offset_[bi]) {
      ++out.faults.unbinned;
      ++out.faults.unbinned_shared;
      continue;
    }
    if (std::isfinite(best_offset_[bi])) {  // the beam it displaces
      ++out.faults.unbinned;
      ++out.faults.unbinned_shared;
    }
    best_offset_[bi] = off;
    const float r = scan.ranges[k];
    BeamFault f;
    rangeValid(r, scan.range_min, scan.range_max, sensor_.rangeMin(), sensor_.rangeMax(), f);
    out.fault[bi] = f;
    out.range[bi] = f == BeamFault::None ? r : std::numeric_limits<float>::quiet_NaN();
    out.intensity[bi] = has_int ? scan.intensities[k] : std::numeric_limits<float>::quiet_NaN();
    out.time_offset[bi] = static_cast<float>(k) * scan.time_increment;
    out.angle_offset[bi] = f == BeamFault::None ? static_cast<float>(d) : 0.0f;
  }
  for (size_t bi = 0; bi < angle_masked_.size(); ++bi) {
    if (!angle_masked_[bi] || out.fault[bi] != BeamFault::None) continue;
    out.fault[bi] = BeamFault::SelfMask;
    out.range[bi] = std::numeric_limits<float>::quiet_NaN();
    out.angle_offset[bi] = 0.0f;
    ++out.faults.self_mask;
  }
  for (auto f : out.fault) {
    switch (f) {
      case BeamFault::NotANumber:
        ++out.faults.nan;
        break;
      case BeamFault::Infinite:
        ++out.faults.inf;
        break;
      case BeamFault::Negative:
        ++out.faults.negative;
        break;
      case BeamFault::BelowMin:
        ++out.faults.below_min;
        break;
      case BeamFault::AboveMax:
        ++out.faults.above_max;
        break;
      default:
        break;
    }
  }
  return Status::ok();
}

}  // namespace tread
