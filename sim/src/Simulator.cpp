#include "tread/sim/Simulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>

#include <Eigen/Geometry>

#include "SimRandom.hpp"

namespace tread {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr double kGravity = 9.80665;
// Scans start at a fixed, wall-clock-free epoch (2023-11-14 22:13:20 UTC) so bags look like real recordings.
constexpr int64_t kEpochNs = 1'700'000'000'000'000'000;
// Vibration components: golden-ratio spaced multiples of the main frequency, so the sum never repeats
// exactly.
constexpr double kVibrationRatios[3] = {1.0, 1.618, 2.414};

double wrapAngle(double a) {
  while (a > kPi) a -= 2.0 * kPi;
  while (a < -kPi) a += 2.0 * kPi;
  return a;
}

// One straight piece of the trajectory: a wait, a turn in place or a drive at constant speed.
struct Leg {
  double t0 = 0.0, t1 = 0.0;
  double x0 = 0.0, y0 = 0.0, yaw0 = 0.0;
  double x1 = 0.0, y1 = 0.0, yaw1 = 0.0;
  double speed = 0.0;     ///< forward speed [m/s]
  double yaw_rate = 0.0;  ///< [rad/s]
};

Eigen::Quaterniond rpyQuaternion(double roll, double pitch, double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
}

}  // namespace

void BeamTruth::reset(int n) {
  const auto s = static_cast<size_t>(n);
  cls.assign(s, static_cast<uint8_t>(TruthClass::NoReturn));
  obstacle_type.assign(s, 0);
  material.assign(s, 0);
  height.assign(s, kNaN);
  hit.assign(s, Eigen::Vector3f::Constant(kNaN));
  obstacle_height.assign(s, 0.0f);
  mixed.assign(s, 0);
  piece.assign(s, -2);
  face.assign(s, 0);
  true_range.assign(s, kNaN);
}

std::vector<double> intrinsicBiasTable(uint64_t serial, int beam_count, double max_abs) {
  // A smooth part (three low-frequency harmonics across the field of view, as an amplifier's gain drift
  // would give) and an independent part per beam, scaled so |b| <= 0.9 max_abs (SVDD paper, Figs. 5-6).
  SimRandom rng(serial * 0x9E3779B97F4A7C15ull + 0x5EED);
  const int n = std::max(beam_count, 1);
  double amp[3], phase[3];
  const double freq[3] = {0.5, 1.3, 2.7};
  for (int k = 0; k < 3; ++k) {
    amp[k] = rng.uniform(-1.0, 1.0) / (k + 1);
    phase[k] = rng.uniform(0.0, 2.0 * kPi);
  }
  std::vector<double> smooth(static_cast<size_t>(n)), out(static_cast<size_t>(n));
  double peak = 1e-12;
  for (int i = 0; i < n; ++i) {
    const double u = n > 1 ? static_cast<double>(i) / (n - 1) : 0.0;
    double s = 0.0;
    for (int k = 0; k < 3; ++k) s += amp[k] * std::sin(2.0 * kPi * freq[k] * u + phase[k]);
    smooth[static_cast<size_t>(i)] = s;
    peak = std::max(peak, std::abs(s));
  }
  for (int i = 0; i < n; ++i)
    out[static_cast<size_t>(i)] =
        max_abs * (0.6 * smooth[static_cast<size_t>(i)] / peak + 0.3 * rng.uniform(-1.0, 1.0));
  out.resize(static_cast<size_t>(std::max(beam_count, 0)));
  return out;
}

