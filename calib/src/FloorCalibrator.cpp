#include "tread/calib/FloorCalibrator.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <numbers>
#include <sstream>
#include <utility>

namespace tread {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMadToSigma = 1.4826;  // sigma of a normal distribution per median absolute deviation

// Running mean and variance of one bin's ranges (Welford).
struct BinStats {
  int64_t n = 0;
  double mean = 0.0;
  double m2 = 0.0;
  void add(double x) {
    ++n;
    const double d = x - mean;
    mean += d / static_cast<double>(n);
    m2 += d * (x - mean);
  }
  double variance() const { return n > 1 ? m2 / static_cast<double>(n - 1) : 0.0; }
};

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

std::string binList(const std::vector<int>& bins) {
  std::ostringstream s;
  for (size_t k = 0; k < bins.size(); ++k) {
    size_t j = k;
    while (j + 1 < bins.size() && bins[j + 1] == bins[j] + 1) ++j;
    if (k > 0) s << ", ";
    s << bins[k];
    if (j > k) s << "-" << bins[j];
    k = j;
  }
  return s.str();
}

// Calls fn on every scan of the static segments, in order.
template <typename Fn>
void forEachStaticScan(std::span<const BinnedScan> scans, std::span<const StaticSegment> segments, Fn&& fn) {
  for (const auto& seg : segments)
    for (size_t k = seg.begin; k < seg.end && k < scans.size(); ++k) fn(scans[k]);
}

double degrees(double rad) {
  return rad * 180.0 / std::numbers::pi;
}

}  // namespace

struct FloorCalibrator::FloorBins {
  std::vector<BinStats> stats;     ///< per bin: range mean and spread over the static scans
  int64_t used_scans = 0;          ///< static scans with at least one valid bin
  std::vector<double> mean_range;  ///< per bin: the mean range, NaN without data [m]
  std::vector<uint8_t> candidate;  ///< per bin: 1 if the nominal mount says it sees the floor
  int candidates = 0;
  std::vector<uint8_t> use;  ///< per bin: 1 if a candidate passed the gates (a floor beam)
};

FloorCalibrator::FloorCalibrator(SensorModel sensor, FloorCalibrationOptions options)
    : sensor_(std::move(sensor)), fitter_(sensor_), options_(options) {}

Expected<FloorCalibrationReport> FloorCalibrator::calibrate(std::span<const BinnedScan> scans) const {
  const StaticSegment all{0, scans.size(), scans.empty() ? 0 : scans.front().stamp_ns,
                          scans.empty() ? 0 : scans.back().stamp_ns};
  return calibrate(scans, std::span<const StaticSegment>(&all, 1));
}

Expected<FloorCalibrationReport> FloorCalibrator::calibrate(std::span<const BinnedScan> scans,
                                                            std::span<const StaticSegment> segments) const {
  if (auto measured = sensorAtMeasuredAngles(scans, segments))
    return FloorCalibrator(std::move(*measured), options_).calibrateAtTableAngles(scans, segments);
  return calibrateAtTableAngles(scans, segments);
}

std::optional<SensorModel> FloorCalibrator::sensorAtMeasuredAngles(
    std::span<const BinnedScan> scans, std::span<const StaticSegment> segments) const {
  const auto n = static_cast<size_t>(sensor_.beamCount());
  std::vector<double> sum(n, 0.0);
  std::vector<int64_t> count(n, 0);
  forEachStaticScan(scans, segments, [&](const BinnedScan& s) {
    if (s.angle_offset.size() != n) return;  // scans stored without their offsets
    for (size_t i = 0; i < n; ++i) {
      if (!s.valid(static_cast<int>(i))) continue;
      sum[i] += s.angle_offset[i];
      ++count[i];
    }
  });
  // Float rounding of a published table moves its angles by up to ~3e-7 rad (0.3 um at 1 m): below this the
  // table's own directions are kept, so a matching table calibrates exactly as at the table angles.
  constexpr double kOffsetThreshold = 1e-6;
  double largest = 0.0;
  for (size_t i = 0; i < n; ++i) {
    if (count[i] > 0) sum[i] /= static_cast<double>(count[i]);
    largest = std::max(largest, std::abs(sum[i]));
  }
  if (largest <= kOffsetThreshold) return std::nullopt;
  SensorModel measured = sensor_;
  measured.setDirectionOffsets(sum);
  return measured;
}

