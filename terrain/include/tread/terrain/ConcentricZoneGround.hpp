#pragma once
/// @file ConcentricZoneGround.hpp
/// A local ground plane per polar bin of a rotating lidar's scan, after the concentric zone model of
/// Patchwork (Lim et al., RA-L 2021) and its defaults in Patchwork++ (Lee et al., IROS 2022): the plane
/// through the bin's lowest points, refitted to the points near it. The obstacle detectors use each point's
/// height above its plane beside the stepHeight / incline grid (doc/terrain3d.md, "Ground planes").

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "tread/io/PointDatasets.hpp"

namespace tread {

/// One ring of zones: bins from `min_range` to the next zone's (or GroundParams::max_range).
struct GroundZone {
  double min_range = 0.0;  ///< [m], horizontal range from the sensor
  int rings = 1;           ///< radial bins of the zone
  int sectors = 1;         ///< azimuth bins of the zone
};

/// Parameters. The defaults are Patchwork++'s published defaults for KITTI's HDL-64E (its
/// `params_kitti.yaml`), none set from tread's data.
struct GroundParams {
  bool enabled = true;  ///< false: the detectors use the stepHeight / incline grid alone (the paper's rule)
  /// Zones by increasing min_range (Patchwork++: 2.7, 12.3625, 22.025, 41.35 m; 2, 4, 4, 4 rings; 16, 32, 54,
  /// 32 sectors).
  std::vector<GroundZone> zones = {{2.7, 2, 16}, {12.3625, 4, 32}, {22.025, 4, 54}, {41.35, 4, 32}};
  double max_range = 80.0;       ///< [m]; points beyond it get no plane
  double sensor_height = 1.723;  ///< the sensor above the ground [m] (KITTI's HDL-64E)
  /// In the first zone, points lower than seed_floor x sensor_height [m] (reflections below the road) do not
  /// set the lowest-point height.
  double seed_floor = -1.2;
  int lowest_points = 20;         ///< the lowest-point representative: mean z of this many lowest points
  double seed_threshold = 0.125;  ///< seeds: points below that mean plus this [m]
  double thickness = 0.125;       ///< ground: points less than this above the plane [m]
  int iterations = 3;             ///< refits on the points within `thickness`
  int min_points = 10;            ///< a bin with fewer points gets no plane
  /// The plane's normal z at least this (45 deg), else the bin is not ground.
  double min_uprightness = 0.707;
};

/// The spread a point set needs across its main direction to fix a plane [m].
inline constexpr double kMinPlaneSpread = 0.02;
/// Bins of all zones together at most (GroundParams::zones): bounds the per-scan buffers.
inline constexpr int kMaxGroundBins = 100000;

/// What one fit found, per bin (each bin counted once).
struct GroundFitCounts {
  size_t bins = 0;     ///< bins with at least one point
  size_t planes = 0;   ///< bins whose plane is upright
  size_t tilted = 0;   ///< bins whose plane is steeper than min_uprightness: all their points are not ground
  size_t sparse = 0;   ///< bins with fewer than min_points points, or seeds that fix no plane: no plane
  size_t outside = 0;  ///< points nearer than the first zone, beyond max_range, or not finite
};

/// The ground planes of one scan; keeps its buffers, so a scan allocates nothing once warm.
class ConcentricZoneGround {
 public:
  /// @throw std::invalid_argument for parameters outside the ranges of TerrainConfigFile.
  explicit ConcentricZoneGround(const GroundParams& params = {});

  /// Fits every bin's plane and returns each point's signed height above its bin's plane, along the plane's
  /// normal [m]: NaN where the point has no plane (outside the zones, sparse bin, not finite), +infinity in a
  /// tilted bin.
  /// @param points the scan in the sensor frame. @param levelling rotation of the sensor frame into the
  ///   levelled frame (the attitude's; identity for a level sensor).
  void fit(std::span<const DatasetPoint> points, const Eigen::Matrix3f& levelling,
           std::vector<float>& height);

  const GroundParams& params() const { return params_; }
  /// The last fit's counts.
  const GroundFitCounts& counts() const { return counts_; }
  /// The last fit's points in the levelled frame (unspecified where a point is not finite).
  const std::vector<Eigen::Vector3f>& levelled() const { return levelled_; }
  /// Bins of the zone model in all.
  int binCount() const { return bin_count_; }

 private:
  /// The bin of a levelled point, -1 outside the zones.
  int binOf(const Eigen::Vector3f& p) const;
  /// Fits the plane of one bin (its points' indices) and writes their heights.
  void fitBin(std::span<const int32_t> members, bool first_zone, std::vector<float>& height);

  GroundParams params_;
  std::vector<int> zone_first_bin_;    ///< index of each zone's first bin
  std::vector<float> zone_min_range_;  ///< each zone's min_range, as the points' float
  float max_range_ = 0.0f;
  int bin_count_ = 0;
  GroundFitCounts counts_;
  // Per-scan buffers.
  std::vector<Eigen::Vector3f> levelled_;
  std::vector<int32_t> bin_of_point_;
  std::vector<int32_t> bin_start_;
  std::vector<int32_t> members_;
  std::vector<int32_t> fill_;  ///< the counting sort's write positions
  std::vector<float> z_scratch_;
};

/// Running first and second moments of a point set (in double: a bin lies tens of metres from the sensor),
/// for the least-squares plane through it.
struct PointMoments {
  size_t n = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();  ///< sum of p p^T

  void add(const Eigen::Vector3f& p) {
    const Eigen::Vector3d q = p.cast<double>();
    ++n;
    sum += q;
    outer.noalias() += q * q.transpose();
  }
  /// The plane n . p + offset = 0 through the centroid, n the covariance's least eigenvector with n_z >= 0.
  /// @return false for fewer than 3 points, or points that fix no plane: a standard deviation below
  ///   kMinPlaneSpread across their main direction (one ring over a short arc), where the least eigenvector
  ///   is arbitrary and could make a ground bin look steep.
  bool plane(Eigen::Vector3f& normal, float& offset) const;
};

}  // namespace tread
