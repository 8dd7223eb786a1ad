#include "tread/calib/FloorCalibrator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "tread/calib/BeamBiasFilter.hpp"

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

}  // namespace

Expected<FloorCalibrationReport> FloorCalibrator::calibrate(std::span<const BinnedScan> scans) const {
  const StaticSegment all{0, scans.size(), scans.empty() ? 0 : scans.front().stamp_ns,
                          scans.empty() ? 0 : scans.back().stamp_ns};
  return calibrate(scans, std::span<const StaticSegment>(&all, 1));
}

Expected<FloorCalibrationReport> FloorCalibrator::calibrate(std::span<const BinnedScan> scans,
                                                            std::span<const StaticSegment> segments) const {
  const SensorModel& sensor = *sensor_;
  const int n = sensor.beamCount();
  const auto nz = static_cast<size_t>(n);
  const MountPose nominal = sensor.mount();
  const MountFitter fitter(sensor);

  // Pass 1: per-bin range statistics over the static scans.
  std::vector<BinStats> stats(nz);
  int64_t used_scans = 0;
  auto forEachScan = [&](auto&& fn) {
    for (const auto& seg : segments)
      for (size_t k = seg.begin; k < seg.end && k < scans.size(); ++k) fn(scans[k]);
  };
  forEachScan([&](const BinnedScan& s) {
    if (s.validCount() == 0) return;
    ++used_scans;
    const int m = std::min(n, s.size());
    for (int i = 0; i < m; ++i)
      if (s.valid(i)) stats[static_cast<size_t>(i)].add(s.range[static_cast<size_t>(i)]);
  });
  if (used_scans < 2)
    return Status::badInput("only " + std::to_string(used_scans) +
                            " static scans with data, need at least 2");

  FloorCalibrationReport rep;
  rep.preset_noise_sigma = sensor.rangeNoiseSigma();
  rep.floor.assign(nz, 0);
  rep.height_before.assign(nz, kNaN);
  rep.height_after.assign(nz, kNaN);

  // Candidate floor beams: pointing down under the nominal mount, floor within range, valid often enough.
  std::vector<uint8_t> candidate(nz, 0);
  std::vector<double> mean_range(nz, kNaN);
  int candidates = 0;
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<size_t>(i);
    const double dz = fitter.directionZ(i, nominal);
    if (stats[ii].n > 0) {
      mean_range[ii] = stats[ii].mean;
      rep.height_before[ii] = nominal.z + stats[ii].mean * dz;
    }
    if (dz > -options_.min_down) continue;
    if (-nominal.z / dz > sensor.rangeMax()) continue;
    if (static_cast<double>(stats[ii].n) < options_.min_valid_fraction * static_cast<double>(used_scans))
      continue;
    candidate[ii] = 1;
    ++candidates;
  }
  if (candidates < 3) {
    std::ostringstream m;
    m << "only " << candidates << " beams see the floor often enough with the nominal mount (pitch "
      << nominal.pitch * 180.0 / std::numbers::pi << " deg, height " << nominal.z
      << " m): is the sensor tilted toward a flat floor?";
    return Status::badInput(m.str());
  }

  // Range noise from the data: the median per-beam spread over the floor beams (robust to a few moving
  // things).
  std::vector<double> spreads;
  for (int i = 0; i < n; ++i)
    if (candidate[static_cast<size_t>(i)])
      spreads.push_back(std::sqrt(stats[static_cast<size_t>(i)].variance()));
  double sigma = median(spreads);
  if (!(sigma > 0.0)) sigma = sensor.rangeNoiseSigma();
  const double noise_sigma = options_.estimate_noise ? sigma : sensor.rangeNoiseSigma();

  // Gate 1: beams whose range spreads far more than the noise see something moving (a person, a door).
  std::vector<uint8_t> use = candidate;
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<size_t>(i);
    if (use[ii] && std::sqrt(stats[ii].variance()) > options_.range_std_sigmas * sigma) {
      use[ii] = 0;
      rep.rejected.push_back(i);
      ++rep.rejected_by_spread;
    }
  }

  // Robust pass from the nominal mount, then gate 2: beams whose height is far off the fitted floor are not
  // floor.
  MountFitOptions fo;
  fo.robust_scale = options_.robust_scale;
  auto robust = fitter.fit(mean_range, use, nominal, fo);
  if (!robust) return robust.status();
  std::vector<double> heights;
  for (int i = 0; i < n; ++i)
    if (use[static_cast<size_t>(i)])
      heights.push_back(robust->mount.z +
                        mean_range[static_cast<size_t>(i)] * fitter.directionZ(i, robust->mount));
  const double med = median(heights);
  std::vector<double> dev;
  for (double h : heights) dev.push_back(std::abs(h - med));
  const double gate = std::max(options_.min_gate, options_.gate_sigmas * kMadToSigma * median(dev));
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<size_t>(i);
    if (!use[ii]) continue;
    const double dzr = fitter.directionZ(i, robust->mount);
    const double h = robust->mount.z + mean_range[ii] * dzr;
    // The range test is for steep beams; at grazing beams tiny mount differences are large ranges, so it
    // needs a height error of a third of the gate as well.
    const bool implausible =
        std::abs(h / dzr) > options_.max_range_bias && std::abs(h - med) > options_.min_gate / 3;
    if (std::abs(h - med) > gate || implausible) {
      use[ii] = 0;
      rep.rejected.push_back(i);
    }
  }
  std::sort(rep.rejected.begin(), rep.rejected.end());
  if (static_cast<double>(rep.rejected.size()) > options_.refuse_rejected_fraction * candidates) {
    std::ostringstream m;
    m << "only " << candidates - static_cast<int>(rep.rejected.size()) << " of the " << candidates
      << " beams that should see the floor with the nominal mount do (" << rep.rejected_by_spread
      << " see motion): the floor is not flat and clear, or the nominal mount (pitch "
      << nominal.pitch * 180.0 / std::numbers::pi << " deg, height " << nominal.z << " m) is wrong";
    return Status::badInput(m.str());
  }

  // Final least-squares pass over the floor beams; its covariance is scaled by the noise of a per-beam mean
  // height.
  double mean_var = 0.0;
  int floor_beams = 0;
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<size_t>(i);
    if (!use[ii]) continue;
    const double dz = fitter.directionZ(i, robust->mount);
    mean_var += noise_sigma * noise_sigma * dz * dz / static_cast<double>(stats[ii].n);
    ++floor_beams;
  }
  fo.robust_scale = 0.0;
  fo.residual_sigma = floor_beams > 0 ? std::sqrt(mean_var / floor_beams) : 0.0;
  auto fit = fitter.fit(mean_range, use, robust->mount, fo);
  if (!fit) return fit.status();
  rep.fit = *fit;
  const MountPose& mount = fit->mount;

  // Pass 2: one Kalman filter per floor beam on the height each hit gives with the fitted mount (Eqs. 1-2).
  std::vector<double> dz(nz, 0.0);
  for (int i = 0; i < n; ++i) dz[static_cast<size_t>(i)] = fitter.directionZ(i, mount);
  BeamBiasFilter filter(n, options_.prior_variance);
  forEachScan([&](const BinnedScan& s) {
    const int m = std::min(n, s.size());
    for (int i = 0; i < m; ++i) {
      const auto ii = static_cast<size_t>(i);
      if (!use[ii] || !s.valid(i)) continue;
      const double sh = noise_sigma * dz[ii];
      filter.update(i, mount.z + s.range[ii] * dz[ii], sh * sh);
    }
  });

  SensorCalibration& c = rep.calibration;
  c.sensor_id = sensor.id();
  c.preset = sensor.presetName();
  c.beam_count = n;
  c.angle_min = sensor.angleMin();
  c.angle_increment = sensor.angleIncrement();
  c.mount = mount;
  c.held = fit->held;
  c.pitch_sigma = fit->pitch_sigma;
  c.roll_sigma = fit->roll_sigma;
  c.height_over_sin_tilt_sigma = fit->height_over_sin_tilt_sigma;
  c.dtilt_dh = fit->dtilt_dh;
  c.range_bias.assign(nz, 0.0);
  c.range_bias_variance.assign(nz, 0.0);
  c.noise_sigma = noise_sigma;
  c.scans_used = used_scans;
  double ss_before = 0.0, ss_after = 0.0, ss_mount = 0.0, var_h = 0.0;
  int64_t hits = 0;
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<size_t>(i);
    if (!use[ii]) {
      c.uncalibrated.push_back(i);
      continue;
    }
    rep.floor[ii] = 1;
    // A hit that appears h_i too high measured too short a range: range_bias = measured - true = h_i / d_z (<
    // 0).
    c.range_bias[ii] = filter.height(i) / dz[ii];
    c.range_bias_variance[ii] = filter.variance(i) / (dz[ii] * dz[ii]);
    const double nb = static_cast<double>(stats[ii].n);
    const double dz0 = fitter.directionZ(i, nominal);
    const double vr = stats[ii].variance() * (nb - 1.0) / nb;  // population variance of the hits
    const double zb = rep.height_before[ii];
    ss_before += nb * (zb * zb + dz0 * dz0 * vr);
    const double za = mount.z + stats[ii].mean * dz[ii] - filter.height(i);
    rep.height_after[ii] = za;
    ss_after += nb * (za * za + dz[ii] * dz[ii] * vr);
    var_h += nb * dz[ii] * dz[ii] * vr;
    hits += stats[ii].n;
    // The range change the mount correction explains at this beam's floor hit.
    const double dl = -nominal.z / dz0 + mount.z / dz[ii];
    ss_mount += dl * dl;
  }
  c.residual_rms_before = std::sqrt(ss_before / static_cast<double>(hits));
  c.residual_rms_after = std::sqrt(ss_after / static_cast<double>(hits));
  c.height_noise_sigma = std::sqrt(var_h / static_cast<double>(hits));
  c.gauge_projection_norm = std::sqrt(ss_mount / floor_beams);
  const double ht = fit->dtilt_dh * sensor.mountHeightSigma();
  rep.pitch_sigma_with_height = std::sqrt(fit->pitch_sigma * fit->pitch_sigma + ht * ht);

  const int rejected = static_cast<int>(rep.rejected.size());
  if (rejected > options_.max_rejected_fraction * candidates) {
    std::ostringstream w;
    w << rejected << " of " << candidates << " floor beams rejected as not floor (bins "
      << binList(rep.rejected) << "; " << rep.rejected_by_spread
      << " for range spread): is the floor flat and clear?";
    rep.warnings.push_back(w.str());
  }
  return rep;
}

}  // namespace tread
