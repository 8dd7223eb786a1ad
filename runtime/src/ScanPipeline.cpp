#include "tread/runtime/ScanPipeline.hpp"

#include "tread/core/NumberText.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>

namespace tread {

namespace {

constexpr int64_t kNsPerS = 1'000'000'000;
/// Attitudes kept for interpolation at beam times: a scan lasts at most a few hundred ms.
constexpr int64_t kAttitudeHistoryNs = 2 * kNsPerS;
/// Longest time the gyro carries an attitude past the newest IMU message [s]: a sweep lasts 10-100 ms.
constexpr double kMaxGyroPropagationS = 0.1;
constexpr size_t kMaxAttitudes = 4096;

int64_t secondsToNs(double s) {
  return static_cast<int64_t>(std::llround(s * 1e9));
}

/// A duration in seconds for a message, "12.5 s".
std::string formatSeconds(int64_t ns) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g s", 1e-9 * static_cast<double>(ns));
  return text;
}

Attitude lerp(const Attitude& a, const Attitude& b, double u) {
  return {a.roll + u * (b.roll - a.roll), a.pitch + u * (b.pitch - a.pitch)};
}

/// The roll and pitch of a plane fixed in the world, seen from a body that has turned by `yaw` [rad] about
/// its z axis since `a` was its attitude on that plane. To first order the plane's gradient along the body's
/// x and y axes is (-pitch, roll) (REP-103: a positive pitch lowers the nose, a positive roll raises the left
/// side), and the body's turn rotates that vector by -yaw.
Attitude planeAttitudeAfterTurn(const Attitude& a, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {a.roll * c + a.pitch * s, a.pitch * c - a.roll * s};
}

}  // namespace

std::string pipelineFaultsText(const PipelineStats& p) {
  std::ostringstream out;
  const BeamFaultCounts& f = p.faults;
  if (f.nan + f.inf + f.negative + f.below_min + f.above_max > 0)
    out << "  faulty beams (unknown): " << f.nan << " nan, " << f.inf << " inf, " << f.negative
        << " negative, " << f.below_min << " below range_min, " << f.above_max << " above range_max\n";
  if (p.unbinnable_scans > 0)
    out << "  " << p.unbinnable_scans
        << " scans refused: their angle table fits no bin grid of the sensor (no features from them)\n";
  if (f.unbinned > 0)
    out << "  beams outside the sensor's table (unbinned, or a second beam in one bin): " << f.unbinned
        << "\n";
  if (p.scans_without_pose + p.scans_without_attitude > 0)
    out << "  " << p.scans_without_pose << " scans without an odometry pose, " << p.scans_without_attitude
        << " without an IMU attitude (projected level)\n";
  if (p.imu_without_orientation + p.imu_rate_not_finite > 0)
    out << "  IMU: " << p.imu_without_orientation << " of " << p.imu_messages
        << " messages without a usable orientation (ignored), " << p.imu_rate_not_finite
        << " with a non-finite angular velocity (no rotation taken)\n";
  if (p.odometry_not_finite + p.odometry_out_of_order > 0)
    out << "  odometry: " << p.odometry_not_finite << " poses not finite, " << p.odometry_out_of_order
        << " out of order (dropped)\n";
  if (p.restarts > 0)
    out << "  " << p.restarts << " restarts (a stamp jumped back: the d windows started over)\n";
  return out.str();
}

ScanPipeline::ScanPipeline(SensorModel sensor, ScanPipelineConfig config)
    : config_(std::move(config)),
      binner_(sensor),
      projector_(sensor),
      extractor_(sensor.beamCount(), config_.features) {
  extractor_.configureFor(sensor);
  updateVerticalComponents();
  keep_out_.assign(static_cast<size_t>(sensor.beamCount()), 0);
}

Status ScanPipeline::setCalibration(const MountPose& mount, std::vector<double> range_bias) {
  if (!range_bias.empty() && static_cast<int>(range_bias.size()) != sensor().beamCount())
    return Status::badInput("calibration has " + std::to_string(range_bias.size()) +
                            " range biases, the sensor has " + std::to_string(sensor().beamCount()) +
                            " beams");
  projector_.setMount(mount);
  projector_.setRangeBias(std::move(range_bias));
  updateVerticalComponents();
  return Status::ok();
}

