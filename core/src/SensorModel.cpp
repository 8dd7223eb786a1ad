#include "tread/core/SensorModel.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "tread/core/JoinedText.hpp"

namespace tread {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::vector<double> hdl64Elevations() {
  // Nominal HDL-64E S2 layout: upper block of 32 lasers from +2.0 deg down in 1/3 deg steps, lower block of
  // 32 from -8.83 deg down in 1/2 deg steps (datasheet: vertical field of view +2 to -24.9 deg).
  std::vector<double> e;
  for (int i = 0; i < 32; ++i) e.push_back((2.0 - i / 3.0) * kDeg);
  for (int i = 0; i < 32; ++i) e.push_back((-8.83 - 0.5 * i) * kDeg);
  return e;
}

std::vector<double> vlp16Elevations() {
  std::vector<double> e;
  for (int r = 0; r < 16; ++r) e.push_back((-15.0 + 2.0 * r) * kDeg);
  return e;
}

}  // namespace

const std::vector<SensorPreset>& sensorPresets() {
  static const std::vector<SensorPreset> presets = {
      {"urg04lx",
       SensorKind::Planar,
       -120.0 * kDeg,
       360.0 / 1024.0 * kDeg,
       682,
       10.0,
       0.02,
       5.6,
       0.010,
       {},
       "Hokuyo URG-04LX: 240 deg, 0.352 deg step, 10 Hz, 0.02-5.6 m, accuracy +-10 mm"},
      {"xv11",
       SensorKind::Planar,
       0.0,
       1.0 * kDeg,
       360,
       5.0,
       0.06,
       5.0,
       0.015,
       {},
       "Neato XV-11: 360 deg, 1 deg step, 5 Hz, 0.06-5 m, about 1.5 cm noise"},
      {"lms111",
       SensorKind::Planar,
       -135.0 * kDeg,
       0.5 * kDeg,
       541,
       50.0,
       0.5,
       20.0,
       0.012,
       {},
       "SICK LMS-111: 270 deg, 0.5 deg step, 50 Hz, 0.5-20 m, statistical error 12 mm (1 sigma)"},
      {"rplidar_c1",
       SensorKind::Planar,
       0.0,
       0.72 * kDeg,
       500,
       10.0,
       0.05,
       12.0,
       0.015,
       {},
       "SLAMTEC RPLIDAR C1: 360 deg, 0.72 deg step, 10 Hz, 0.05-12 m, accuracy +-30 mm"},
      {"vlp16_ring", SensorKind::Ring, -180.0 * kDeg, 0.2 * kDeg, 1800, 10.0, 0.5, 100.0, 0.015,
       vlp16Elevations(),
       "Velodyne VLP-16: 16 rings -15..+15 deg, 0.2 deg azimuth at 10 Hz, 100 m, accuracy +-3 cm"},
      {"hdl64e_ring", SensorKind::Ring, -180.0 * kDeg, 0.1728 * kDeg, 2083, 10.0, 0.9, 120.0, 0.02,
       hdl64Elevations(),
       "Velodyne HDL-64E: 64 rings +2..-24.9 deg, 0.17 deg azimuth at 10 Hz, 120 m, accuracy < 2 cm (1 "
       "sigma)"},
  };
  return presets;
}

Expected<SensorPreset> findSensorPreset(const std::string& name) {
  for (const auto& p : sensorPresets())
    if (p.name == name) return p;
  return Status::notFound("unknown sensor preset '" + name +
                          "' (known: " + joinedText(sensorPresets(), ", ", &SensorPreset::name) + ")");
}

namespace {
void checkTable(double angle_increment, int beam_count) {
  if (beam_count <= 0) throw std::invalid_argument("sensor beam_count must be positive");
  if (!std::isfinite(angle_increment) || angle_increment == 0.0)
    throw std::invalid_argument("sensor angle_increment must be finite and non-zero");
}
}  // namespace

SensorModel SensorModel::planar(std::string id, double angle_min, double angle_increment, int beam_count) {
  checkTable(angle_increment, beam_count);
  SensorModel s;
  s.id_ = std::move(id);
  s.kind_ = SensorKind::Planar;
  s.angle_min_ = angle_min;
  s.angle_increment_ = angle_increment;
  for (int i = 0; i < beam_count; ++i) {
    const double a = angle_min + i * angle_increment;
    s.angles_.push_back(a);
    s.directions_.emplace_back(std::cos(a), std::sin(a), 0.0);
  }
  return s;
}