Expected<FloorCalibrationReport> FloorCalibrator::calibrateAtTableAngles(
    std::span<const BinnedScan> scans, std::span<const StaticSegment> segments) const {
  FloorBins bins;
  if (Status st = collectRangeStats(scans, segments, bins); !st.isOk()) return st;
  FloorCalibrationReport rep;
  if (Status st = selectFloorCandidates(bins, rep); !st.isOk()) return st;
  const double sigma = estimateRangeNoise(bins);
  if (Status st = refuseNoisierThanTheSensor(sigma); !st.isOk()) return st;
  const double noise_sigma = options_.estimate_noise ? sigma : sensor_.rangeNoiseSigma();
  gateMovingBeams(sigma, bins, rep);
  auto robust = fitRobustMount(bins);
  if (!robust) return robust.status();
  gateOffFloorBeams(robust->mount, bins, rep);
  if (Status st = refuseMostlyRejected(bins, rep); !st.isOk()) return st;
  auto fit = fitFinalMount(bins, robust->mount, noise_sigma);
  if (!fit) return fit.status();
  if (Status st = refuseOtherFloor(fit->mount); !st.isOk()) return st;
  rep.fit = *fit;
  const BeamBiasFilter filter = filterBeamHeights(scans, segments, bins, fit->mount, noise_sigma);

  SensorCalibration& c = rep.calibration;
  describeSensor(c);
  c.mount = fit->mount;
  c.held = fit->held;
  c.pitch_sigma = fit->pitch_sigma;
  c.roll_sigma = fit->roll_sigma;
  c.height_over_sin_tilt_sigma = fit->height_over_sin_tilt_sigma;
  c.dtilt_dh = fit->dtilt_dh;
  c.noise_sigma = noise_sigma;
  c.scans_used = bins.used_scans;
  storeBiasesAndResiduals(bins, filter, fit->mount, rep);
  // The held height is only as good as the operator's measurement: its sigma moves the tilt by dtilt_dh =
  // tan(tilt) / h per metre (doc/calibration.md, mount fit).
  const double ht = fit->dtilt_dh * sensor_.mountHeightSigma();
  rep.pitch_sigma_with_height = std::sqrt(fit->pitch_sigma * fit->pitch_sigma + ht * ht);
  warnIfNotFlat(bins, rep);
  warnIfFarFromNominalTilt(rep);
  return rep;
}

// Pass 1: per-bin range statistics over the static scans.
Status FloorCalibrator::collectRangeStats(std::span<const BinnedScan> scans,
                                          std::span<const StaticSegment> segments, FloorBins& bins) const {
  const int n = sensor_.beamCount();
  bins.stats.assign(static_cast<size_t>(n), BinStats{});
  bins.used_scans = 0;
  forEachStaticScan(scans, segments, [&](const BinnedScan& s) {
    if (s.validCount() == 0) return;
    ++bins.used_scans;
    const int m = std::min(n, s.size());
    for (int i = 0; i < m; ++i)
      if (s.valid(i)) bins.stats[static_cast<size_t>(i)].add(s.range[static_cast<size_t>(i)]);
  });
  if (bins.used_scans < 2)
    return Status::badInput("only " + std::to_string(bins.used_scans) +
                            " static scans with data, need at least 2");
  return Status::ok();
}