struct Simulator::Impl {
  Scene scene;
  SceneGeometry geometry;
  SensorModel sensor;
  std::vector<double> intrinsic;
  std::vector<double> true_bias;
  std::vector<std::string> materials;
  std::vector<Leg> legs;
  double duration = 0.0;
  double period = 0.1;
  int64_t period_ns = 100'000'000;
  int64_t frames = 0;
  int64_t frame = 0;
  SimRandom rng;
  double vib_phase[2][3] = {};
  std::optional<RotatingLidar> lidar3d;
  int64_t clouds = 0;
  int64_t cloud = 0;
  // Odometry integration state.
  double odom_x = 0.0, odom_y = 0.0, odom_yaw = 0.0;
  PlanarPose last_true;
  bool have_last = false;
  // Per-scan scratch.
  std::vector<RayHit> hits;
  std::vector<double> cos_incidence;
  std::vector<double> measured;
  float no_return_far = 0.0f, no_return_near = 0.0f;  ///< published ranges of a no-return (resolveNoReturn)

  Impl(const Scene& s, uint64_t seed) : scene(s), geometry(scene), sensor(scene.sensor.model), rng(seed) {}

  void buildPath() {
    const auto& p = scene.path;
    double t = 0.0, x = p[0].x, y = p[0].y, yaw = scene.start_yaw;
    auto addLeg = [&](double dt, double nx, double ny, double nyaw, double speed, double rate) {
      if (dt <= 0.0) return;
      legs.push_back({t, t + dt, x, y, yaw, nx, ny, nyaw, speed, rate});
      t += dt;
      x = nx;
      y = ny;
      yaw = nyaw;
    };
    addLeg(p[0].wait, x, y, yaw, 0.0, 0.0);
    for (size_t i = 1; i < p.size(); ++i) {
      const double dx = p[i].x - x, dy = p[i].y - y, dist = std::hypot(dx, dy);
      if (dist > 1e-9) {
        const double heading = std::atan2(dy, dx);
        const double turn = wrapAngle(heading - yaw);
        const double rate = turn >= 0 ? scene.yaw_rate : -scene.yaw_rate;
        addLeg(std::abs(turn) / scene.yaw_rate, x, y, yaw + turn, 0.0, rate);
        addLeg(dist / p[i].speed, p[i].x, p[i].y, yaw, p[i].speed, 0.0);
      }
      addLeg(p[i].wait, x, y, yaw, 0.0, 0.0);
    }
    if (legs.empty()) legs.push_back({0.0, 0.0, x, y, yaw, x, y, yaw, 0.0, 0.0});
  }

  const Leg& legAt(double t) const {
    auto it = std::upper_bound(legs.begin(), legs.end(), t, [](double v, const Leg& l) { return v < l.t1; });
    if (it == legs.end()) return legs.back();
    return *it;
  }

  PlanarPose poseAt(double t) const {
    const Leg& l = legAt(t);
    PlanarPose p;
    const double span = l.t1 - l.t0;
    const double u = span > 0.0 ? std::clamp((t - l.t0) / span, 0.0, 1.0) : 1.0;
    p.x = l.x0 + u * (l.x1 - l.x0);
    p.y = l.y0 + u * (l.y1 - l.y0);
    p.yaw = wrapAngle(l.yaw0 + u * (l.yaw1 - l.yaw0));
    p.stamp_ns = kEpochNs + static_cast<int64_t>(std::llround(t * 1e9));
    return p;
  }

  double speedAt(double t) const {
    if (t > legs.back().t1) return 0.0;
    return legAt(t).speed;
  }

  // Chassis vibration (pitch, roll) and its rate at time t, scaled by the speed (none when standing).
  void vibration(double t, double& pitch, double& roll, double& pitch_rate, double& roll_rate) const {
    pitch = roll = pitch_rate = roll_rate = 0.0;
    const double v = speedAt(t);
    if (v == 0.0) return;
    const double sig[2] = {scene.vibration.pitch_sigma * v, scene.vibration.roll_sigma * v};
    double out[2] = {0, 0}, rate[2] = {0, 0};
    for (int a = 0; a < 2; ++a) {
      if (sig[a] == 0.0) continue;
      const double amp = sig[a] / std::sqrt(1.5);  // RMS of three unit sines is sqrt(3/2)
      for (int k = 0; k < 3; ++k) {
        const double w = 2.0 * kPi * scene.vibration.frequency * kVibrationRatios[k];
        out[a] += amp * std::sin(w * t + vib_phase[a][k]);
        rate[a] += amp * w * std::cos(w * t + vib_phase[a][k]);
      }
    }
    pitch = out[0];
    roll = out[1];
    pitch_rate = rate[0];
    roll_rate = rate[1];
  }