void ScanPipeline::updateVerticalComponents() {
  const SensorModel& s = sensor();
  vertical_.resize(static_cast<size_t>(s.beamCount()));
  for (int i = 0; i < s.beamCount(); ++i) vertical_[static_cast<size_t>(i)] = s.verticalComponent(i, mount());
}

void ScanPipeline::report(PipelineProblem::Kind kind, int64_t stamp_ns, std::string message) {
  if (problem_) problem_(PipelineProblem{kind, stamp_ns, std::move(message)});
}

void ScanPipeline::onImu(const ImuSample& imu) {
  if (config_.imu.mode == ImuMode::Off) return;
  ++stats_.imu_messages;
  if (!imu.attitude) {
    if (++stats_.imu_without_orientation == 1)
      report(PipelineProblem::Kind::ImuWithoutOrientation, imu.stamp_ns,
             "an IMU message has no usable orientation (not a unit quaternion: a driver without an estimate "
             "publishes zeros); such messages are ignored and counted");
    return;
  }
  // IMU time that steps back starts the attitude history over; past jump_back_restart (a looped log) the
  // highpass mean too.
  if (!attitudes_.empty() && imu.stamp_ns < attitudes_.back().stamp_ns) {
    if (jumpedBack(imu.stamp_ns, attitudes_.back().stamp_ns)) imu_mean_.reset();
    attitudes_.clear();
  }
  Attitude a = *imu.attitude;
  // A gyro reading that is not finite (a faulty message) is taken as no rotation, both where it turns the
  // highpass mean and where it carries the attitude across a sweep: a NaN would stay in the mean for good.
  const bool rate_finite = imu.angular_velocity.allFinite();
  if (!rate_finite) ++stats_.imu_rate_not_finite;
  const Eigen::Vector3d rate = rate_finite ? imu.angular_velocity : Eigen::Vector3d::Zero();
  if (config_.imu.mode == ImuMode::Highpass) {
    // First-order running mean with time constant tau; what is left is the fast part (vibration).
    if (!imu_mean_) {
      imu_mean_ = a;
    } else {
      const double dt = std::max(0.0, 1e-9 * static_cast<double>(imu.stamp_ns - last_imu_ns_));
      // The mean is the slope under the robot, which stays put in the world while the robot turns: turned
      // with the gyro's yaw rate, a turn on the spot on a slope does not pass for vibration (filtered in the
      // body frame, a quarter turn at 1 rad/s on a 1 % slope tilts the projection by up to about 7 mrad, 6 cm
      // at 9 m of reach). Over a gap in the IMU longer than max_age the newest rate is no measure of the
      // turn, so the turn is capped there.
      imu_mean_ = planeAttitudeAfterTurn(*imu_mean_, rate.z() * std::min(dt, config_.imu.max_age));
      const double tau = config_.imu.time_constant;
      const double w = tau > 0.0 ? 1.0 - std::exp(-dt / tau) : 1.0;
      imu_mean_->roll += w * (a.roll - imu_mean_->roll);
      imu_mean_->pitch += w * (a.pitch - imu_mean_->pitch);
    }
    last_imu_ns_ = imu.stamp_ns;
    a = Attitude{a.roll - imu_mean_->roll, a.pitch - imu_mean_->pitch};
  }
  // Small-angle Euler rates: roll' = w_x and pitch' = w_y up to tan(pitch) w_z and sin(roll) w_z, which on a
  // 4 degree slope turning at 1 rad/s move the attitude by about 1 mrad (0.07 x 1 rad/s x 15 ms) over a
  // sweep.
  attitudes_.push_back({imu.stamp_ns, a, rate.head<2>()});
  while (attitudes_.size() > kMaxAttitudes ||
         (attitudes_.size() > 1 && imu.stamp_ns - attitudes_.front().stamp_ns > kAttitudeHistoryNs))
    attitudes_.pop_front();
}