// Candidate floor beams: pointing down under the nominal mount, floor within range, valid often enough. Also
// sizes the report's per-bin arrays and fills the heights before calibration.
Status FloorCalibrator::selectFloorCandidates(FloorBins& bins, FloorCalibrationReport& rep) const {
  const int n = sensor_.beamCount();
  const auto nz = static_cast<size_t>(n);
  const MountPose& nominal = sensor_.mount();
  rep.preset_noise_sigma = sensor_.rangeNoiseSigma();
  rep.floor.assign(nz, 0);
  rep.height_before.assign(nz, kNaN);
  rep.height_after.assign(nz, kNaN);
  bins.candidate.assign(nz, 0);
  bins.mean_range.assign(nz, kNaN);
  bins.candidates = 0;
  int pointing_at_floor = 0;  // beams the nominal mount points at the floor within range, valid or not
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<size_t>(i);
    const BinStats& st = bins.stats[ii];
    const double dz = fitter_.directionZ(i, nominal);
    if (st.n > 0) {
      bins.mean_range[ii] = st.mean;
      rep.height_before[ii] = nominal.z + st.mean * dz;
    }
    if (dz > -options_.min_down) continue;
    if (-nominal.z / dz > sensor_.rangeMax()) continue;
    ++pointing_at_floor;
    if (static_cast<double>(st.n) < options_.min_valid_fraction * static_cast<double>(bins.used_scans))
      continue;
    bins.candidate[ii] = 1;
    ++bins.candidates;
  }
  if (bins.candidates >= 3) return Status::ok();
  std::ostringstream m;
  if (pointing_at_floor >= 3) {
    // The mount points them at the floor: what is missing is their returns.
    m << "of the " << pointing_at_floor << " beams the nominal mount points at the floor, only "
      << bins.candidates << " return a valid range in at least " << 100.0 * options_.min_valid_fraction
      << " % of the " << bins.used_scans
      << " still scans: most floor returns are missing (a dark or shiny floor, a dirty window, the robot's "
         "own body in the way, or a nominal mount that points those beams elsewhere)";
    return Status::badInput(m.str());
  }
  m << "only " << bins.candidates << " beams see the floor often enough with the nominal mount (pitch "
    << degrees(nominal.pitch) << " deg, height " << nominal.z
    << " m): is the sensor tilted toward a flat floor?";
  return Status::badInput(m.str());
}

// Range noise from the data: the median per-beam spread over the floor beams (robust to a few moving
// things); the datasheet figure if that is not positive.
double FloorCalibrator::estimateRangeNoise(const FloorBins& bins) const {
  std::vector<double> spreads;
  for (size_t i = 0; i < bins.candidate.size(); ++i)
    if (bins.candidate[i]) spreads.push_back(std::sqrt(bins.stats[i].variance()));
  const double sigma = median(spreads);
  return sigma > 0.0 ? sigma : sensor_.rangeNoiseSigma();
}

// Gate 1: beams whose range spreads far more than the noise see something moving (a person, a door).
void FloorCalibrator::gateMovingBeams(double sigma, FloorBins& bins, FloorCalibrationReport& rep) const {
  bins.use = bins.candidate;
  for (size_t i = 0; i < bins.use.size(); ++i) {
    if (bins.use[i] && std::sqrt(bins.stats[i].variance()) > options_.range_std_sigmas * sigma) {
      bins.use[i] = 0;
      rep.rejected.push_back(static_cast<int>(i));
      ++rep.rejected_by_spread;
    }
  }
}

// Robust pass from the nominal mount: a Cauchy loss keeps the beams on a wall or a person from pulling it.
Expected<MountFitResult> FloorCalibrator::fitRobustMount(const FloorBins& bins) const {
  MountFitOptions fo;
  fo.robust_scale = options_.robust_scale;
  return fitter_.fit(bins.mean_range, bins.use, sensor_.mount(), fo);
}