  // Base attitude on the terrain: nose up on a rising slope is negative pitch (REP 103).
  void terrainAttitude(const PlanarPose& p, double& pitch, double& roll) const {
    const Eigen::Vector2d g = geometry.terrainGradient(p.x, p.y);
    const double c = std::cos(p.yaw), s = std::sin(p.yaw);
    pitch = -std::atan(g.x() * c + g.y() * s);
    roll = std::atan(-g.x() * s + g.y() * c);
  }

  Eigen::Isometry3d sensorPose(double t, bool with_vibration) const {
    return basePose(t, with_vibration) * sensor.mount().transform();
  }

  // The base frame in the world: the path's pose on the terrain, with its pitch and roll (and vibration).
  Eigen::Isometry3d basePose(double t, bool with_vibration) const {
    const PlanarPose p = poseAt(t);
    double pitch, roll;
    terrainAttitude(p, pitch, roll);
    if (with_vibration) {
      double vp, vr, dp, dr;
      vibration(t, vp, vr, dp, dr);
      pitch += vp;
      roll += vr;
    }
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.linear() = rpyQuaternion(roll, pitch, p.yaw).toRotationMatrix();
    base.translation() = Eigen::Vector3d(p.x, p.y, geometry.terrainHeight(p.x, p.y));
    return base;
  }

  double castLimit() const { return sensor.rangeMax() + 0.5; }

  // How the real driver publishes a no-return (SceneSensor::no_return), resolved once: beyond the range
  // limit (or no echo at all) and below the minimum range.
  void resolveNoReturn() {
    const std::string& how = scene.sensor.no_return;
    const float below_min = static_cast<float>(std::min(0.5 * sensor.rangeMin(), 0.019));
    const float inf = std::numeric_limits<float>::infinity();
    no_return_far = how == "zero" ? 0.0f : inf;
    no_return_near = how == "zero" ? 0.0f : how == "below_min" ? below_min : inf;
  }

  // next() steps, in order.
  void startScan(int64_t stamp, LaserScan& scan, BeamTruth& truth);
  void castBeams(double t_scan, BeamTruth& truth);
  void recordHitTruth(int i, const RayHit& h, BeamTruth& truth) const;
  void measureRanges();
  void addMixedPixels(BeamTruth& truth);
  double depthEdgeGap(int i, double& other) const;
  void publishRanges(LaserScan& scan, BeamTruth& truth) const;
  void integrateOdometry(const PlanarPose& truth_pose);
  void fillOdometry(int64_t stamp, double t_scan, OdometryMessage& od) const;
  void fillImu(int64_t stamp, double t_scan, const PlanarPose& truth_pose, ImuMessage& imu);
};

