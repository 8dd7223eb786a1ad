#include "tread/terrain/ConcentricZoneGround.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "tread/terrain/FastAtan.hpp"

namespace tread {
namespace {

constexpr float kNoPlane = std::numeric_limits<float>::quiet_NaN();
constexpr float kTilted = std::numeric_limits<float>::infinity();

void check(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("ConcentricZoneGround: ") + what);
}

}  // namespace

bool PointMoments::plane(Eigen::Vector3f& normal, float& offset) const {
  if (n < 3) return false;
  const double count = static_cast<double>(n);
  const Eigen::Vector3d mean = sum / count;
  const Eigen::Matrix3d cov = outer / count - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);  // eigenvalues in increasing order
  if (!(eig.eigenvalues()(1) >= kMinPlaneSpread * kMinPlaneSpread)) return false;
  Eigen::Vector3d nrm = eig.eigenvectors().col(0);
  if (nrm.z() < 0.0) nrm = -nrm;
  normal = nrm.cast<float>();
  offset = static_cast<float>(-nrm.dot(mean));
  return true;
}

ConcentricZoneGround::ConcentricZoneGround(const GroundParams& params) : params_(params) {
  check(!params_.zones.empty(), "no zones");
  double previous = -1.0;
  for (const GroundZone& z : params_.zones) {
    check(std::isfinite(z.min_range) && z.min_range > previous, "zone min_range must increase");
    check(z.rings >= 1 && z.sectors >= 1, "a zone needs at least one ring and one sector");
    check(static_cast<int64_t>(z.rings) * z.sectors <= kMaxGroundBins - bin_count_,
          "more than 100000 bins over the zones");
    previous = z.min_range;
    zone_first_bin_.push_back(bin_count_);
    zone_min_range_.push_back(static_cast<float>(z.min_range));
    bin_count_ += z.rings * z.sectors;
  }
  check(params_.zones.front().min_range >= 0.0, "zone min_range must not be negative");
  check(std::isfinite(params_.max_range) && params_.max_range > previous, "max_range must exceed every zone");
  max_range_ = static_cast<float>(params_.max_range);
  check(params_.lowest_points >= 1, "lowest_points must be at least 1");
  check(params_.iterations >= 0, "iterations must not be negative");
  check(params_.min_points >= 3, "min_points must be at least 3");
  check(params_.thickness > 0.0 && std::isfinite(params_.thickness), "thickness must be positive");
  check(params_.seed_threshold > 0.0 && std::isfinite(params_.seed_threshold),
        "seed_threshold must be positive");
  check(std::isfinite(params_.sensor_height), "sensor_height must be finite");
  check(std::isfinite(params_.seed_floor), "seed_floor must be finite");
  check(params_.min_uprightness >= 0.0 && params_.min_uprightness <= 1.0, "min_uprightness outside [0, 1]");
}

int ConcentricZoneGround::binOf(const Eigen::Vector3f& p) const {
  const float r = std::sqrt(p.x() * p.x() + p.y() * p.y());
  if (!(r >= zone_min_range_.front()) || !(r < max_range_)) return -1;
  size_t z = 0;
  while (z + 1 < zone_min_range_.size() && r >= zone_min_range_[z + 1]) ++z;
  const GroundZone& zone = params_.zones[z];
  const float outer = z + 1 < zone_min_range_.size() ? zone_min_range_[z + 1] : max_range_;
  const int ring =
      std::min(zone.rings - 1, static_cast<int>((r - zone_min_range_[z]) / (outer - zone_min_range_[z]) *
                                                static_cast<float>(zone.rings)));
  // The azimuth from -pi (behind), by the organizer's polynomial atan2 (error below 1e-5 rad).
  const float azimuth = fastAtan2(p.y(), p.x()) + std::numbers::pi_v<float>;
  const int sector = std::min(
      zone.sectors - 1,
      static_cast<int>(azimuth * (0.5f / std::numbers::pi_v<float>)*static_cast<float>(zone.sectors)));
  return zone_first_bin_[z] + ring * zone.sectors + sector;
}