// Gate 2: beams whose height is far off the robustly fitted floor are not floor.
void FloorCalibrator::gateOffFloorBeams(const MountPose& robust_mount, FloorBins& bins,
                                        FloorCalibrationReport& rep) const {
  const int n = sensor_.beamCount();
  std::vector<double> heights;
  for (int i = 0; i < n; ++i)
    if (bins.use[static_cast<size_t>(i)])
      heights.push_back(robust_mount.z +
                        bins.mean_range[static_cast<size_t>(i)] * fitter_.directionZ(i, robust_mount));
  const double med = median(heights);
  std::vector<double> dev;
  for (double h : heights) dev.push_back(std::abs(h - med));
  const double gate = std::max(options_.min_gate, options_.gate_sigmas * kMadToSigma * median(dev));
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<size_t>(i);
    if (!bins.use[ii]) continue;
    const double dzr = fitter_.directionZ(i, robust_mount);
    const double h = robust_mount.z + bins.mean_range[ii] * dzr;
    // The range test is for steep beams; at grazing beams tiny mount differences are large ranges, so it
    // needs a height error of a third of the gate as well.
    const bool implausible =
        std::abs(h / dzr) > options_.max_range_bias && std::abs(h - med) > options_.min_gate / 3;
    if (std::abs(h - med) > gate || implausible) {
      bins.use[ii] = 0;
      rep.rejected.push_back(i);
    }
  }
  std::sort(rep.rejected.begin(), rep.rejected.end());
}

// More than refuse_rejected_fraction of the candidates gated out: the floor or the nominal mount is wrong.
Status FloorCalibrator::refuseMostlyRejected(const FloorBins& bins, const FloorCalibrationReport& rep) const {
  if (static_cast<double>(rep.rejected.size()) <= options_.refuse_rejected_fraction * bins.candidates)
    return Status::ok();
  const MountPose& nominal = sensor_.mount();
  std::ostringstream m;
  m << "only " << bins.candidates - static_cast<int>(rep.rejected.size()) << " of the " << bins.candidates
    << " beams that should see the floor with the nominal mount do (" << rep.rejected_by_spread
    << " see motion): the floor is not flat and clear, or the nominal mount (pitch " << degrees(nominal.pitch)
    << " deg, height " << nominal.z << " m) is wrong";
  return Status::badInput(m.str());
}

// Final least-squares pass over the floor beams; its covariance is scaled by the noise of a per-beam mean
// height, (sigma d_z)^2 / n_i averaged over the floor beams.
Expected<MountFitResult> FloorCalibrator::fitFinalMount(const FloorBins& bins, const MountPose& robust_mount,
                                                        double noise_sigma) const {
  const int n = sensor_.beamCount();
  double mean_var = 0.0;
  int floor_beams = 0;
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<size_t>(i);
    if (!bins.use[ii]) continue;
    const double dz = fitter_.directionZ(i, robust_mount);
    mean_var += noise_sigma * noise_sigma * dz * dz / static_cast<double>(bins.stats[ii].n);
    ++floor_beams;
  }
  MountFitOptions fo;
  fo.robust_scale = 0.0;
  fo.residual_sigma = floor_beams > 0 ? std::sqrt(mean_var / floor_beams) : 0.0;
  return fitter_.fit(bins.mean_range, bins.use, robust_mount, fo);
}

// Pass 2: one Kalman filter per floor beam on the height each hit gives with the fitted mount (Eqs. 1-2),
// each hit's height noise sigma |d_z|.
BeamBiasFilter FloorCalibrator::filterBeamHeights(std::span<const BinnedScan> scans,
                                                  std::span<const StaticSegment> segments,
                                                  const FloorBins& bins, const MountPose& mount,
                                                  double noise_sigma) const {
  const int n = sensor_.beamCount();
  std::vector<double> dz(static_cast<size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) dz[static_cast<size_t>(i)] = fitter_.directionZ(i, mount);
  BeamBiasFilter filter(n, options_.prior_variance);
  forEachStaticScan(scans, segments, [&](const BinnedScan& s) {
    const int m = std::min(n, s.size());
    for (int i = 0; i < m; ++i) {
      const auto ii = static_cast<size_t>(i);
      if (!bins.use[ii] || !s.valid(i)) continue;
      const double sh = noise_sigma * dz[ii];
      filter.update(i, mount.z + s.range[ii] * dz[ii], sh * sh);
    }
  });
  return filter;
}