Simulator::Simulator(const Scene& scene, uint64_t seed) {
  if (Status s = validateScene(scene); !s.isOk()) throw std::invalid_argument(s.message());
  impl_ = std::make_unique<Impl>(scene, seed);
  Impl& m = *impl_;
  m.sensor.setRangeNoiseSigma(scene.sensor.noise_sigma > 0.0 ? scene.sensor.noise_sigma
                                                             : scene.sensor.model.rangeNoiseSigma());
  m.resolveNoReturn();
  for (const auto& mat : scene.materials) m.materials.push_back(mat.name);
  m.intrinsic = intrinsicBiasTable(scene.sensor.serial, m.sensor.beamCount(), scene.sensor.intrinsic_bias);
  m.buildPath();
  const double path_time = m.legs.back().t1;
  m.duration = scene.duration > 0.0 ? scene.duration : path_time;
  const double rate = m.sensor.rateHz() > 0.0 ? m.sensor.rateHz() : 10.0;
  m.period_ns = static_cast<int64_t>(std::llround(1e9 / rate));
  m.period = m.period_ns * 1e-9;
  m.frames = static_cast<int64_t>(std::floor(m.duration / m.period + 1e-9));
  for (auto& axis : m.vib_phase)
    for (double& ph : axis) ph = m.rng.uniform(0.0, 2.0 * kPi);
  if (scene.lidar3d) {
    m.lidar3d.emplace(*scene.lidar3d, seed);
    m.clouds = static_cast<int64_t>(std::floor(m.duration / (m.lidar3d->periodNs() * 1e-9) + 1e-9));
  }
  // The bias calibration must recover: intrinsic + the floor material's terms at the start pose.
  const Eigen::Isometry3d pose = m.sensorPose(0.0, false);
  m.true_bias = m.intrinsic;
  for (int i = 0; i < m.sensor.beamCount(); ++i) {
    const Eigen::Vector3d d = pose.linear() * m.sensor.direction(i);
    const RayHit h = m.geometry.cast(pose.translation(), d, m.castLimit());
    if (!h.hit) continue;
    const SceneMaterial& mat = scene.materials[static_cast<size_t>(h.material)];
    const double cos_a = std::abs(h.normal.dot(d));
    m.true_bias[static_cast<size_t>(i)] += mat.bias_offset + mat.bias_incidence * (1.0 - cos_a);
  }
}

Simulator::~Simulator() = default;

const SensorModel& Simulator::sensor() const {
  return impl_->sensor;
}
const std::vector<double>& Simulator::trueRangeBias() const {
  return impl_->true_bias;
}
const std::vector<double>& Simulator::intrinsicRangeBias() const {
  return impl_->intrinsic;
}
int64_t Simulator::frameCount() const {
  return impl_->frames;
}
const std::vector<std::string>& Simulator::obstacleTypeNames() const {
  return SceneGeometry::obstacleTypeNames();
}
const std::vector<std::string>& Simulator::materialNames() const {
  return impl_->materials;
}
const SceneGeometry& Simulator::geometry() const {
  return impl_->geometry;
}
const Scene& Simulator::scene() const {
  return impl_->scene;
}
PlanarPose Simulator::poseAt(double t) const {
  return impl_->poseAt(t);
}
const RotatingLidar* Simulator::lidar3d() const {
  return impl_->lidar3d ? &*impl_->lidar3d : nullptr;
}
int64_t Simulator::cloudCount() const {
  return impl_->clouds;
}

bool Simulator::nextCloud(SimulatedCloud& c) {
  Impl& m = *impl_;
  if (!m.lidar3d || m.cloud >= m.clouds) return false;
  const int64_t offset_ns = m.cloud * m.lidar3d->periodNs();
  ++m.cloud;
  const double t = offset_ns * 1e-9;
  const int64_t stamp = kEpochNs + offset_ns;
  // The whole turn from the pose at its stamp: the robot moves at most 0.12 m (1.2 m/s) during a 10 Hz turn.
  const Eigen::Isometry3d pose = m.basePose(t, true) * m.scene.lidar3d->mount.transform();
  m.lidar3d->castTurn(m.geometry, m.scene, pose, stamp, c);
  c.log_time_ns = stamp + m.lidar3d->periodNs();
  c.true_pose = m.poseAt(t);
  c.true_pose.stamp_ns = stamp;
  return true;
}

bool Simulator::next(SimulatedFrame& f) {
  Impl& m = *impl_;
  if (m.frame >= m.frames) return false;
  const double t_scan = m.frame * m.period;
  const int64_t stamp = kEpochNs + m.frame * m.period_ns;
  ++m.frame;
  m.startScan(stamp, f.scan, f.truth);
  m.castBeams(t_scan, f.truth);
  m.measureRanges();
  if (m.scene.sensor.mixed_pixel_probability > 0.0) m.addMixedPixels(f.truth);
  m.publishRanges(f.scan, f.truth);
  const PlanarPose truth_pose = m.poseAt(t_scan);
  f.true_pose = truth_pose;
  f.true_pose.stamp_ns = stamp;
  m.integrateOdometry(truth_pose);
  m.fillOdometry(stamp, t_scan, f.odom);
  m.fillImu(stamp, t_scan, truth_pose, f.imu);
  return true;
}