void ConcentricZoneGround::fit(std::span<const DatasetPoint> points, const Eigen::Matrix3f& levelling,
                               std::vector<float>& height) {
  counts_ = {};
  height.assign(points.size(), kNoPlane);
  levelled_.resize(points.size());
  bin_of_point_.resize(points.size());
  // Counting sort of the points by bin: bin_start_[b] .. bin_start_[b + 1] index members_.
  bin_start_.assign(static_cast<size_t>(bin_count_) + 1, 0);
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f& p = points[i].xyz;
    int bin = -1;
    if (p.allFinite()) {
      levelled_[i] = levelling * p;
      bin = binOf(levelled_[i]);
    }
    bin_of_point_[i] = bin;
    if (bin < 0) {
      ++counts_.outside;
      continue;
    }
    ++bin_start_[static_cast<size_t>(bin) + 1];
  }
  for (size_t b = 0; b < static_cast<size_t>(bin_count_); ++b) bin_start_[b + 1] += bin_start_[b];
  members_.resize(static_cast<size_t>(bin_start_.back()));
  fill_.assign(bin_start_.begin(), bin_start_.end() - 1);
  for (size_t i = 0; i < points.size(); ++i) {
    const int32_t bin = bin_of_point_[i];
    if (bin >= 0) members_[static_cast<size_t>(fill_[static_cast<size_t>(bin)]++)] = static_cast<int32_t>(i);
  }
  const auto first_zone_bins = params_.zones.size() > 1 ? zone_first_bin_[1] : bin_count_;
  for (int b = 0; b < bin_count_; ++b) {
    const auto begin = static_cast<size_t>(bin_start_[static_cast<size_t>(b)]);
    const auto end = static_cast<size_t>(bin_start_[static_cast<size_t>(b) + 1]);
    if (begin == end) continue;
    ++counts_.bins;
    fitBin(std::span<const int32_t>(members_).subspan(begin, end - begin), b < first_zone_bins, height);
  }
}

void ConcentricZoneGround::fitBin(std::span<const int32_t> members, bool first_zone,
                                  std::vector<float>& height) {
  if (members.size() < static_cast<size_t>(params_.min_points)) {
    ++counts_.sparse;
    return;
  }
  // The lowest-point representative: the mean z of the lowest points, in the first zone above the floor
  // (Patchwork's adaptive seed selection keeps reflections below the road out of it).
  const auto floor_z = static_cast<float>(params_.seed_floor * params_.sensor_height);
  z_scratch_.clear();
  for (const int32_t i : members) {
    const float z = levelled_[static_cast<size_t>(i)].z();
    if (!first_zone || z >= floor_z) z_scratch_.push_back(z);
  }
  if (z_scratch_.empty()) {
    ++counts_.sparse;
    return;
  }
  const size_t lowest = std::min(z_scratch_.size(), static_cast<size_t>(params_.lowest_points));
  std::nth_element(z_scratch_.begin(), z_scratch_.begin() + static_cast<std::ptrdiff_t>(lowest - 1),
                   z_scratch_.end());
  double lpr = 0.0;
  for (size_t k = 0; k < lowest; ++k) lpr += z_scratch_[k];
  lpr /= static_cast<double>(lowest);
  const auto seed_top = static_cast<float>(lpr + params_.seed_threshold);
  PointMoments seeds;
  for (const int32_t i : members)
    if (levelled_[static_cast<size_t>(i)].z() < seed_top) seeds.add(levelled_[static_cast<size_t>(i)]);
  Eigen::Vector3f normal;
  float offset = 0.0f;
  if (!seeds.plane(normal, offset)) {
    ++counts_.sparse;
    return;
  }
  // Refit on the points within the ground's thickness of the plane (signed: points below it are ground).
  const auto thickness = static_cast<float>(params_.thickness);
  for (int it = 0; it < params_.iterations; ++it) {
    PointMoments ground;
    for (const int32_t i : members) {
      const Eigen::Vector3f& p = levelled_[static_cast<size_t>(i)];
      if (normal.dot(p) + offset < thickness) ground.add(p);
    }
    if (!ground.plane(normal, offset)) break;
  }
  const bool upright = normal.z() >= static_cast<float>(params_.min_uprightness);
  ++(upright ? counts_.planes : counts_.tilted);
  for (const int32_t i : members)
    height[static_cast<size_t>(i)] =
        upright ? normal.dot(levelled_[static_cast<size_t>(i)]) + offset : kTilted;
}

}  // namespace tread