SensorModel SensorModel::ring(std::string id, double elevation, double angle_min, double angle_increment,
                              int beam_count) {
  checkTable(angle_increment, beam_count);
  SensorModel s;
  s.id_ = std::move(id);
  s.kind_ = SensorKind::Ring;
  s.angle_min_ = angle_min;
  s.angle_increment_ = angle_increment;
  s.elevation_ = elevation;
  const double ce = std::cos(elevation), se = std::sin(elevation);
  for (int i = 0; i < beam_count; ++i) {
    const double a = angle_min + i * angle_increment;
    s.angles_.push_back(a);
    s.directions_.emplace_back(ce * std::cos(a), ce * std::sin(a), se);
  }
  return s;
}

SensorModel SensorModel::fromPreset(const SensorPreset& preset, std::string id, int ring) {
  SensorModel s;
  if (preset.kind == SensorKind::Ring) {
    if (ring < 0 || ring >= static_cast<int>(preset.ring_elevations.size()))
      throw std::invalid_argument("ring " + std::to_string(ring) + " out of range for preset " + preset.name);
    s = SensorModel::ring(std::move(id), preset.ring_elevations[static_cast<size_t>(ring)], preset.angle_min,
                          preset.angle_increment, preset.beam_count);
  } else {
    s = SensorModel::planar(std::move(id), preset.angle_min, preset.angle_increment, preset.beam_count);
  }
  s.preset_ = preset.name;
  s.range_min_ = preset.range_min;
  s.range_max_ = preset.range_max;
  s.range_noise_sigma_ = preset.range_noise_sigma;
  s.rate_hz_ = preset.rate_hz;
  return s;
}

bool SelfBodyMask::masksAngle(double angle) const {
  for (const auto& [lo, hi] : angle_ranges)
    if (angle >= lo && angle <= hi) return true;
  return false;
}

void SensorModel::setDirectionOffsets(const std::vector<double>& offsets) {
  if (static_cast<int>(offsets.size()) != beamCount())
    throw std::invalid_argument("direction offsets: " + std::to_string(offsets.size()) + " for " +
                                std::to_string(beamCount()) + " beams");
  for (size_t i = 0; i < offsets.size(); ++i) {
    if (!std::isfinite(offsets[i])) throw std::invalid_argument("direction offsets: not finite");
    directions_[i] = directionAt(angles_[i] + offsets[i]);
  }
}

Eigen::Vector3d SensorModel::directionAt(double angle) const {
  const double ce = std::cos(elevation_), se = std::sin(elevation_);
  return {ce * std::cos(angle), ce * std::sin(angle), se};
}

bool BinTable::sameAs(const BinTable& o) const {
  return beam_count == o.beam_count && std::abs(angle_min - o.angle_min) < 1e-6 &&
         std::abs(angle_increment - o.angle_increment) < 1e-9;
}

bool SensorModel::fullTurn() const {
  // Within one bin of the circle: a 360 deg driver may publish n beams at 2 pi / (n + 1) (the RPLIDAR C1's
  // 720 at 2 pi / 721), and its angles past the last bin still wrap to the first.
  const double inc = std::abs(angle_increment_);
  return inc * beamCount() >= 2.0 * std::numbers::pi - 1.5 * inc;
}

int SensorModel::binOf(double angle) const {
  if (!std::isfinite(angle) || angles_.empty()) return -1;
  double rel = (angle - angle_min_) / angle_increment_;
  if (fullTurn()) {
    const double per_turn = 2.0 * std::numbers::pi / std::abs(angle_increment_);
    rel = std::fmod(rel, per_turn);
    if (rel < -0.5) rel += per_turn;
    if (rel >= per_turn - 0.5) rel -= per_turn;
  }
  const double idx = std::round(rel);
  if (std::abs(rel - idx) > 0.5 + 1e-9) return -1;
  if (idx < 0 || idx >= beamCount()) return -1;
  return static_cast<int>(idx);
}

void SensorModel::setRangeLimits(double range_min, double range_max) {
  range_min_ = range_min;
  range_max_ = range_max;
}

}  // namespace tread