// The sensor's identity and beam table, as CALIB.yaml records them.
void FloorCalibrator::describeSensor(SensorCalibration& c) const {
  c.sensor_id = sensor_.id();
  c.preset = sensor_.presetName();
  c.beam_count = sensor_.beamCount();
  c.angle_min = sensor_.angleMin();
  c.angle_increment = sensor_.angleIncrement();
}

// Per floor beam: the range bias and its variance from the filter, the mean height before and after, and
// the RMS floor residuals over all hits before and after calibration.
void FloorCalibrator::storeBiasesAndResiduals(const FloorBins& bins, const BeamBiasFilter& filter,
                                              const MountPose& mount, FloorCalibrationReport& rep) const {
  const int n = sensor_.beamCount();
  const auto nz = static_cast<size_t>(n);
  const MountPose& nominal = sensor_.mount();
  SensorCalibration& c = rep.calibration;
  c.range_bias.assign(nz, 0.0);
  c.range_bias_variance.assign(nz, 0.0);
  double ss_before = 0.0, ss_after = 0.0, ss_mount = 0.0, var_h = 0.0;
  int64_t hits = 0;
  int floor_beams = 0;
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<size_t>(i);
    if (!bins.use[ii]) {
      c.uncalibrated.push_back(i);
      continue;
    }
    rep.floor[ii] = 1;
    ++floor_beams;
    const BinStats& st = bins.stats[ii];
    const double dz = fitter_.directionZ(i, mount);
    // A hit that appears h_i too high measured too short a range: range_bias = measured - true = h_i / d_z (<
    // 0).
    c.range_bias[ii] = filter.height(i) / dz;
    c.range_bias_variance[ii] = filter.variance(i) / (dz * dz);
    const double nb = static_cast<double>(st.n);
    const double dz0 = fitter_.directionZ(i, nominal);
    const double vr = st.variance() * (nb - 1.0) / nb;  // population variance of the hits
    // Sum of squared hit heights of the bin: n (mean^2 + d_z^2 var(range)).
    const double zb = rep.height_before[ii];
    ss_before += nb * (zb * zb + dz0 * dz0 * vr);
    const double za = mount.z + st.mean * dz - filter.height(i);
    rep.height_after[ii] = za;
    ss_after += nb * (za * za + dz * dz * vr);
    var_h += nb * dz * dz * vr;
    hits += st.n;
    // The range change the mount correction explains at this beam's floor hit.
    const double dl = -nominal.z / dz0 + mount.z / dz;
    ss_mount += dl * dl;
  }
  c.residual_rms_before = std::sqrt(ss_before / static_cast<double>(hits));
  c.residual_rms_after = std::sqrt(ss_after / static_cast<double>(hits));
  c.height_noise_sigma = std::sqrt(var_h / static_cast<double>(hits));
  c.gauge_projection_norm = std::sqrt(ss_mount / floor_beams);
}

// More than max_rejected_fraction of the floor beams gated out: calibrated, but warn that the floor may not
// be flat and clear.
void FloorCalibrator::warnIfNotFlat(const FloorBins& bins, FloorCalibrationReport& rep) const {
  const int rejected = static_cast<int>(rep.rejected.size());
  if (rejected <= options_.max_rejected_fraction * bins.candidates) return;
  std::ostringstream w;
  w << rejected << " of " << bins.candidates << " floor beams rejected as not floor (bins "
    << binList(rep.rejected) << "; " << rep.rejected_by_spread
    << " for range spread): is the floor flat and clear?";
  rep.warnings.push_back(w.str());
}

