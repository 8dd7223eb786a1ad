#pragma once
/// @file SensorModel.hpp
/// A range sensor as a fixed table of beams plus its mount pose on the robot base.

#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tread/core/MountPose.hpp"
#include "tread/core/Status.hpp"

namespace tread {

/// Geometry of the beam table.
enum class SensorKind {
  Planar,  ///< a 2D lidar: beams in the sensor's x-y plane
  Ring     ///< one ring of a multi-beam 3D lidar: a cone of fixed elevation
};

/// Datasheet figures of a sensor model, the defaults of a SensorModel built from a preset.
struct SensorPreset {
  std::string name;  ///< e.g. "lms111", "urg04lx", "vlp16_ring"
  SensorKind kind = SensorKind::Planar;
  double angle_min = 0.0;               ///< first beam angle [rad]
  double angle_increment = 0.0;         ///< angular step [rad]
  int beam_count = 0;                   ///< beams per scan
  double rate_hz = 0.0;                 ///< scans per second
  double range_min = 0.0;               ///< [m]
  double range_max = 0.0;               ///< [m]
  double range_noise_sigma = 0.0;       ///< 1-sigma range noise from the datasheet [m]
  std::vector<double> ring_elevations;  ///< Ring presets: elevation of each ring [rad]
  std::string datasheet;                ///< where the figures come from
};

/// The built-in presets (Hokuyo URG-04LX, Neato XV-11, SICK LMS-111, SLAMTEC RPLIDAR C1,
/// Velodyne VLP-16 ring, Velodyne HDL-64E ring).
const std::vector<SensorPreset>& sensorPresets();
/// @return the preset of that name, or NotFound listing the known names.
Expected<SensorPreset> findSensorPreset(const std::string& name);

/// Where the robot's own body sits in a scan (a bumper in a tilted scan, a vehicle's hood): beams there are
/// invalid with BeamFault::SelfMask (sensor description key `self_mask`, doc/descriptions.md).
struct SelfBodyMask {
  /// Closed intervals [first, last] of scan angle [rad]: every bin whose centre lies inside is masked.
  std::vector<std::pair<double, double>> angle_ranges;
  /// A box in the base frame (before the IMU attitude: the body moves with the base): every hit inside it is
  /// masked.
  std::optional<Eigen::AlignedBox3d> base_box;
  bool empty() const { return angle_ranges.empty() && !base_box; }
  /// True if a bin centre angle lies in one of the angular ranges.
  bool masksAngle(double angle) const;
};

/// A beam table as a file records it: what a calibration, a samples file or a boundary was made on.
struct BinTable {
  int beam_count = 0;
  double angle_min = 0.0;        ///< [rad]
  double angle_increment = 0.0;  ///< [rad]
  /// The same bins: equal counts, and angles equal within what a file's decimal text rounds away (1e-6 rad
  /// for the first angle; 1e-9 rad for the step, whose error grows with the beam index).
  bool sameAs(const BinTable& other) const;
};

/// A fixed table of beams (scan angle and unit direction in the sensor frame) and a mount pose.
/// Beam identity is the index into this table (the "bin"); scans are binned onto it.
class SensorModel {
 public:
  SensorModel() = default;

  /// Builds a planar sensor whose beam i has angle angle_min + i * angle_increment.
  /// @throw std::invalid_argument if beam_count <= 0 or angle_increment is not finite and non-zero.
  static SensorModel planar(std::string id, double angle_min, double angle_increment, int beam_count);
  /// Builds one ring (cone of fixed elevation) of a multi-beam lidar, azimuths as for planar().
  /// @throw std::invalid_argument as planar().
  static SensorModel ring(std::string id, double elevation, double angle_min, double angle_increment,
                          int beam_count);
  /// Builds a sensor from a preset; `ring` selects the ring of a Ring preset.
  /// @throw std::invalid_argument if the ring index is out of range.
  static SensorModel fromPreset(const SensorPreset& preset, std::string id, int ring = 0);

  const std::string& id() const { return id_; }
  const std::string& presetName() const { return preset_; }
  SensorKind kind() const { return kind_; }
  int beamCount() const { return static_cast<int>(angles_.size()); }
  double angleMin() const { return angle_min_; }
  double angleIncrement() const { return angle_increment_; }
  double elevation() const { return elevation_; }
  /// True when the table spans a full turn, one bin short at most, so angles wrap.
  bool fullTurn() const;
  const std::vector<double>& angles() const { return angles_; }
  /// Unit direction of beam i in the sensor frame.
  const Eigen::Vector3d& direction(int i) const { return directions_[static_cast<size_t>(i)]; }

  /// Directions at measured angles: beam i's direction becomes directionAt(angles()[i] + offsets[i]), while
  /// the bins (angles(), binOf()) stay on the table. For tools that work on binned ranges without the
  /// per-scan offsets (the flat-floor calibration) when a driver's angle table sits off the description's.
  /// @throw std::invalid_argument when the size differs from the beam count or an offset is not finite.
  void setDirectionOffsets(const std::vector<double>& offsets);

  /// Unit direction in the sensor frame of a beam at a measured scan angle (the same cone or plane as the
  /// table: planar (cos a, sin a, 0), ring (cos e cos a, cos e sin a, sin e)).
  Eigen::Vector3d directionAt(double angle) const;

  /// Bin of a measured beam angle: the nearest table entry within half a step, else -1.
  int binOf(double angle) const;

  double rangeMin() const { return range_min_; }
  double rangeMax() const { return range_max_; }
  double rangeNoiseSigma() const { return range_noise_sigma_; }
  double rateHz() const { return rate_hz_; }
  const MountPose& mount() const { return mount_; }
  BinTable table() const { return {beamCount(), angle_min_, angle_increment_}; }
  /// Standard deviation of the operator's measurement of the mount height [m].
  double mountHeightSigma() const { return mount_height_sigma_; }

  void setPresetName(std::string name) { preset_ = std::move(name); }
  void setRangeLimits(double range_min, double range_max);
  void setRangeNoiseSigma(double sigma) { range_noise_sigma_ = sigma; }
  void setRateHz(double hz) { rate_hz_ = hz; }
  void setMount(const MountPose& mount) { mount_ = mount; }
  void setMountHeightSigma(double sigma) { mount_height_sigma_ = sigma; }
  const SelfBodyMask& selfMask() const { return self_mask_; }
  void setSelfMask(SelfBodyMask mask) { self_mask_ = std::move(mask); }

  /// Unit direction of beam i in the base frame for a given mount.
  Eigen::Vector3d directionInBase(int i, const MountPose& mount) const {
    return mount.rotation() * direction(i);
  }
  /// |d_z| of beam i's unit direction in the base frame: a range error sigma moves its hit height by sigma
  /// times this (the height noise sigma_h,i = sigma |d_z,i| of the baseline and the SVDD features).
  double verticalComponent(int i, const MountPose& mount) const {
    return std::abs(directionInBase(i, mount).z());
  }

 private:
  std::string id_;
  std::string preset_;
  SensorKind kind_ = SensorKind::Planar;
  double angle_min_ = 0.0;
  double angle_increment_ = 0.0;
  double elevation_ = 0.0;
  std::vector<double> angles_;
  std::vector<Eigen::Vector3d> directions_;
  double range_min_ = 0.0;
  double range_max_ = 1e9;
  double range_noise_sigma_ = 0.01;
  double rate_hz_ = 10.0;
  double mount_height_sigma_ = 0.002;
  MountPose mount_;
  SelfBodyMask self_mask_;
};

}  // namespace tread