std::optional<Attitude> ScanPipeline::attitudeAt(int64_t t) const {
  if (attitudes_.empty()) return std::nullopt;
  const int64_t max_age = secondsToNs(config_.imu.max_age);
  if (t >= attitudes_.back().stamp_ns) {
    const TimedAttitude& last = attitudes_.back();
    if (t - last.stamp_ns > max_age) return std::nullopt;
    if (!config_.imu.gyro_propagation) return last.attitude;
    // Carried on with the gyro over at most one sweep's worth of time: further out a constant rate is no
    // better a guess than a constant attitude.
    const double dt = std::min(1e-9 * static_cast<double>(t - last.stamp_ns), kMaxGyroPropagationS);
    return Attitude{last.attitude.roll + last.rate.x() * dt, last.attitude.pitch + last.rate.y() * dt};
  }
  // Before the oldest attitude kept (an IMU that starts after the lidar), the same age limit as after the
  // newest: an attitude seconds away is no measurement of this scan.
  if (t <= attitudes_.front().stamp_ns)
    return attitudes_.front().stamp_ns - t > max_age ? std::nullopt
                                                     : std::optional<Attitude>(attitudes_.front().attitude);
  auto it = std::upper_bound(attitudes_.begin(), attitudes_.end(), t,
                             [](int64_t v, const TimedAttitude& a) { return v < a.stamp_ns; });
  const TimedAttitude& b = *it;
  const TimedAttitude& a = *(it - 1);
  const double span = static_cast<double>(b.stamp_ns - a.stamp_ns);
  return lerp(a.attitude, b.attitude, span > 0 ? static_cast<double>(t - a.stamp_ns) / span : 0.0);
}

bool ScanPipeline::jumpedBack(int64_t stamp_ns, int64_t newest_ns) const {
  const int64_t limit = secondsToNs(config_.stamps.jump_back_restart);
  return limit > 0 && stamp_ns < newest_ns - limit;
}

void ScanPipeline::restartHistory(int64_t stamp_ns, const std::string& what) {
  // Whatever lies past the new stamp belongs to another stretch of time: a looped bag delivers the start of
  // its next pass after the end of the last one, in any order of topics.
  extractor_.window().clear();
  last_scan_ns_.reset();
  if (!track_.empty() && jumpedBack(stamp_ns, track_.poses().back().stamp_ns)) track_ = PoseTrack();
  if (!attitudes_.empty() && jumpedBack(stamp_ns, attitudes_.back().stamp_ns)) {
    attitudes_.clear();
    imu_mean_.reset();
  }
  // Said the first time, then counted (PipelineStats::restarts): two clocks interleaved on one topic would
  // otherwise print a line per scan.
  if (++stats_.restarts == 1)
    report(PipelineProblem::Kind::TimeJumpedBack, stamp_ns,
           what +
               " (a looped log or a restarted driver): the d windows and the odometry track start over; "
               "later jumps are counted, not said");
}

void ScanPipeline::onOdometry(const OdometrySample& odometry) {
  // Checked before anything else: a faulty pose whose stamp also jumped back must not restart the history.
  if (!isFinitePose(odometry.pose)) {
    if (++stats_.odometry_not_finite == 1)
      report(PipelineProblem::Kind::OdometryNotFinite, odometry.pose.stamp_ns,
             "an odometry pose has a non-finite position or an orientation that is no unit quaternion; such "
             "poses are dropped and counted");
    return;
  }
  if (!track_.empty() && jumpedBack(odometry.pose.stamp_ns, track_.poses().back().stamp_ns)) {
    const int64_t back = track_.poses().back().stamp_ns - odometry.pose.stamp_ns;
    restartHistory(odometry.pose.stamp_ns, "odometry stamp jumped back by " + formatSeconds(back));
  }
  const int64_t out_of_order = track_.droppedOutOfOrder();
  track_.add(odometry.pose);
  if (track_.droppedOutOfOrder() > out_of_order && ++stats_.odometry_out_of_order == 1)
    report(PipelineProblem::Kind::OdometryOutOfOrder, odometry.pose.stamp_ns,
           "odometry stamp " + std::to_string(odometry.pose.stamp_ns) +
               " ns goes back in time; such poses are dropped and counted");
}