// The still scans of one place on one floor spread by the sensor's noise; far more is two places pooled (a
// robot that stopped twice) or motion the still-stretch finder could not see.
Status FloorCalibrator::refuseNoisierThanTheSensor(double sigma) const {
  const double datasheet = sensor_.rangeNoiseSigma();
  if (!(datasheet > 0.0) || !(sigma > options_.max_noise_ratio * datasheet)) return Status::ok();
  std::ostringstream m;
  m << std::fixed << std::setprecision(1) << "the floor beams' ranges spread " << 1e3 * sigma
    << " mm over the still scans (median per beam), " << sigma / datasheet << " times the sensor's "
    << 1e3 * datasheet
    << " mm: the robot moved, or still stretches of different places were pooled; record "
       "one still stretch on one flat floor (--min-static sets the shortest stretch that counts)";
  return Status::badInput(m.str());
}

// With h held the floor fixes h / sin(tilt): a tilt far from the nominal one that also moves the floor ahead,
// L = h / sin(tilt), further than any plausible common range offset is another floor.
Status FloorCalibrator::refuseOtherFloor(const MountPose& fitted) const {
  const MountPose& nominal = sensor_.mount();
  if (!(std::abs(fitted.pitch - nominal.pitch) > options_.refuse_tilt_from_nominal)) return Status::ok();
  if (std::abs(std::sin(fitted.pitch)) < 0.1 || std::abs(std::sin(nominal.pitch)) < 0.1) return Status::ok();
  const double shift = fitted.z / std::sin(fitted.pitch) - fitted.z / std::sin(nominal.pitch);
  if (!(std::abs(shift) > options_.max_range_bias)) return Status::ok();
  std::ostringstream m;
  m << std::fixed << std::setprecision(2) << "the fitted tilt " << degrees(fitted.pitch) << " deg is "
    << degrees(std::abs(fitted.pitch - nominal.pitch)) << " deg from the nominal " << degrees(nominal.pitch)
    << " deg and puts the floor ahead " << std::setprecision(0) << 1e3 * std::abs(shift) << " mm "
    << (shift > 0.0 ? "further" : "nearer") << " than the nominal mount does, more than the "
    << 1e3 * options_.max_range_bias
    << " mm a range offset explains: the scan line sees another floor (a step down, stairs, a ramp) or the "
       "nominal mount is wrong";
  return Status::badInput(m.str());
}

// The floor fixes h / sin(tilt) (doc/calibration.md, "What a flat floor can tell"): with h held, a sensor
// that reads long by a common offset fits as a shallower tilt. A tilt far from the nominal one may be either,
// so say which offset it equals, at the floor straight ahead, L = h / sin(tilt).
void FloorCalibrator::warnIfFarFromNominalTilt(FloorCalibrationReport& rep) const {
  const MountPose& fitted = rep.calibration.mount;
  const MountPose& nominal = sensor_.mount();
  if (!(std::abs(fitted.pitch - nominal.pitch) > options_.nominal_tilt_warning)) return;
  // A mount that barely tilts down by pitch (a roll-tilted one) puts the floor far out: no offset to name.
  if (std::abs(std::sin(fitted.pitch)) < 0.1 || std::abs(std::sin(nominal.pitch)) < 0.1) return;
  const double l_fitted = fitted.z / std::sin(fitted.pitch), l_nominal = fitted.z / std::sin(nominal.pitch);
  std::ostringstream w;
  w << std::fixed << std::setprecision(2) << "the fitted tilt " << degrees(fitted.pitch) << " deg is "
    << degrees(std::abs(fitted.pitch - nominal.pitch)) << " deg from the nominal " << degrees(nominal.pitch)
    << " deg. A flat floor cannot tell that from a common range offset of " << std::setprecision(1)
    << 1e3 * (l_fitted - l_nominal) << " mm (h / sin(tilt) " << std::setprecision(4) << l_fitted
    << " m against " << l_nominal
    << " m): the floor comes out flat either way and heights above it differ by " << std::setprecision(1)
    << 100.0 * std::abs(1.0 - l_nominal / l_fitted)
    << " %, but check the mount before taking this tilt for the physical one";
  rep.warnings.push_back(w.str());
}

}  // namespace tread
