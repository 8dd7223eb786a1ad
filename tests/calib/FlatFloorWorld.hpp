#pragma once
/// @file FlatFloorWorld.hpp
/// Test helper: an analytic flat floor with boxes, seen by a tilted lidar with known mount, per-beam range
/// bias and Gaussian noise (ray / plane and ray / box intersection). Truth is exact, so calibration results
/// can be scored.

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "tread/core/BinnedScan.hpp"
#include "tread/core/SensorModel.hpp"

namespace tread::test {

/// An axis-aligned box standing on the floor (world frame), or with a large extent, a step of the floor.
struct TestBox {
  double x0, x1, y0, y1, height;
};

/// What a beam hit.
enum class HitKind : uint8_t { None = 0, Floor, BoxTop, BoxSide };

/// One simulated scan with its truth.
struct TestScan {
  BinnedScan scan;
  std::vector<HitKind> kind;
  std::vector<double> true_range;
  std::vector<Eigen::Vector3d> true_point;  ///< base frame of the robot at this scan
};

/// The world. The robot stands at (robot_x, 0) facing +x; the base frame is the world shifted by robot_x.
class FlatFloorWorld {
 public:
  /// @param sensor beam table with the TRUE mount. @param bias per-beam range bias (measured - true) [m].
  /// @param sigma range noise [m]. @param seed noise seed.
  FlatFloorWorld(SensorModel sensor, std::vector<double> bias, double sigma, uint64_t seed)
      : sensor_(std::move(sensor)), bias_(std::move(bias)), sigma_(sigma), rng_(seed) {}

  void addBox(const TestBox& b) { boxes_.push_back(b); }
  const SensorModel& sensor() const { return sensor_; }
  const std::vector<double>& bias() const { return bias_; }

  /// The smooth plus random per-beam bias table of the tests, |b| <= max_abs.
  static std::vector<double> biasTable(int n, double max_abs, uint64_t seed) {
    std::mt19937_64 g(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0), ph(0.0, 6.283185307179586);
    const double phase = ph(g);
    std::vector<double> b(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i)
      b[static_cast<size_t>(i)] =
          max_abs * (0.6 * std::sin(3.0 * 6.283185307179586 * i / n + phase) + 0.4 * u(g));
    return b;
  }

  /// Simulates one scan with the robot at robot_x.
  TestScan scan(double robot_x, int64_t stamp_ns) {
    const int n = sensor_.beamCount();
    TestScan out;
    out.scan.reset(n);
    out.scan.stamp_ns = stamp_ns;
    out.kind.assign(static_cast<size_t>(n), HitKind::None);
    out.true_range.assign(static_cast<size_t>(n), std::numeric_limits<double>::quiet_NaN());
    out.true_point.assign(static_cast<size_t>(n),
                          Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
    const Eigen::Matrix3d r = sensor_.mount().rotation();
    const Eigen::Vector3d o = sensor_.mount().translation() + Eigen::Vector3d(robot_x, 0.0, 0.0);
    std::normal_distribution<double> noise(0.0, sigma_);
    for (int i = 0; i < n; ++i) {
      const auto ii = static_cast<size_t>(i);
      const Eigen::Vector3d d = r * sensor_.direction(i);
      double t = std::numeric_limits<double>::infinity();
      HitKind kind = HitKind::None;
      if (d.z() < 0.0) {
        t = -o.z() / d.z();
        kind = HitKind::Floor;
      }
      for (const auto& b : boxes_) {
        double te = 0.0;
        bool top = false;
        if (hitBox(o, d, b, te, top) && te < t) {
          t = te;
          kind = top ? HitKind::BoxTop : HitKind::BoxSide;
        }
      }
      const double e = noise(rng_);  // drawn for every beam so the stream does not depend on the geometry
      if (kind == HitKind::None) continue;
      const double l = t + bias_[ii] + e;
      if (l < sensor_.rangeMin() || l > sensor_.rangeMax()) continue;
      out.scan.range[ii] = static_cast<float>(l);
      out.scan.fault[ii] = BeamFault::None;
      out.kind[ii] = kind;
      out.true_range[ii] = t;
      out.true_point[ii] = o + t * d - Eigen::Vector3d(robot_x, 0.0, 0.0);
    }
    return out;
  }

  /// `count` static scans at robot_x, one sensor period apart.
  std::vector<BinnedScan> staticScans(int count, double robot_x = 0.0, int64_t t0_ns = 0) {
    std::vector<BinnedScan> v;
    const auto period = static_cast<int64_t>(1e9 / sensor_.rateHz());
    for (int k = 0; k < count; ++k) v.push_back(scan(robot_x, t0_ns + k * period).scan);
    return v;
  }

 private:
  // Slab test against the box [x0,x1] x [y0,y1] x [-1, height]; the bottom lies below the floor so the floor
  // hit wins outside it. `top` is true when the ray enters through the top face.
  static bool hitBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const TestBox& b, double& t_enter,
                     bool& top) {
    const double lo[3] = {b.x0, b.y0, -1.0}, hi[3] = {b.x1, b.y1, b.height};
    double tmin = 0.0, tmax = std::numeric_limits<double>::infinity();
    int axis = -1;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(d[k]) < 1e-12) {
        if (o[k] < lo[k] || o[k] > hi[k]) return false;
        continue;
      }
      double t0 = (lo[k] - o[k]) / d[k], t1 = (hi[k] - o[k]) / d[k];
      if (t0 > t1) std::swap(t0, t1);
      if (t0 > tmin) {
        tmin = t0;
        axis = k;
      }
      tmax = std::min(tmax, t1);
      if (tmin > tmax) return false;
    }
    if (axis < 0) return false;  // the sensor is inside the box
    t_enter = tmin;
    top = axis == 2;
    return true;
  }

  SensorModel sensor_;
  std::vector<double> bias_;
  double sigma_;
  std::mt19937_64 rng_;
  std::vector<TestBox> boxes_;
};

}  // namespace tread::test