Status ScanPipeline::acceptStamp(int64_t stamp_ns, ScanResult& out) {
  out.skipped = false;
  if (last_scan_ns_ && jumpedBack(stamp_ns, *last_scan_ns_))
    restartHistory(stamp_ns, "scan stamp jumped back by " + formatSeconds(*last_scan_ns_ - stamp_ns));
  if (last_scan_ns_ && stamp_ns <= *last_scan_ns_) {
    const std::string what = stamp_ns == *last_scan_ns_
                                 ? "repeated scan stamp " + std::to_string(stamp_ns)
                                 : "scan stamp " + std::to_string(stamp_ns) + " before the previous one " +
                                       std::to_string(*last_scan_ns_);
    if (config_.stamps.repeated == RepeatedStamp::Error) return Status::badInput(what);
    out.skipped = true;
    ++stats_.skipped;
    report(PipelineProblem::Kind::RepeatedStamp, stamp_ns, what + ": scan skipped");
    return Status::ok();
  }
  last_scan_ns_ = stamp_ns;
  return Status::ok();
}

Status ScanPipeline::onScan(const LaserScan& scan, ScanResult& out, int64_t log_time_ns) {
  out.header_stamp_ns = scan.stamp_ns;
  int64_t stamp = scan.stamp_ns;
  if (stamp == 0 && config_.stamps.zero_uses_log_time && log_time_ns != 0) {
    stamp = log_time_ns;
    ++stats_.stamps_from_log_time;
    if (!log_time_reported_)
      report(PipelineProblem::Kind::StampFromLogTime, log_time_ns,
             "scans carry a zero header stamp; their log time is used instead");
    log_time_reported_ = true;
  }
  stamp -= secondsToNs(config_.stamps.latency);
  out.unbinnable = false;
  if (Status s = acceptStamp(stamp, out); !s || out.skipped) return s;
  if (Status s = binner_.bin(scan, out.binned); !s) {
    out.unbinnable = true;
    ++stats_.unbinnable_scans;
    return s;
  }
  out.stamp_ns = stamp;
  out.binned.stamp_ns = stamp;
  projector_.maskSelfBody(out.binned);

  double duration = 0.0;  // firing time of the last valid beam after the first [s]
  for (int i = 0; i < out.binned.size(); ++i)
    if (out.binned.valid(i))
      duration = std::max(duration, static_cast<double>(out.binned.time_offset[static_cast<size_t>(i)]));
  const int64_t end_ns = stamp + secondsToNs(duration);
  AttitudeSweep sweep;
  if (config_.imu.mode != ImuMode::Off) {
    sweep.start = attitudeAt(stamp);
    // Past the newest IMU message the attitude is carried on with the gyro (gyro_propagation), which is
    // linear in time, so the projector's interpolation from start to end is exact for it; otherwise it is
    // held: no sweep (and no rounding of an identical pair).
    if (duration > 0.0 && !attitudes_.empty() &&
        (config_.imu.gyro_propagation || end_ns <= attitudes_.back().stamp_ns))
      sweep.end = attitudeAt(end_ns);
    sweep.duration_s = duration;
    if (!sweep.end) sweep.duration_s = 0.0;
  }
  out.has_attitude = sweep.start.has_value();
  if (config_.imu.mode != ImuMode::Off && !out.has_attitude) ++stats_.scans_without_attitude;
  projector_.project(out.binned, sweep, out.points);
  out.points.stamp_ns = stamp;
  deskew(out, duration);
  checkAngleOffsets(scan, out);
  checkBeamsOutsideTable(scan, out);
  out.vertical_component = vertical_;
  finishScan(out);
  return Status::ok();
}

Expected<ScanResult> ScanPipeline::onScan(const LaserScan& scan, int64_t log_time_ns) {
  ScanResult r;
  if (Status s = onScan(scan, r, log_time_ns); !s) return s;
  return r;
}

