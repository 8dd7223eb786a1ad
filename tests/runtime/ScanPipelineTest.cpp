#include "tread/runtime/ScanPipeline.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "tread/features/FeatureExtractor.hpp"
#include "tread/io/MessageConversion.hpp"
#include "tread/sim/Scene.hpp"
#include "tread/sim/Simulator.hpp"

namespace tread {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

/// The planar sensor of the IMU tests: 101 beams from -0.5 to 0.5 rad, level at the base origin.
SensorModel levelPlanarSensor() {
  return SensorModel::planar("s", -0.5, 0.01, 101);
}

/// A scan of levelPlanarSensor() whose every beam returns 2 m.
LaserScan twoMetreScan() {
  LaserScan scan;
  scan.angle_min = -0.5f;
  scan.angle_increment = 0.01f;
  scan.range_max = 10.0f;
  scan.ranges.assign(101, 2.0f);
  return scan;
}

/// A simulated drive, frames kept in memory.
std::vector<SimulatedFrame> simulate(const Scene& scene, uint64_t seed) {
  Simulator sim(scene, seed);
  std::vector<SimulatedFrame> frames;
  SimulatedFrame f;
  while (sim.next(f)) frames.push_back(f);
  return frames;
}

/// The shipped indoor hall, cut to `duration` seconds.
Scene hallScene(double duration) {
  auto scene = loadScene(std::string(TREAD_SOURCE_DIR) + "/data/scenes/indoor_hall.yaml");
  EXPECT_TRUE(scene) << scene.status().message();
  Scene s = scene ? *scene : Scene{};
  s.duration = duration;
  return s;
}

/// Feeds one frame as a bag replay does: odometry and IMU, then the scan.
Status feed(ScanPipeline& p, const SimulatedFrame& f, ScanResult& out) {
  p.onOdometry(toOdometrySample(f.odom));
  p.onImu(toImuSample(f.imu));
  return p.onScan(f.scan, out);
}

/// A URG-04LX driving a square with turns in place at 1 rad/s (odometry exact).
Scene turningScene() {
  Scene s = flatFloorScene("urg04lx", 0.6, 70.0 * kDeg, 0.0, 7);
  s.path = {{0, 0, 0.5, 2.0}, {1.5, 0, 0.4, 0}, {1.5, 1.5, 0.4, 0}, {0, 1.5, 0.4, 0}};
  s.yaw_rate = 1.0;
  s.duration = 0.0;
  EXPECT_TRUE(validateScene(s)) << validateScene(s).message();
  return s;
}

TEST(ScanPipeline, DeskewPutsTurningBeamsWhereTheTruthHitsAre) {
  const Scene scene = turningScene();
  const auto frames = simulate(scene, 3);
  Simulator sim(scene, 3);
  // Scans in the middle of a turn in place (the neighbouring odometry messages turn too): there the
  // constant-velocity extrapolation of the pose to the scan's later beams is exact up to odometry noise.
  auto steadyTurn = [&](size_t k) {
    if (k == 0 || k + 1 >= frames.size()) return false;
    for (size_t j = k - 1; j <= k + 1; ++j)
      if (std::abs(frames[j].odom.angular_velocity[2]) < 0.5) return false;
    return true;
  };
  enum class Pick { Static, SteadyTurn, Turning };
  auto errors = [&](bool deskew, Pick pick) {
    ScanPipelineConfig cfg;
    cfg.deskew.enabled = deskew;
    cfg.compute_features = false;
    ScanPipeline p(sim.sensor(), cfg);  // the true mount and bias: what is left is the skew and the noise
    EXPECT_TRUE(p.setCalibration(sim.sensor().mount(), sim.trueRangeBias()));
    ScanResult r;
    std::vector<double> err;
    for (size_t k = 0; k < frames.size(); ++k) {
      const SimulatedFrame& f = frames[k];
      EXPECT_TRUE(feed(p, f, r));
      const bool turning = std::abs(f.odom.angular_velocity[2]) > 0.5;
      const bool still = f.odom.linear_velocity[0] == 0.0 && f.odom.angular_velocity[2] == 0.0;
      const bool take = pick == Pick::Static ? still : pick == Pick::SteadyTurn ? steadyTurn(k) : turning;
      if (!r.has_pose || !take) continue;
      for (int i = 0; i < r.size(); ++i) {
        const auto b = static_cast<size_t>(i);
        if (!r.points.valid[b] || f.truth.mixed[b] || !std::isfinite(f.truth.hit[b].x())) continue;
        err.push_back((r.point_odom[b].head<2>() - f.truth.hit[b].head<2>()).norm());
      }
    }
    std::sort(err.begin(), err.end());
    return err;
  };
  const auto q = [](const std::vector<double>& v, double p) {
    return v.empty() ? 0.0 : v[static_cast<size_t>(p * static_cast<double>(v.size() - 1))];
  };
  const auto still = errors(true, Pick::Static);
  const auto steady = errors(true, Pick::SteadyTurn), steady_raw = errors(false, Pick::SteadyTurn);
  const auto all = errors(true, Pick::Turning), all_raw = errors(false, Pick::Turning);
  ASSERT_GT(steady.size(), 2000u);
  ASSERT_GT(still.size(), 2000u);
  std::printf(
      "horizontal hit error [mm] (median / p95): standing still %.1f / %.1f (%zu beams); steady turn in "
      "place "
      "at 1 rad/s de-skewed %.1f / %.1f, not %.1f / %.1f (%zu beams); every turning scan de-skewed %.1f / "
      "%.1f, not %.1f / %.1f (%zu beams)\n",
      1e3 * q(still, 0.5), 1e3 * q(still, 0.95), still.size(), 1e3 * q(steady, 0.5), 1e3 * q(steady, 0.95),
      1e3 * q(steady_raw, 0.5), 1e3 * q(steady_raw, 0.95), steady.size(), 1e3 * q(all, 0.5),
      1e3 * q(all, 0.95), 1e3 * q(all_raw, 0.5), 1e3 * q(all_raw, 0.95), all.size());
  // Standing still, what is left is the range noise along the beam (the true mount and bias are used): a
  // de-skewed turn must come within a millimetre of it at the median and 3 mm at the 95th percentile.
  EXPECT_LT(q(steady, 0.5), q(still, 0.5) + 0.001);
  EXPECT_LT(q(steady, 0.95), q(still, 0.95) + 0.003);
  EXPECT_GT(q(steady_raw, 0.5), 0.015);  // the skew this guards against
  EXPECT_LT(q(all, 0.5), 0.5 * q(all_raw, 0.5));
}

TEST(ScanPipeline, TwoPipelinesInParallelThreadsMatchASerialRun) {
  const Scene scene = hallScene(6.0);
  const auto frames = simulate(scene, 11);
  ASSERT_GT(frames.size(), 40u);
  Simulator sim(scene, 11);
  auto runAll = [&](std::vector<ScanResult>& out) {
    ScanPipeline p(sim.sensor(), ScanPipelineConfig{});
    out.assign(frames.size(), ScanResult{});
    for (size_t k = 0; k < frames.size(); ++k) ASSERT_TRUE(feed(p, frames[k], out[k]));
  };
  std::vector<ScanResult> serial, a, b;
  runAll(serial);
  std::thread ta([&] { runAll(a); });
  std::thread tb([&] { runAll(b); });
  ta.join();
  tb.join();
  int64_t d_valid = 0;
  for (size_t k = 0; k < frames.size(); ++k) {
    for (const auto* other : {&a[k], &b[k]}) {
      ASSERT_EQ(other->stamp_ns, serial[k].stamp_ns);
      const BeamFeatures& x = serial[k].features;
      const BeamFeatures& y = other->features;
      for (int i = 0; i < x.size(); ++i) {
        const auto j = static_cast<size_t>(i);
        // Bit-identical, NaN included: compare the representations.
        ASSERT_EQ(std::memcmp(&x.d[j], &y.d[j], sizeof(float)), 0) << k << " " << i;
        ASSERT_EQ(std::memcmp(&x.r[j], &y.r[j], sizeof(float)), 0) << k << " " << i;
        ASSERT_EQ(std::memcmp(&x.score[j], &y.score[j], sizeof(float)), 0) << k << " " << i;
        ASSERT_EQ(x.valid[j], y.valid[j]);
        ASSERT_EQ(std::memcmp(serial[k].points.point[j].data(), other->points.point[j].data(), 12), 0);
      }
    }
    for (uint8_t v : serial[k].features.d_valid) d_valid += v;
  }
  EXPECT_GT(d_valid, 1000);  // the rolling window is exercised, not only single-scan features
}

TEST(ScanPipeline, HighpassImuRemovesASlopeButKeepsVibration) {
  const SensorModel sensor = levelPlanarSensor();
  LaserScan scan = twoMetreScan();
  auto heightAt = [&](ImuMode mode, double slope, double vibration) {
    ScanPipelineConfig cfg;
    cfg.imu.mode = mode;
    cfg.compute_features = false;
    ScanPipeline p(sensor, cfg);
    ScanResult r;
    // 20 s on a constant slope, then one vibration spike at the scan.
    for (int k = 0; k <= 2000; ++k) {
      ImuSample s;
      s.stamp_ns = int64_t{10'000'000} * k;
      s.attitude = Attitude{0.0, slope + (k == 2000 ? vibration : 0.0)};
      p.onImu(s);
    }
    scan.stamp_ns = int64_t{10'000'000} * 2000;
    EXPECT_TRUE(p.onScan(scan, r));
    EXPECT_EQ(r.has_attitude, mode != ImuMode::Off);
    return static_cast<double>(r.points.height[50]);  // the forward beam, 2 m ahead
  };
  // The level sensor's forward beam hits at height 0; a pitch p moves it to -2 sin(p).
  EXPECT_NEAR(heightAt(ImuMode::Raw, 0.1, 0.0), -2.0 * std::sin(0.1), 1e-5);
  EXPECT_NEAR(heightAt(ImuMode::Highpass, 0.1, 0.0), 0.0, 1e-5);  // the ramp is the support plane
  EXPECT_NEAR(heightAt(ImuMode::Highpass, 0.1, 0.02), -2.0 * std::sin(0.02), 5e-4);
  EXPECT_NEAR(heightAt(ImuMode::Off, 0.1, 0.02), 0.0, 1e-6);
}

TEST(ScanPipeline, HighpassImuKeepsTheSlopeThroughATurnOnTheSpot) {
  // 10 s facing up a 5 % slope along the world's x, then a quarter turn on the spot at 1 rad/s: the slope
  // moves from the pitch to the roll (the simulator's terrain attitude). It is the support plane throughout,
  // so every hit on it lies at height 0. The running mean turned with the gyro's yaw rate keeps it so; a
  // mean that stays put in the body frame lags the turn and passes part of it for vibration.
  const SensorModel sensor = levelPlanarSensor();
  LaserScan scan = twoMetreScan();
  const double slope = 0.05, rate = 1.0, turn_s = 0.5 * std::numbers::pi / rate;
  auto worstHeight = [&](bool gyro_reports_yaw_rate, int nan_rate_at = -1) {
    ScanPipelineConfig cfg;
    cfg.imu.mode = ImuMode::Highpass;
    cfg.compute_features = false;
    ScanPipeline p(sensor, cfg);
    const int still = 1000, turning = static_cast<int>(std::lround(turn_s * 100.0));
    for (int k = 0; k <= still + turning; ++k) {
      const double yaw = k <= still ? 0.0 : rate * 0.01 * (k - still);
      ImuSample s;
      s.stamp_ns = int64_t{10'000'000} * k;
      s.attitude = Attitude{std::atan(-slope * std::sin(yaw)), -std::atan(slope * std::cos(yaw))};
      if (k > still && gyro_reports_yaw_rate) s.angular_velocity = Eigen::Vector3d(0.0, 0.0, rate);
      if (k == nan_rate_at) s.angular_velocity.setConstant(std::numeric_limits<double>::quiet_NaN());
      p.onImu(s);
    }
    scan.stamp_ns = int64_t{10'000'000} * (still + turning);
    ScanResult r;
    EXPECT_TRUE(p.onScan(scan, r));
    double worst = 0.0;
    for (float h : r.points.height) {
      const double a = std::abs(static_cast<double>(h));
      worst = std::isfinite(a) ? std::max(worst, a) : std::numeric_limits<double>::infinity();
    }
    return worst;
  };
  EXPECT_LT(worstHeight(true), 0.001);
  EXPECT_GT(worstHeight(false), 0.02);  // what the turned mean guards against: centimetres at 2 m
  // A corrupt gyro reading turns nothing for that step and carries nothing across the sweep: the mean and the
  // attitude stay finite, mid-turn and in the newest message at the scan.
  EXPECT_LT(worstHeight(true, 1050), 0.002);
  EXPECT_LT(worstHeight(true, 1000 + static_cast<int>(std::lround(turn_s * 100.0))), 0.002);
}

TEST(ScanPipeline, TheGyroCarriesTheAttitudeAcrossTheSweep) {
  // The IMU's newest message is at the scan's first beam, pitching at 0.5 rad/s; beam k fires k * 0.1 ms
  // later, so it sees the pitch 0.5 * k * 1e-4 rad, and a level sensor's hit 2 m out at angle a drops by
  // 2 cos(a) sin(pitch). Held (gyro_propagation off), every beam sees the first beam's attitude, 0.
  const SensorModel sensor = levelPlanarSensor();
  LaserScan scan = twoMetreScan();
  scan.time_increment = 1e-4f;
  scan.stamp_ns = 1'000'000'000;
  for (bool gyro : {true, false}) {
    ScanPipelineConfig cfg;
    cfg.imu.mode = ImuMode::Raw;
    cfg.imu.gyro_propagation = gyro;
    cfg.compute_features = false;
    ScanPipeline p(sensor, cfg);
    ImuSample imu;
    imu.stamp_ns = scan.stamp_ns;
    imu.attitude = Attitude{0.0, 0.0};
    imu.angular_velocity = Eigen::Vector3d(0.0, 0.5, 0.0);
    p.onImu(imu);
    ScanResult r;
    ASSERT_TRUE(p.onScan(scan, r));
    for (int k : {0, 50, 100}) {
      const double a = -0.5 + 0.01 * k;
      const double pitch = gyro ? 0.5 * k * 1e-4 : 0.0;
      EXPECT_NEAR(r.points.height[static_cast<size_t>(k)], -2.0 * std::cos(a) * std::sin(pitch), 2e-5)
          << "beam " << k << (gyro ? " with" : " without") << " the gyro";
    }
  }
}

TEST(ScanPipeline, StaleImuIsNotUsed) {
  const SensorModel sensor = SensorModel::planar("s", -0.5, 0.01, 101);
  ScanPipelineConfig cfg;
  cfg.imu.mode = ImuMode::Raw;
  cfg.imu.max_age = 0.5;
  ScanPipeline p(sensor, cfg);
  p.onImu(ImuSample{0, Attitude{0.0, 0.2}, {}});
  LaserScan scan;
  scan.angle_min = -0.5f;
  scan.angle_increment = 0.01f;
  scan.ranges.assign(101, 2.0f);
  scan.stamp_ns = 2'000'000'000;
  ScanResult r;
  ASSERT_TRUE(p.onScan(scan, r));
  EXPECT_FALSE(r.has_attitude);
  EXPECT_EQ(p.stats().scans_without_attitude, 1);
}

TEST(ScanPipeline, FaultyOdometryAndImuMessagesAreDroppedCountedAndSaidOnce) {
  ScanPipelineConfig cfg;
  cfg.imu.mode = ImuMode::Raw;
  ScanPipeline p(levelPlanarSensor(), cfg);
  std::vector<PipelineProblem> problems;
  p.setProblemCallback([&](const PipelineProblem& q) { problems.push_back(q); });
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto odometry = [](int64_t stamp_ns, double x) {
    OdometryMessage m;
    m.stamp_ns = stamp_ns;
    m.position = {x, 0.0, 0.0};
    return m;
  };
  ImuMessage level;
  level.orientation = {0, 0, 0, 1};
  ImuMessage zeros;  // a driver without an orientation estimate
  ImuMessage nan_rate = level;
  nan_rate.angular_velocity = {nan, 0.0, 0.0};
  OdometryMessage no_rotation = odometry(300'000'000, 0.3);
  no_rotation.orientation = {0, 0, 0, 0};
  p.onOdometry(toOdometrySample(odometry(0, 0.0)));
  p.onOdometry(toOdometrySample(odometry(100'000'000, nan)));
  p.onOdometry(toOdometrySample(odometry(200'000'000, 0.2)));
  p.onOdometry(toOdometrySample(no_rotation));
  p.onOdometry(toOdometrySample(odometry(400'000'000, 0.4)));
  p.onOdometry(toOdometrySample(odometry(350'000'000, 9.0)));  // out of order
  for (int k = 0; k < 4; ++k) {
    ImuMessage m = k == 1 || k == 2 ? zeros : k == 3 ? nan_rate : level;
    m.stamp_ns = 100'000'000 * k;
    p.onImu(toImuSample(m));
  }
  const PipelineStats& st = p.stats();
  EXPECT_EQ(st.odometry_not_finite, 2);
  EXPECT_EQ(st.odometry_out_of_order, 1);
  EXPECT_EQ(st.imu_messages, 4);
  EXPECT_EQ(st.imu_without_orientation, 2);
  EXPECT_EQ(st.imu_rate_not_finite, 1);
  // The path length is that of the good poses: one NaN would have made it NaN for good.
  EXPECT_DOUBLE_EQ(p.odometry().distanceAt(400'000'000), 0.4);
  const auto said = [&](PipelineProblem::Kind kind) {
    return std::count_if(problems.begin(), problems.end(),
                         [&](const PipelineProblem& q) { return q.kind == kind; });
  };
  EXPECT_EQ(said(PipelineProblem::Kind::OdometryNotFinite), 1);
  EXPECT_EQ(said(PipelineProblem::Kind::ImuWithoutOrientation), 1);
  LaserScan scan = twoMetreScan();
  scan.stamp_ns = 350'000'000;
  ScanResult r;
  ASSERT_TRUE(p.onScan(scan, r));
  EXPECT_TRUE(r.has_attitude);
  int valid = 0;
  for (size_t i = 0; i < r.points.valid.size(); ++i)
    if (r.points.valid[i]) {
      ++valid;
      EXPECT_TRUE(r.points.point[i].allFinite()) << i;
    }
  EXPECT_EQ(valid, 101);
  // A faulty pose whose stamp also jumped back (a restarted driver's first message) restarts nothing.
  p.onOdometry(toOdometrySample(odometry(5'000'000'000, 0.5)));
  p.onOdometry(toOdometrySample(odometry(1'000'000'000, nan)));
  EXPECT_EQ(p.stats().restarts, 0);
  EXPECT_EQ(p.stats().odometry_not_finite, 3);
  EXPECT_DOUBLE_EQ(p.odometry().distanceAt(5'000'000'000), 0.5);
}

LaserScan simpleScan(int64_t stamp) {
  LaserScan s;
  s.stamp_ns = stamp;
  s.angle_min = -0.5f;
  s.angle_increment = 0.01f;
  s.ranges.assign(101, 1.0f);
  return s;
}

TEST(ScanPipeline, RepeatedStampIsBadInputOrSkippedByPolicy) {
  const SensorModel sensor = SensorModel::planar("s", -0.5, 0.01, 101);
  ScanResult r;
  {
    ScanPipeline p(sensor);
    ASSERT_TRUE(p.onScan(simpleScan(100), r));
    const Status s = p.onScan(simpleScan(100), r);
    EXPECT_EQ(s.code(), StatusCode::BadInput);
    EXPECT_NE(s.message().find("repeated scan stamp 100"), std::string::npos) << s.message();
    EXPECT_EQ(p.onScan(simpleScan(50), r).code(), StatusCode::BadInput);  // backwards
    EXPECT_TRUE(p.onScan(simpleScan(200), r));
  }
  {
    ScanPipelineConfig cfg;
    cfg.stamps.repeated = RepeatedStamp::Skip;
    ScanPipeline p(sensor, cfg);
    std::vector<PipelineProblem> problems;
    p.setProblemCallback([&](const PipelineProblem& q) { problems.push_back(q); });
    ASSERT_TRUE(p.onScan(simpleScan(100), r));
    EXPECT_FALSE(r.skipped);
    ASSERT_TRUE(p.onScan(simpleScan(100), r));
    EXPECT_TRUE(r.skipped);
    EXPECT_EQ(p.stats().skipped, 1);
    EXPECT_EQ(p.stats().scans, 1);
    ASSERT_EQ(problems.size(), 1u);
    EXPECT_EQ(problems[0].kind, PipelineProblem::Kind::RepeatedStamp);
  }
}

TEST(ScanPipeline, TimeThatJumpsBackStartsTheHistoryOverAsAColdStart) {
  // A bag played twice in a row (ros2 bag play --loop): the second pass's stamps jump back to the first's.
  const Scene scene = turningScene();
  const std::vector<SimulatedFrame> frames = simulate(scene, 3);
  ASSERT_GT(frames.size(), 40u);
  const SensorModel sensor = Simulator(scene, 3).sensor();
  ScanPipeline p(sensor);
  std::vector<PipelineProblem> problems;
  p.setProblemCallback([&](const PipelineProblem& q) { problems.push_back(q); });
  std::vector<ScanResult> first;
  ScanResult r;
  for (const SimulatedFrame& f : frames) {
    ASSERT_TRUE(feed(p, f, r));
    first.push_back(r);
  }
  EXPECT_EQ(p.stats().restarts, 0);
  ASSERT_TRUE(std::any_of(first.begin(), first.end(), [](const ScanResult& x) {
    return std::find(x.features.d_valid.begin(), x.features.d_valid.end(), 1) != x.features.d_valid.end();
  })) << "the first pass warms the d windows";
  for (size_t k = 0; k < frames.size(); ++k) {
    ASSERT_TRUE(feed(p, frames[k], r)) << "scan " << k << " of the second pass";
    // Windows, odometry track and IMU history start over: the second pass is the first one again.
    EXPECT_EQ(r.has_pose, first[k].has_pose) << k;
    EXPECT_EQ(r.travelled, first[k].travelled) << k;
    EXPECT_TRUE(r.features.d_valid == first[k].features.d_valid) << k;
    EXPECT_TRUE(r.features.d == first[k].features.d) << k;
    ASSERT_EQ(r.point_odom.size(), first[k].point_odom.size());
    for (size_t b = 0; b < r.point_odom.size(); ++b) {
      const Eigen::Vector3f &now = r.point_odom[b], &then = first[k].point_odom[b];
      EXPECT_TRUE(now == then || (now.hasNaN() && then.hasNaN())) << "scan " << k << " beam " << b;
    }
  }
  EXPECT_EQ(p.stats().restarts, 1) << "the first message of the second pass restarts once";
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].kind, PipelineProblem::Kind::TimeJumpedBack);
  EXPECT_NE(problems[0].message.find("jumped back by"), std::string::npos) << problems[0].message;

  // Off (0): the repeated-stamp policy sees the jump, as a scan that went back.
  ScanPipelineConfig off;
  off.stamps.jump_back_restart = 0.0;
  ScanPipeline q(sensor, off);
  for (const SimulatedFrame& f : frames) ASSERT_TRUE(feed(q, f, r));
  EXPECT_EQ(feed(q, frames.front(), r).code(), StatusCode::BadInput);
  EXPECT_EQ(q.stats().restarts, 0);
}

TEST(ScanPipeline, AnImuThatStartsLateGivesNoAttitudeToTheScansLongBefore) {
  const SensorModel sensor = SensorModel::planar("s", -0.5, 0.01, 101);
  ScanPipelineConfig cfg;
  cfg.imu.mode = ImuMode::Raw;
  cfg.imu.max_age = 0.5;
  cfg.stamps.repeated = RepeatedStamp::Skip;
  ScanPipeline p(sensor, cfg);
  p.onImu(ImuSample{3'000'000'000, Attitude{0.0, 0.2}, {}});
  ScanResult r;
  ASSERT_TRUE(p.onScan(simpleScan(1'000'000'000), r));
  EXPECT_FALSE(r.has_attitude) << "2 s before the first IMU message";
  ASSERT_TRUE(p.onScan(simpleScan(2'700'000'000), r));
  EXPECT_TRUE(r.has_attitude) << "0.3 s before it: within max_age";
}

TEST(ScanPipeline, ZeroStampTakesTheLogTimeAndLatencyIsRemoved) {
  const SensorModel sensor = SensorModel::planar("s", -0.5, 0.01, 101);
  ScanPipelineConfig cfg;
  cfg.stamps.latency = 0.02;
  ScanPipeline p(sensor, cfg);
  int reports = 0;
  p.setProblemCallback(
      [&](const PipelineProblem& q) { reports += q.kind == PipelineProblem::Kind::StampFromLogTime; });
  ScanResult r;
  ASSERT_TRUE(p.onScan(simpleScan(0), r, 1'000'000'000));
  EXPECT_EQ(r.stamp_ns, 980'000'000);
  EXPECT_EQ(r.header_stamp_ns, 0);
  ASSERT_TRUE(p.onScan(simpleScan(0), r, 1'100'000'000));
  EXPECT_EQ(p.stats().stamps_from_log_time, 2);
  EXPECT_EQ(reports, 1);  // once per run
}

/// A scan of `beams` ranges of 3 m from angle_min in steps of `increment`.
LaserScan flatScan(double angle_min, double increment, int beams) {
  LaserScan scan;
  scan.angle_min = static_cast<float>(angle_min);
  scan.angle_increment = static_cast<float>(increment);
  scan.range_max = 10.0f;
  scan.ranges.assign(static_cast<size_t>(beams), 3.0f);
  return scan;
}

/// What a pipeline without features made of three copies of a scan (stamps 1, 2, 3).
struct ThreeScans {
  std::vector<PipelineProblem> problems;
  PipelineStats stats;
  ScanResult last;
};

ThreeScans replayThreeScans(const SensorModel& sensor, LaserScan scan) {
  ScanPipelineConfig cfg;
  cfg.compute_features = false;
  ScanPipeline p(sensor, cfg);
  ThreeScans out;
  p.setProblemCallback([&](const PipelineProblem& q) { out.problems.push_back(q); });
  for (int k = 1; k <= 3; ++k) {
    scan.stamp_ns = k;
    EXPECT_TRUE(p.onScan(scan, out.last));
  }
  out.stats = p.stats();
  return out;
}

TEST(ScanPipeline, BeamsOffTheBinGridAreProjectedAtTheirMeasuredAngleAndReportedOnce) {
  // The sensor YAML's table says -120 deg; the driver's real angle_min is 0.47 deg off (urg_node).
  const SensorModel sensor = SensorModel::planar("urg", -120.0 * kDeg, 0.3515625 * kDeg, 682);
  const LaserScan scan = flatScan(-2.0862, 0.3515625 * kDeg, 682);
  const ThreeScans run = replayThreeScans(sensor, scan);
  const auto& problems = run.problems;
  const ScanResult& r = run.last;
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].kind, PipelineProblem::Kind::AngleGridOffset);
  EXPECT_NE(problems[0].message.find("angle_min: -2.0862"), std::string::npos) << problems[0].message;
  EXPECT_GT(r.mean_angle_offset_bins, 0.25);
  int checked = 0;
  for (int k = 0; k < 682; ++k) {
    const double a = scan.angle_min + k * static_cast<double>(scan.angle_increment);
    const int b = sensor.binOf(a);
    if (b < 0 || !r.points.valid[static_cast<size_t>(b)]) continue;
    const auto& q = r.points.point[static_cast<size_t>(b)];
    EXPECT_NEAR(std::atan2(q.y(), q.x()), a, 1e-6);
    ++checked;
  }
  EXPECT_GT(checked, 600);
}

TEST(ScanPipeline, ATableThatDoesNotMatchTheDriversIsReportedOnceAndItsLostBeamsCounted) {
  // The RPLIDAR C1 preset (500 bins of 0.72 deg) against a driver that publishes 720 beams of 0.5 deg.
  const LaserScan scan = flatScan(0.0, 0.5 * kDeg, 720);
  const auto outsideReports = [](const ThreeScans& run) {
    return std::count_if(run.problems.begin(), run.problems.end(),
                         [](const auto& q) { return q.kind == PipelineProblem::Kind::BeamsOutsideTable; });
  };
  const ThreeScans preset = replayThreeScans(SensorModel::planar("c1", 0.0, 0.72 * kDeg, 500), scan);
  ASSERT_EQ(outsideReports(preset), 1) << "once per run";
  // At most one beam per bin: 220 of each scan's 720 find theirs taken.
  EXPECT_EQ(preset.stats.faults.unbinned, 3 * (720 - 500));
  EXPECT_NE(pipelineFaultsText(preset.stats).find("beams outside the sensor's table"), std::string::npos);
  // A matching table says nothing.
  const ThreeScans matching = replayThreeScans(SensorModel::planar("c1", 0.0, 0.5 * kDeg, 720), scan);
  EXPECT_EQ(outsideReports(matching), 0);
  EXPECT_EQ(matching.stats.faults.unbinned, 0);
}

TEST(ScanPipeline, ClockwiseScansBinAndProjectCorrectly) {
  // A driver sweeping clockwise publishes a negative angle_increment: beam k is at +0.5 - 0.01 k.
  const SensorModel sensor = SensorModel::planar("s", -0.5, 0.01, 101);
  LaserScan scan;
  scan.stamp_ns = 1;
  scan.angle_min = 0.5f;
  scan.angle_increment = -0.01f;
  scan.time_increment = 1e-4f;
  scan.range_max = 10.0f;
  for (int k = 0; k < 101; ++k) scan.ranges.push_back(1.0f + 0.01f * static_cast<float>(k));
  ScanPipeline p(sensor);
  ScanResult r;
  ASSERT_TRUE(p.onScan(scan, r));
  for (int k = 0; k < 101; ++k) {
    const int bin = 100 - k;
    const auto& q = r.points.point[static_cast<size_t>(bin)];
    ASSERT_TRUE(r.points.valid[static_cast<size_t>(bin)]);
    EXPECT_NEAR(q.head<2>().norm(), scan.ranges[static_cast<size_t>(k)], 1e-5);
    EXPECT_NEAR(std::atan2(q.y(), q.x()), 0.5 - 0.01 * k, 1e-5);
    EXPECT_NEAR(r.binned.time_offset[static_cast<size_t>(bin)], 1e-4 * k, 1e-9);  // firing order kept
  }
}

TEST(ScanPipeline, SelfMaskMarksBodyBeamsInvalidWithTheirOwnReason) {
  SensorModel sensor = SensorModel::planar("s", -0.5, 0.01, 101);
  SelfBodyMask mask;
  mask.angle_ranges = {{-0.5, -0.405}};  // bins 0-9
  mask.base_box =
      Eigen::AlignedBox3d(Eigen::Vector3d(0, -1, -1), Eigen::Vector3d(0.5, 1, 1));  // hits < 0.5 m
  sensor.setSelfMask(mask);
  LaserScan scan = simpleScan(1);
  for (int k = 90; k < 101; ++k) scan.ranges[static_cast<size_t>(k)] = 0.3f;  // the bumper
  ScanPipeline p(sensor);
  ScanResult r;
  ASSERT_TRUE(p.onScan(scan, r));
  for (int i = 0; i < 101; ++i) {
    const bool masked = i < 10 || i >= 90;
    EXPECT_EQ(r.binned.fault[static_cast<size_t>(i)] == BeamFault::SelfMask, masked) << i;
    EXPECT_EQ(r.points.valid[static_cast<size_t>(i)] == 0, masked) << i;
  }
  EXPECT_EQ(r.binned.faults.self_mask, 21);
  EXPECT_EQ(p.stats().faults.self_mask, 21);
}

TEST(ScanPipeline, TheGroundGpIsGivenEachBeamsHeightNoise) {
  // gp.beam_noise: the pipeline hands the extractor each bin's |d_z| and the sensor's range noise, so its
  // residuals equal an extractor told the same, and differ from a pipeline with the option off.
  const Scene scene = hallScene(1.0);
  const auto frames = simulate(scene, 12);
  ASSERT_GT(frames.size(), 5u);
  Simulator sim(scene, 12);
  ScanPipelineConfig on, off;
  off.features.gp.beam_noise = false;
  ASSERT_TRUE(on.features.gp.beam_noise);
  ScanPipeline p_on(sim.sensor(), on), p_off(sim.sensor(), off);
  FeatureExtractor told(sim.sensor().beamCount(), on.features);
  told.configureFor(sim.sensor());
  int compared = 0, differ = 0;
  for (const SimulatedFrame& f : frames) {
    ScanResult a, b;
    ASSERT_TRUE(feed(p_on, f, a));
    ASSERT_TRUE(feed(p_off, f, b));
    BeamFeatures direct;
    told.compute(a.points, direct, GpMode::Fast, a.vertical_component);
    for (int i = 0; i < a.features.size(); ++i) {
      const auto j = static_cast<size_t>(i);
      if (!a.features.valid[j] || !b.features.valid[j]) continue;
      ASSERT_EQ(a.features.residual[j], direct.residual[j]) << i;
      ++compared;
      differ += std::abs(a.features.residual[j] - b.features.residual[j]) > 1e-4f ? 1 : 0;
    }
  }
  EXPECT_GT(compared, 1000);
  EXPECT_GT(differ, compared / 10);
}

TEST(ScanPipeline, SensorPointsUseTheMountAndTheirOwnDirection) {
  SensorModel sensor =
      SensorModel::ring("ring", -15.0 * kDeg, -std::numbers::pi, 2 * std::numbers::pi / 360, 360);
  MountPose mount;
  mount.z = 0.68;
  sensor.setMount(mount);
  ScanPipelineConfig cfg;
  cfg.compute_features = false;
  ScanPipeline p(sensor, cfg);
  std::vector<Eigen::Vector3f> pts(360, Eigen::Vector3f::Constant(std::nanf("")));
  std::vector<uint8_t> valid(360, 0);
  pts[180] = Eigen::Vector3f(2.0f, 0.0f, -0.68f);
  valid[180] = 1;
  ScanResult r;
  ASSERT_TRUE(p.onSensorPoints(5, pts, valid, r));
  EXPECT_TRUE(r.points.valid[180]);
  EXPECT_NEAR(r.points.height[180], 0.0, 1e-6);
  EXPECT_NEAR(r.vertical_component[180], 0.68 / std::hypot(2.0, 0.68), 1e-6);
  EXPECT_EQ(r.points.valid[0], 0);
  EXPECT_EQ(p.onSensorPoints(6, std::span(pts).first(10), std::span(valid).first(10), r).code(),
            StatusCode::BadInput);
}

}  // namespace
}  // namespace tread