// The scan's header (angles, timing, range limits), zeroed ranges and truth for every beam.
void Simulator::Impl::startScan(int64_t stamp, LaserScan& scan, BeamTruth& truth) {
  const SceneSensor& ss = scene.sensor;
  const int n = sensor.beamCount();
  scan.stamp_ns = stamp;
  scan.frame_id = ss.frame_id;
  scan.angle_min = static_cast<float>(sensor.angleMin());
  scan.angle_increment = static_cast<float>(sensor.angleIncrement());
  scan.angle_max = static_cast<float>(sensor.angleMin() + (n - 1) * sensor.angleIncrement());
  scan.time_increment = static_cast<float>(ss.time_increment);
  scan.scan_time = static_cast<float>(period);
  scan.range_min = static_cast<float>(sensor.rangeMin());
  scan.range_max = static_cast<float>(sensor.rangeMax());
  scan.ranges.assign(static_cast<size_t>(n), 0.0f);
  scan.intensities.assign(static_cast<size_t>(n), 0.0f);
  truth.reset(n);
  hits.resize(static_cast<size_t>(n));
  cos_incidence.assign(static_cast<size_t>(n), 1.0);
}

// Casts every beam from the sensor pose at its own firing time (the robot moves during the sweep) and
// records what it hit.
void Simulator::Impl::castBeams(double t_scan, BeamTruth& truth) {
  const int n = sensor.beamCount();
  for (int i = 0; i < n; ++i) {
    const double t = t_scan + i * scene.sensor.time_increment;
    const Eigen::Isometry3d pose = sensorPose(t, true);
    const Eigen::Vector3d d = pose.linear() * sensor.direction(i);
    RayHit& h = hits[static_cast<size_t>(i)];
    h = geometry.cast(pose.translation(), d, castLimit());
    if (!h.hit) continue;
    cos_incidence[static_cast<size_t>(i)] = std::max(std::abs(h.normal.dot(d)), 1e-3);
    recordHitTruth(i, h, truth);
  }
}

// Beam i's truth from its hit: the class for the scene's robot, what and where it hit.
void Simulator::Impl::recordHitTruth(int i, const RayHit& h, BeamTruth& truth) const {
  const auto si = static_cast<size_t>(i);
  const HitTruth ht = geometry.classify(h, scene.robot);
  truth.cls[si] = static_cast<uint8_t>(ht.obstacle ? TruthClass::Obstacle : TruthClass::Traversable);
  truth.obstacle_type[si] = static_cast<uint8_t>(ht.obstacle_type);
  truth.obstacle_height[si] = static_cast<float>(ht.obstacle_height);
  truth.material[si] = static_cast<uint8_t>(h.material);
  truth.hit[si] = h.point.cast<float>();
  truth.height[si] = static_cast<float>(h.point.z() - geometry.terrainHeight(h.point.x(), h.point.y()));
  truth.piece[si] = h.piece;
  truth.face[si] = h.face ? 1 : 0;
  truth.true_range[si] = static_cast<float>(h.t);
}

// Measured ranges: true + intrinsic bias + material bias + noise, all along the beam; -1 for a lost echo,
// +inf for no hit.
void Simulator::Impl::measureRanges() {
  const int n = sensor.beamCount();
  measured.assign(static_cast<size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    const auto si = static_cast<size_t>(i);
    const RayHit& h = hits[si];
    if (!h.hit) {
      measured[si] = std::numeric_limits<double>::infinity();
      continue;
    }
    const SceneMaterial& mat = scene.materials[static_cast<size_t>(h.material)];
    const double cos_a = cos_incidence[si];
    const double sigma = mat.noise_sigma > 0.0 ? mat.noise_sigma : sensor.rangeNoiseSigma();
    double r =
        h.t + intrinsic[si] + mat.bias_offset + mat.bias_incidence * (1.0 - cos_a) + sigma * rng.normal();
    // Surface micro-relief moves the echo along the normal: along the beam that is 1 / cos(incidence) longer.
    if (mat.roughness > 0.0) r += mat.roughness * rng.normal() / std::max(cos_a, 0.2);
    const double p_lost = mat.dropout + mat.specular * (1.0 - cos_a);
    if (rng.uniform() < p_lost) r = -1.0;  // dark or specular: no echo
    measured[si] = r;
  }
}