void ScanPipeline::deskew(ScanResult& out, double duration_s) {
  const int n = out.points.size();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  out.point_odom.assign(static_cast<size_t>(n), Eigen::Vector3f(nan, nan, nan));
  const int64_t max_ext = secondsToNs(config_.deskew.max_extrapolation);
  const auto p0 = track_.predict(out.stamp_ns, max_ext);
  out.has_pose = p0.has_value();
  if (!p0) {
    ++stats_.scans_without_pose;
    return;
  }
  out.pose = *p0;
  const auto p1 = duration_s > 0.0 ? track_.predict(out.stamp_ns + secondsToNs(duration_s), max_ext) : p0;
  const bool sweep = config_.deskew.enabled && p1 && duration_s > 0.0;
  const Eigen::Isometry2d t0 = p0->transform();
  const Eigen::Isometry2d t0_inv = t0.inverse();
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<size_t>(i);
    if (!out.points.valid[ii]) continue;
    Eigen::Vector3f& p = out.points.point[ii];
    // Pose interpolated linearly across the scan: odometry varies smoothly over 10-100 ms.
    const double u = sweep ? std::clamp(out.binned.time_offset[ii] / duration_s, 0.0, 1.0) : 0.0;
    const Eigen::Isometry2d ti = sweep ? interpolatePose(*p0, *p1, u).transform() : t0;
    const Eigen::Vector2d odom = ti * Eigen::Vector2d(p.x(), p.y());
    out.point_odom[ii] = Eigen::Vector3f(static_cast<float>(odom.x()), static_cast<float>(odom.y()), p.z());
    if (sweep) {
      const Eigen::Vector2d base = t0_inv * odom;
      p.x() = static_cast<float>(base.x());
      p.y() = static_cast<float>(base.y());
    }
  }
}

void ScanPipeline::checkAngleOffsets(const LaserScan& scan, ScanResult& out) {
  double sum = 0.0;
  int count = 0;
  for (int i = 0; i < out.binned.size(); ++i) {
    if (!out.binned.valid(i)) continue;
    sum += std::abs(out.binned.angle_offset[static_cast<size_t>(i)]);
    ++count;
  }
  const double step = std::abs(sensor().angleIncrement());
  out.mean_angle_offset_bins = count > 0 && step > 0.0 ? sum / count / step : 0.0;
  if (angle_offset_reported_ || out.mean_angle_offset_bins <= config_.angle_offset_warning) return;
  angle_offset_reported_ = true;
  report(
      PipelineProblem::Kind::AngleGridOffset, out.stamp_ns,
      "the scans' beams lie a mean " + messageText(out.mean_angle_offset_bins) +
          " bins off the bin centres of " + sensor().id() + " (measured angle_min " +
          messageText(scan.angle_min) + " rad, angle_increment " + messageText(scan.angle_increment) +
          " rad, " + std::to_string(scan.ranges.size()) +
          " beams); beams are projected at their measured angles, but to bin them on their own grid put "
          "these lines in the sensor YAML: 'angle_min: " +
          messageText(scan.angle_min) + "', 'angle_increment: " + messageText(scan.angle_increment) +
          "', 'beam_count: " + std::to_string(scan.ranges.size()) +
          "' (or run tread sensor init); if the table varies from scan to scan (tread bag info counts the "
          "distinct angle_increment values), keep the preset: the beams are projected at their own angles");
}

void ScanPipeline::checkBeamsOutsideTable(const LaserScan& scan, const ScanResult& out) {
  // 1 %: a driver's table and the sensor's agree beam for beam, so anything more is a table that does not
  // match, not the odd beam that lands between two bins.
  constexpr double kOutsideTableWarning = 0.01;
  const auto raw = static_cast<double>(scan.ranges.size());
  const auto outside = static_cast<double>(out.binned.faults.unbinned);
  if (outside_table_reported_ || raw == 0.0 || outside <= kOutsideTableWarning * raw) return;
  outside_table_reported_ = true;
  char percent[32];
  std::snprintf(percent, sizeof percent, "%.1f", 100.0 * outside / raw);
  report(
      PipelineProblem::Kind::BeamsOutsideTable, out.stamp_ns,
      std::string(percent) + " % of a scan's " + std::to_string(scan.ranges.size()) + " beams (angle_min " +
          messageText(scan.angle_min) + " rad, angle_increment " + messageText(scan.angle_increment) +
          " rad) fit no bin of " + sensor().id() + "'s table (angle_min " + messageText(sensor().angleMin()) +
          ", angle_increment " + messageText(sensor().angleIncrement()) + ", " +
          std::to_string(sensor().beamCount()) +
          " bins): they are dropped as unbinned; give a sensor description whose table matches the driver's "
          "(tread sensor init writes one from the bag; when the table varies from scan to scan, tread bag "
          "info "
          "counts the distinct angle_increment values and sensor init refuses: keep a preset whose table "
          "covers the driver's angles)");
}

