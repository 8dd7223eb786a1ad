#pragma once
/// @file ScanProjector.hpp
/// Projects binned ranges into 3D points in the base frame and heights above the support plane.

#include <optional>
#include <span>

#include "tread/core/Attitude.hpp"
#include "tread/core/BeamPoints.hpp"
#include "tread/core/BinnedScan.hpp"
#include "tread/core/MountPose.hpp"
#include "tread/core/SensorModel.hpp"

namespace tread {

/// p_base = A * (R_mount * (L_i - range_bias_i) * u_i + t_mount), A the chassis attitude (identity without a
/// valid IMU). The base origin lies on the support plane, so p_base.z is the height above it.
class ScanProjector {
 public:
  /// @param sensor beam table; its mount() is used unless a mount is passed to project().
  explicit ScanProjector(const SensorModel& sensor);

  /// Uses this mount instead of the sensor's nominal one (for example a calibrated one).
  void setMount(const MountPose& mount);
  /// Per-bin range bias (measured - true) [m]; empty means none. Size must equal the beam count.
  /// @throw std::invalid_argument on a size mismatch.
  void setRangeBias(std::vector<double> bias);

  /// @param scan binned scan. @param attitude chassis attitude, if a valid one is known.
  /// @param out receives the points (buffers reused).
  void project(const BinnedScan& scan, const std::optional<Attitude>& attitude, BeamPoints& out) const;

 private:
  const SensorModel* sensor_;
  MountPose mount_;
  std::vector<double> bias_;
  std::vector<Eigen::Vector3d> dir_base_;
};

}  // namespace tread