// Mixed pixels: a beam straddling a depth edge returns, with the scene's probability, a range between the
// two surfaces.
void Simulator::Impl::addMixedPixels(BeamTruth& truth) {
  const SceneSensor& ss = scene.sensor;
  const int n = sensor.beamCount();
  for (int i = 0; i < n; ++i) {
    const auto si = static_cast<size_t>(i);
    if (!hits[si].hit || !(measured[si] > 0.0)) continue;
    double other = 0.0;
    if (std::abs(depthEdgeGap(i, other)) <= ss.mixed_pixel_gap) continue;
    if (rng.uniform() >= ss.mixed_pixel_probability) continue;
    const double u = rng.uniform(0.1, 0.9);
    measured[si] += u * (other - hits[si].t);
    truth.mixed[si] = 1;
  }
}

// The larger range jump from beam i to a neighbour on another surface (0 if none); `other` receives that
// neighbour's true range.
double Simulator::Impl::depthEdgeGap(int i, double& other) const {
  const int n = sensor.beamCount();
  const RayHit& h = hits[static_cast<size_t>(i)];
  double best_gap = 0.0;
  for (int j : {i - 1, i + 1}) {
    if (j < 0 || j >= n || !hits[static_cast<size_t>(j)].hit) continue;
    const RayHit& hj = hits[static_cast<size_t>(j)];
    // A depth edge is a jump between two surfaces; a continuous floor seen at grazing incidence also has
    // large range steps between neighbouring beams but no edge for the footprint to straddle.
    if (hj.piece == h.piece) continue;
    const double gap = hj.t - h.t;
    if (std::abs(gap) > std::abs(best_gap)) {
      best_gap = gap;
      other = hj.t;
    }
  }
  return best_gap;
}

// The published ranges and intensities: out of range (or lost) beams become the driver's no-return value
// and NoReturn in the truth.
void Simulator::Impl::publishRanges(LaserScan& scan, BeamTruth& truth) const {
  const int n = sensor.beamCount();
  for (int i = 0; i < n; ++i) {
    const auto si = static_cast<size_t>(i);
    const double r = measured[si];
    const RayHit& h = hits[si];
    if (!h.hit || r > sensor.rangeMax()) {
      scan.ranges[si] = no_return_far;
      truth.cls[si] = static_cast<uint8_t>(TruthClass::NoReturn);
      continue;
    }
    if (r < sensor.rangeMin()) {
      scan.ranges[si] = no_return_near;
      truth.cls[si] = static_cast<uint8_t>(TruthClass::NoReturn);
      continue;
    }
    scan.ranges[si] = static_cast<float>(r);
    const SceneMaterial& mat = scene.materials[static_cast<size_t>(h.material)];
    scan.intensities[si] = static_cast<float>(std::round(1000.0 * mat.intensity * cos_incidence[si]));
  }
}

