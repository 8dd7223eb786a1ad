#pragma once
/// @file FeatureTestScenes.hpp
/// Synthetic scan lines for the feature tests and benchmarks: a sensor ray-cast against a floor (optionally
/// gently curved), an optional box and an optional wall, with Gaussian range noise.

#include <cmath>
#include <limits>
#include <optional>
#include <random>

#include <Eigen/Core>

#include "tread/core/BeamPoints.hpp"
#include "tread/core/SensorModel.hpp"

namespace tread::test {

/// What the synthetic world holds.
struct SyntheticScene {
  double floor_curvature = 0.0;            ///< floor z = curvature * (x^2 + y^2) [1/m]
  double floor_wave = 0.0;                 ///< amplitude of a gentle sinusoidal floor wave [m] (period 3 m)
  std::optional<Eigen::AlignedBox3d> box;  ///< an obstacle on the floor
  std::optional<double> wall_x;            ///< a wall across the path at this x [m]
  double range_noise = 0.005;              ///< 1-sigma range noise [m]
  double max_range = 8.0;                  ///< beams hitting nothing nearer are invalid
  unsigned seed = 1;
};

inline double syntheticFloorZ(const SyntheticScene& sc, double x, double y) {
  return sc.floor_curvature * (x * x + y * y) + sc.floor_wave * std::sin(2.0 * M_PI * x / 3.0);
}

/// Ray-casts every beam of `sensor` (at its mount) into the scene. Invalid beams get NaN, valid = 0.
/// @param truth_box optional: receives 1 where the beam hit the box.
inline BeamPoints renderScan(const SensorModel& sensor, const SyntheticScene& sc,
                             std::vector<uint8_t>* truth_box = nullptr) {
  BeamPoints out;
  out.reset(sensor.beamCount());
  if (truth_box) truth_box->assign(static_cast<size_t>(sensor.beamCount()), 0);
  std::mt19937 rng(sc.seed);
  std::normal_distribution<double> noise(0.0, sc.range_noise);
  const Eigen::Vector3d o = sensor.mount().translation();
  for (int i = 0; i < sensor.beamCount(); ++i) {
    const Eigen::Vector3d d = sensor.directionInBase(i, sensor.mount());
    double best = std::numeric_limits<double>::infinity();
    bool hit_box = false;
    // Floor: march then bisect (the floor is a height field).
    if (d.z() < 0.0) {
      double t0 = 0.0, t1 = -1.0;
      for (double t = 0.05; t <= sc.max_range; t += 0.05) {
        const Eigen::Vector3d p = o + t * d;
        if (p.z() <= syntheticFloorZ(sc, p.x(), p.y())) {
          t1 = t;
          break;
        }
        t0 = t;
      }
      if (t1 > 0.0) {
        for (int it = 0; it < 50; ++it) {
          const double tm = 0.5 * (t0 + t1);
          const Eigen::Vector3d p = o + tm * d;
          (p.z() <= syntheticFloorZ(sc, p.x(), p.y()) ? t1 : t0) = tm;
        }
        best = 0.5 * (t0 + t1);
      }
    }
    if (sc.box) {
      // Slab intersection.
      double tmin = 0.0, tmax = std::numeric_limits<double>::infinity();
      for (int a = 0; a < 3; ++a) {
        if (std::abs(d(a)) < 1e-12) {
          if (o(a) < sc.box->min()(a) || o(a) > sc.box->max()(a)) tmax = -1.0;
          continue;
        }
        double ta = (sc.box->min()(a) - o(a)) / d(a), tb = (sc.box->max()(a) - o(a)) / d(a);
        if (ta > tb) std::swap(ta, tb);
        tmin = std::max(tmin, ta);
        tmax = std::min(tmax, tb);
      }
      if (tmax >= tmin && tmin > 0.0 && tmin < best) {
        best = tmin;
        hit_box = true;
      }
    }
    if (sc.wall_x && d.x() > 1e-9) {
      const double t = (*sc.wall_x - o.x()) / d.x();
      if (t > 0.0 && t < best) {
        best = t;
        hit_box = false;
      }
    }
    if (!(best <= sc.max_range)) continue;
    const double range = best + noise(rng);
    const Eigen::Vector3d p = o + range * d;
    const auto b = static_cast<size_t>(i);
    out.point[b] = p.cast<float>();
    out.height[b] = static_cast<float>(p.z());
    out.range[b] = static_cast<float>(range);
    out.valid[b] = 1;
    if (truth_box) (*truth_box)[b] = hit_box ? 1 : 0;
  }
  return out;
}

/// A preset sensor tilted toward the floor: planar presets 0.4 m high pitched 25 deg nose-down, ring presets
/// (ring 0) 0.68 m high and level.
inline SensorModel tiltedSensor(const std::string& preset) {
  SensorModel s = SensorModel::fromPreset(findSensorPreset(preset).value(), preset, 0);
  MountPose m;
  if (s.kind() == SensorKind::Ring) {
    m.z = 0.68;
  } else {
    m.z = 0.4;
    m.pitch = 25.0 * M_PI / 180.0;
  }
  s.setMount(m);
  return s;
}

}  // namespace tread::test

namespace tread::test {

/// The benchmark scans: a gently waved floor (1 cm amplitude) with a 1 cm box where the scan line meets the
/// floor straight ahead.
inline BeamPoints benchmarkScan(const SensorModel& sensor, std::vector<uint8_t>* truth_box = nullptr) {
  SyntheticScene sc;
  sc.floor_wave = 0.01;
  const MountPose& m = sensor.mount();
  const double ahead =
      sensor.kind() == SensorKind::Ring ? m.z / std::tan(-sensor.elevation()) : m.z / std::tan(m.pitch);
  const double floor = syntheticFloorZ(sc, ahead, 0.0);
  sc.box = Eigen::AlignedBox3d(Eigen::Vector3d(ahead - 0.1, -0.1, floor - 0.05),
                               Eigen::Vector3d(ahead + 0.1, 0.1, floor + 0.01));
  return renderScan(sensor, sc, truth_box);
}

}  // namespace tread::test
