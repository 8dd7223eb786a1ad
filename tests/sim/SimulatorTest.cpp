#include "tread/sim/Simulator.hpp"

#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "TestData.hpp"

namespace tread {
namespace {

#ifdef TREAD_SANITIZE_BUILD
constexpr double kSeconds = 0.5;
#else
constexpr double kSeconds = 2.0;
#endif

Scene scene(const std::string& name) {
  auto s = loadScene((test::sourceDir() / "data/scenes" / (name + ".yaml")).string());
  if (!s) throw StatusError(s.status());
  return *s;
}

bool sameFloats(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

TEST(Simulator, SameSeedGivesIdenticalFrames) {
  Scene s = scene("mixed_street");
  s.duration = kSeconds;
  Simulator a(s, 42), b(s, 42), c(s, 43);
  SimulatedFrame fa, fb, fc;
  int n = 0, differ = 0;
  while (a.next(fa)) {
    ASSERT_TRUE(b.next(fb));
    ASSERT_TRUE(c.next(fc));
    EXPECT_EQ(fa.scan.stamp_ns, fb.scan.stamp_ns);
    EXPECT_TRUE(sameFloats(fa.scan.ranges, fb.scan.ranges));
    EXPECT_TRUE(sameFloats(fa.scan.intensities, fb.scan.intensities));
    EXPECT_EQ(fa.truth.cls, fb.truth.cls);
    EXPECT_TRUE(sameFloats(fa.truth.height, fb.truth.height));
    EXPECT_EQ(fa.odom.position, fb.odom.position);
    EXPECT_EQ(fa.imu.orientation, fb.imu.orientation);
    if (!sameFloats(fa.scan.ranges, fc.scan.ranges)) ++differ;
    ++n;
  }
  EXPECT_FALSE(b.next(fb));
  EXPECT_EQ(n, a.frameCount());
  EXPECT_GT(n, 10);
  EXPECT_EQ(differ, n);  // another seed draws other noise
}

TEST(Simulator, RangesRespectThePresetLimits) {
  for (const char* name : {"flat_urg04lx", "flat_xv11", "flat_rplidar_c1", "tuning", "outdoor_campus"}) {
    Scene s = scene(name);
    s.duration = kSeconds / 2;
    Simulator sim(s, 1);
    const double lo = sim.sensor().rangeMin(), hi = sim.sensor().rangeMax();
    SimulatedFrame f;
    int64_t valid = 0, no_return = 0;
    while (sim.next(f)) {
      EXPECT_FLOAT_EQ(f.scan.range_min, static_cast<float>(lo));
      EXPECT_FLOAT_EQ(f.scan.range_max, static_cast<float>(hi));
      for (size_t i = 0; i < f.scan.ranges.size(); ++i) {
        const float r = f.scan.ranges[i];
        const bool in = r >= lo && r <= hi;
        if (in) {
          ++valid;
          EXPECT_NE(f.truth.cls[i], static_cast<uint8_t>(TruthClass::NoReturn));
          continue;
        }
        ++no_return;
        EXPECT_EQ(f.truth.cls[i], static_cast<uint8_t>(TruthClass::NoReturn)) << name << " beam " << i;
        // As the real drivers publish it.
        if (s.sensor.no_return == "inf") {
          EXPECT_TRUE(std::isinf(r)) << name;
        }
        if (s.sensor.no_return == "zero") {
          EXPECT_EQ(r, 0.0f) << name;
        }
        if (s.sensor.no_return == "below_min") {
          EXPECT_TRUE(std::isinf(r) || (r >= 0.0f && r < lo)) << name;
        }
      }
    }
    EXPECT_GT(valid, 0) << name;
    EXPECT_GT(no_return, 0) << name << " valid "
                            << valid;  // beams pointing up or backwards find nothing within range
  }
}

TEST(Simulator, TooCloseIsANoReturn) {
  Scene s = flatFloorScene("lms111", 0.8, 0.96, 0.1, 3);
  s.materials.push_back({"wall"});
  SceneObstacle w;
  w.type = "wall";
  w.x = 0.35;  // 0.15 m in front of the sensor: the beam meets it inside the LMS-111's 0.5 m minimum range
  w.length = 0.02;
  w.width = 4.0;
  w.height = 2.0;
  w.material = "wall";
  s.obstacles.push_back(w);
  Simulator sim(s, 1);
  SimulatedFrame f;
  ASSERT_TRUE(sim.next(f));
  const int centre = sim.sensor().binOf(0.0);
  ASSERT_GE(centre, 0);
  EXPECT_LT(f.truth.true_range[static_cast<size_t>(centre)], 0.5f);
  EXPECT_TRUE(std::isinf(f.scan.ranges[static_cast<size_t>(centre)]));
  EXPECT_EQ(f.truth.cls[static_cast<size_t>(centre)], static_cast<uint8_t>(TruthClass::NoReturn));
}

TEST(Simulator, IntrinsicBiasTableIsBoundedSmoothPlusRandomAndPerSerial) {
  const auto a = intrinsicBiasTable(7, 541, 0.03), b = intrinsicBiasTable(7, 541, 0.03),
             c = intrinsicBiasTable(8, 541, 0.03);
  ASSERT_EQ(a.size(), 541u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  double peak = 0.0, mean_abs_step = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    peak = std::max(peak, std::abs(a[i]));
    if (i > 0) mean_abs_step += std::abs(a[i] - a[i - 1]) / (a.size() - 1);
  }
  EXPECT_LE(peak, 0.03);
  EXPECT_GT(peak, 0.01);
  EXPECT_GT(mean_abs_step, 0.001);  // a random part, not only a smooth curve
}

TEST(Simulator, StaticFloorRangesCarryTheTrueBias) {
  const Scene s = flatFloorScene("lms111", 0.8, 0.96, kSeconds, 11);
  Simulator sim(s, 5);
  const int n = sim.sensor().beamCount();
  std::vector<double> sum(static_cast<size_t>(n), 0.0);
  std::vector<int> count(static_cast<size_t>(n), 0);
  SimulatedFrame f;
  while (sim.next(f)) {
    for (int i = 0; i < n; ++i) {
      const auto si = static_cast<size_t>(i);
      if (f.truth.cls[si] == static_cast<uint8_t>(TruthClass::NoReturn) || f.truth.mixed[si]) continue;
      EXPECT_EQ(f.truth.cls[si], static_cast<uint8_t>(TruthClass::Traversable));
      EXPECT_NEAR(f.truth.height[si], 0.0f, 1e-6f);
      sum[si] += f.scan.ranges[si] - f.truth.true_range[si];
      ++count[si];
    }
  }
  const double sigma = sim.sensor().rangeNoiseSigma();
  int floor_beams = 0;
  for (int i = 0; i < n; ++i) {
    const auto si = static_cast<size_t>(i);
    if (count[si] < 20) continue;
    ++floor_beams;
    EXPECT_NEAR(sum[si] / count[si], sim.trueRangeBias()[si], 5.0 * sigma / std::sqrt(count[si]))
        << "beam " << i;
  }
  EXPECT_GT(floor_beams, 150);
}

TEST(Simulator, OneCentimetreBoxIsHitByTheBeamsTheGeometryPredicts) {
  // URG-04LX tilted 70 deg at 0.6 m driving at 0.5 m/s toward a 10 x 10 x 1 cm box. A planar lidar pitched by
  // theta meets the plane z = c along the line x = x_m + (h - c) / tan(theta), y = (h - c) tan(phi) /
  // sin(theta), whatever the beam angle phi; each beam fires at its own time, so the robot has moved on by
  // then.
  const double h = 0.6, theta = 70.0 * M_PI / 180.0, v = 0.5, c = 0.01;
  const double bx = 2.0237, by = 0.1, half = 0.05;  // the front edge falls between two scans' sweep lines
  Scene s = flatFloorScene("urg04lx", h, theta, 0.0, 9);
  s.path.back().x = 3.0;
  s.path.back().speed = v;
  s.path.front().wait = 0.0;
  s.duration = 0.0;
  s.sensor.mixed_pixel_probability = 0.0;
  SceneObstacle box;
  box.type = "box";
  box.x = bx;
  box.y = by;
  box.length = box.width = 2 * half;
  box.height = c;
  box.material = "floor";
  s.obstacles.push_back(box);
  s.robot.max_step_up = s.robot.max_step_down = 0.005;
  Simulator sim(s, 1);
  const SensorModel& sensor = sim.sensor();
  const double xm = sensor.mount().x, dt = s.sensor.time_increment, period = 1.0 / sensor.rateHz();
  int expected = 0, got = 0, mismatch_moving = 0, mismatch_static = 0;
  SimulatedFrame f;
  int64_t k = 0;
  while (sim.next(f)) {
    for (int i = 0; i < sensor.beamCount(); ++i) {
      const double phi = sensor.angles()[static_cast<size_t>(i)];
      if (std::cos(phi) <= 0.0) continue;
      const double y = (h - c) * std::tan(phi) / std::sin(theta);
      const double reach = xm + (h - c) / std::tan(theta);
      const double x_moving = v * (k * period + i * dt) + reach;
      const double x_static = v * (k * period) + reach;
      const bool in_y = std::abs(y - by) <= half;
      const bool predicted = in_y && std::abs(x_moving - bx) <= half;
      const bool predicted_static = in_y && std::abs(x_static - bx) <= half;
      const bool on_top = f.truth.piece[static_cast<size_t>(i)] == 0 && !f.truth.face[static_cast<size_t>(i)];
      expected += predicted;
      mismatch_moving += predicted != on_top;
      mismatch_static += predicted_static != on_top;
      if (on_top) {
        ++got;
        EXPECT_NEAR(f.truth.hit[static_cast<size_t>(i)].z(), c, 1e-5);
        EXPECT_EQ(f.truth.cls[static_cast<size_t>(i)], static_cast<uint8_t>(TruthClass::Obstacle));
      }
    }
    ++k;
  }
  EXPECT_GT(expected, 20);
  EXPECT_NEAR(got, expected, 2);
  EXPECT_LE(mismatch_moving, 2);
  // The sweep timing matters: a prediction that ignores it gets whole scans wrong here.
  EXPECT_GT(mismatch_static, 20);
}

TEST(Simulator, TruthHitsLieOnTheSceneSurface) {
  Scene s = scene("outdoor_campus");
  s.duration = kSeconds;
  Simulator sim(s, 2);
  SimulatedFrame f;
  int tops = 0;
  while (sim.next(f)) {
    for (size_t i = 0; i < f.truth.cls.size(); ++i) {
      if (f.truth.piece[i] == -2 || f.truth.face[i]) continue;
      const Eigen::Vector3f& p = f.truth.hit[i];
      EXPECT_LT(std::abs(p.z() - sim.geometry().visibleHeight(p.x(), p.y())), 1e-3);
      EXPECT_NEAR(f.truth.height[i], p.z() - sim.geometry().terrainHeight(p.x(), p.y()), 1e-4);
      ++tops;
    }
  }
  EXPECT_GT(tops, 1000);
}

TEST(Simulator, OdometryDriftsAndTheImuSeesVibration) {
  Scene s = scene("outdoor_campus");
  s.duration = 8.0;
  Simulator sim(s, 2);
  SimulatedFrame f;
  double max_pitch = 0.0, last_err = 0.0;
  while (sim.next(f)) {
    const auto& q = f.imu.orientation;
    const double pitch = std::asin(std::clamp(2.0 * (q[3] * q[1] - q[2] * q[0]), -1.0, 1.0));
    max_pitch = std::max(max_pitch, std::abs(pitch - std::atan(0.01) * 0.0));
    last_err = std::hypot(f.odom.position[0] - f.true_pose.x, f.odom.position[1] - f.true_pose.y);
    EXPECT_LE(f.odom.linear_velocity[0], 1.2 * 1.05);
  }
  EXPECT_GT(max_pitch, 0.003);  // vibration while driving
  EXPECT_GT(last_err, 0.01);    // 2 % scale error over metres of driving
  EXPECT_LT(last_err, 1.0);
}

}  // namespace
}  // namespace tread