// Odometry (drifting): the body-frame increment of the true motion since the last scan, replayed with scale
// error, yaw drift and random-walk noise. The first scan starts it at the true pose.
void Simulator::Impl::integrateOdometry(const PlanarPose& truth_pose) {
  const SceneOdometry& so = scene.odometry;
  if (!have_last) {
    odom_x = truth_pose.x;
    odom_y = truth_pose.y;
    odom_yaw = truth_pose.yaw;
    have_last = true;
    last_true = truth_pose;
    return;
  }
  const double ds = std::hypot(truth_pose.x - last_true.x, truth_pose.y - last_true.y);
  const double dyaw = wrapAngle(truth_pose.yaw - last_true.yaw);
  const double c = std::cos(last_true.yaw), s = std::sin(last_true.yaw);
  const double fx = c * (truth_pose.x - last_true.x) + s * (truth_pose.y - last_true.y);
  const double fy = -s * (truth_pose.x - last_true.x) + c * (truth_pose.y - last_true.y);
  const double k = 1.0 + so.scale_error;
  const double oc = std::cos(odom_yaw), os = std::sin(odom_yaw);
  double nx = 0.0, ny = 0.0;
  if (so.noise > 0.0 && ds > 0.0) {
    nx = so.noise * std::sqrt(ds) * rng.normal();
    ny = so.noise * std::sqrt(ds) * rng.normal();
  }
  odom_x += k * (oc * fx - os * fy) + nx;
  odom_y += k * (os * fx + oc * fy) + ny;
  odom_yaw = wrapAngle(odom_yaw + dyaw + so.yaw_drift * ds);
  last_true = truth_pose;
}

// The odometry message: the integrated pose and the leg's (scaled) commanded velocity.
void Simulator::Impl::fillOdometry(int64_t stamp, double t_scan, OdometryMessage& od) const {
  const Leg& leg = legAt(t_scan);
  const bool moving = t_scan <= legs.back().t1;
  od = OdometryMessage{};
  od.stamp_ns = stamp;
  od.frame_id = "odom";
  od.child_frame_id = "base_link";
  od.position = {odom_x, odom_y, 0.0};
  const Eigen::Quaterniond oq(Eigen::AngleAxisd(odom_yaw, Eigen::Vector3d::UnitZ()));
  od.orientation = {oq.x(), oq.y(), oq.z(), oq.w()};
  od.linear_velocity = {moving ? leg.speed * (1.0 + scene.odometry.scale_error) : 0.0, 0.0, 0.0};
  od.angular_velocity = {0.0, 0.0, moving ? leg.yaw_rate : 0.0};
  for (int d = 0; d < 6; ++d) {
    od.pose_covariance[static_cast<size_t>(d * 7)] = 1e-4;
    od.twist_covariance[static_cast<size_t>(d * 7)] = 1e-4;
  }
}

// The IMU message: attitude on the terrain plus vibration and the IMU's noise (yaw from the odometry),
// vibration rates, and gravity in the body frame.
void Simulator::Impl::fillImu(int64_t stamp, double t_scan, const PlanarPose& truth_pose, ImuMessage& imu) {
  const Leg& leg = legAt(t_scan);
  const bool moving = t_scan <= legs.back().t1;
  double tp, tr, vp, vr, dp, dr;
  terrainAttitude(truth_pose, tp, tr);
  vibration(t_scan, vp, vr, dp, dr);
  const double in = scene.vibration.imu_noise;
  const double pitch = tp + vp + (in > 0.0 ? in * rng.normal() : 0.0);
  const double roll = tr + vr + (in > 0.0 ? in * rng.normal() : 0.0);
  imu = ImuMessage{};
  imu.stamp_ns = stamp;
  imu.frame_id = "base_link";
  const Eigen::Quaterniond q = rpyQuaternion(roll, pitch, odom_yaw);
  imu.orientation = {q.x(), q.y(), q.z(), q.w()};
  const double var = std::max(in * in, 1e-8);
  imu.orientation_covariance = {var, 0, 0, 0, var, 0, 0, 0, var};
  imu.angular_velocity = {dr, dp, moving ? leg.yaw_rate : 0.0};
  imu.angular_velocity_covariance = {1e-6, 0, 0, 0, 1e-6, 0, 0, 0, 1e-6};
  const Eigen::Vector3d g_body = q.toRotationMatrix().transpose() * Eigen::Vector3d(0, 0, kGravity);
  imu.linear_acceleration = {g_body.x(), g_body.y(), g_body.z()};
  imu.linear_acceleration_covariance = {1e-4, 0, 0, 0, 1e-4, 0, 0, 0, 1e-4};
}

}  // namespace tread
