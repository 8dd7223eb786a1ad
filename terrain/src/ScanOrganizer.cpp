#include "tread/terrain/ScanOrganizer.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "tread/terrain/FastAtan.hpp"

namespace tread {
namespace {

/// A point's column and its distance from the column's centre, in columns (0 .. 0.5).
struct ColumnPlace {
  int column = 0;
  float offset = 0.0f;
};

/// OrganizedScan::columnOf and the offset in one step (azimuth in [-pi, pi], as fastAtan2 gives it).
ColumnPlace columnPlace(float azimuth, float columns_per_radian, int columns) {
  const float pos = (azimuth + std::numbers::pi_v<float>)*columns_per_radian;  // >= 0
  const int c = static_cast<int>(pos);
  // Exactly +pi (straight behind, y = +0) is column 0 of the next turn.
  return {c >= columns ? c - columns : c, std::abs(pos - static_cast<float>(c) - 0.5f)};
}

}  // namespace

ScanOrganizer::ScanOrganizer(const OrganizerParams& params) : params_(params) {
  if (params_.rings < 1 || params_.columns < 1)
    throw std::invalid_argument("ScanOrganizer: rings and columns must be at least 1");
  if (params_.ring_source == RingSource::Elevation && params_.elevations.empty())
    throw std::invalid_argument("ScanOrganizer: ring source elevation needs the ring elevations");
  params_.firing_order.max_rings = params_.rings;
  if (params_.ring_source == RingSource::Elevation)
    elevation_rings_.emplace(params_.elevations, params_.elevation_tolerance);
}

void ScanOrganizer::assignRings(std::span<const DatasetPoint> points, OrganizeCounts& counts) {
  const size_t n = points.size();
  ring_.resize(n);
  switch (params_.ring_source) {
    case RingSource::Field:
      for (size_t i = 0; i < n; ++i) ring_[i] = points[i].ring;
      break;
    case RingSource::FiringOrder:
      counts.turns = FiringOrderRings(params_.firing_order).assign(azimuth_, ring_);
      break;
    case RingSource::Elevation:
      for (size_t i = 0; i < n; ++i) ring_[i] = elevation_rings_->ringOf(points[i].xyz);
      break;
  }
}

void ScanOrganizer::organize(std::span<const DatasetPoint> points, OrganizedScan& out) {
  out.reset(params_.rings, params_.columns);
  const size_t n = points.size();
  out.counts.input = n;
  out.cell_of_point.assign(n, -1);
  azimuth_.resize(n);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (size_t i = 0; i < n; ++i)
    azimuth_[i] = points[i].xyz.allFinite() ? fastAtan2(points[i].xyz.y(), points[i].xyz.x()) : nan;
  assignRings(points, out.counts);
  offset_.assign(out.point.size(), std::numeric_limits<float>::infinity());
  const float columns_per_radian = static_cast<float>(params_.columns) / (2.0f * std::numbers::pi_v<float>);
  for (size_t i = 0; i < n; ++i) {
    if (std::isnan(azimuth_[i])) {
      ++out.counts.invalid;
      continue;
    }
    const int ring = ring_[i];
    if (ring < 0 || ring >= params_.rings) {
      ++out.counts.no_ring;
      continue;
    }
    const ColumnPlace place = columnPlace(azimuth_[i], columns_per_radian, params_.columns);
    const size_t cell = out.cell(place.column, ring);
    out.cell_of_point[i] = static_cast<int32_t>(cell);
    const float off = place.offset;
    if (out.source[cell] >= 0) {
      ++out.counts.collided;
      if (off >= offset_[cell]) continue;
    } else {
      ++out.counts.placed;
    }
    offset_[cell] = off;
    out.source[cell] = static_cast<int32_t>(i);
    out.point[cell] = points[i].xyz;
    out.intensity[cell] = points[i].intensity;
  }
}

}  // namespace tread