void ScanPipeline::finishScan(ScanResult& out) {
  out.travelled = track_.empty() ? 0.0 : track_.distanceAt(out.stamp_ns);
  stats_.faults += out.binned.faults;
  ++stats_.scans;
  out.has_features = config_.compute_features;
  if (!config_.compute_features) return;
  extractor_.compute(out.points, out.features, config_.gp_mode, out.vertical_component);
  out.features.stamp_ns = out.stamp_ns;
  markKeptOut(out.features);
  if (keep_out_hook_) keep_out_hook_(out, keep_out_);
  extractor_.commit(out.points, out.travelled, keep_out_);
}

void ScanPipeline::markKeptOut(const BeamFeatures& f) {
  std::fill(keep_out_.begin(), keep_out_.end(), 0);
  const double k = config_.keep_out.residual_sigmas;
  if (k <= 0.0) return;
  const auto limit = static_cast<float>(k * k);
  for (int b = 0; b < f.size(); ++b) {
    if (f.valid[b] && f.r[b] > limit) {
      keep_out_[b] = 1;
      ++stats_.kept_out;
    }
  }
}

Status ScanPipeline::onSensorPoints(int64_t stamp_ns, std::span<const Eigen::Vector3f> points,
                                    std::span<const uint8_t> valid, ScanResult& out) {
  const int n = sensor().beamCount();
  if (static_cast<int>(points.size()) != n || static_cast<int>(valid.size()) != n)
    return Status::badInput("scan line has " + std::to_string(points.size()) + " points, the sensor has " +
                            std::to_string(n) + " bins");
  out.header_stamp_ns = stamp_ns;
  if (Status s = acceptStamp(stamp_ns, out); !s || out.skipped) return s;
  out.stamp_ns = stamp_ns;
  out.binned.reset(n);
  out.binned.stamp_ns = stamp_ns;
  out.binned.raw_beam_count = n;
  out.points.reset(n);
  out.points.stamp_ns = stamp_ns;
  const std::optional<Attitude> att = config_.imu.mode != ImuMode::Off ? attitudeAt(stamp_ns) : std::nullopt;
  out.has_attitude = att.has_value();
  const Eigen::Matrix3d a = att ? att->rotation() : Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d rot = mount().rotation();
  const Eigen::Vector3d trans = mount().translation();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  out.point_odom.assign(static_cast<size_t>(n), Eigen::Vector3f(nan, nan, nan));
  out.has_pose = false;
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<size_t>(i);
    const Eigen::Vector3d q = points[ii].cast<double>();
    const double range = q.norm();
    if (!valid[ii] || !q.allFinite() || !(range > 0.0)) continue;
    out.binned.fault[ii] = BeamFault::None;
    out.binned.range[ii] = static_cast<float>(range);
    const Eigen::Vector3d p = a * (rot * q + trans);
    out.points.point[ii] = p.cast<float>();
    out.points.height[ii] = static_cast<float>(p.z());
    out.points.range[ii] = static_cast<float>(range);
    out.points.valid[ii] = 1;
  }
  // A point's own direction, not the bin's: dataset points are not on the bin centres.
  out.vertical_component = vertical_;
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<size_t>(i);
    if (!out.points.valid[ii]) continue;
    const Eigen::Vector3d q = points[ii].cast<double>();
    out.vertical_component[ii] = std::abs((rot * q).z()) / q.norm();
  }
  finishScan(out);
  return Status::ok();
}

}  // namespace tread
