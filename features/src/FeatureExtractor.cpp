#include "tread/features/FeatureExtractor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

namespace tread {

namespace {
/// MAD to standard deviation for Gaussian data.
constexpr double kMadToSigma = 1.4826;
/// Half width of the moving average used for the arc length.
constexpr size_t kArcSmoothHalfWidth = 2;

double median(std::vector<double>& v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  double m = *mid;
  if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), mid));
  return m;
}
}  // namespace

FeatureExtractor::FeatureExtractor(int beam_count, const FeatureConfig& config)
    : cfg_(config), window_(beam_count, config.window), splitter_(config.segmentation), surface_(config.gp) {
  const auto n = static_cast<size_t>(beam_count);
  index_.reserve(n);
  pts_.reserve(n);
  s_.reserve(n);
  profile_.reserve(n);
  ground_.reserve(n);
  mean_.reserve(n);
  mean_right_.reserve(n);
  scratch_.reserve(n);
  h_.reserve(n);
  segments_.reserve(n);
}

void FeatureExtractor::configureFor(const SensorModel& sensor) {
  setFullTurn(sensor.fullTurn());
  setCone(sensor.kind() == SensorKind::Ring);
  setRangeNoiseSigma(sensor.rangeNoiseSigma());
}

void FeatureExtractor::setHyperparameters(const GpHyperparameters& hyper) {
  cfg_.gp.hyper = hyper;
  surface_.setHyperparameters(hyper);
}

bool FeatureExtractor::isGroundSegment(const LineSegment& seg, std::span<const Eigen::Vector2d> profile,
                                       const GroundSelectionConfig& cfg) {
  if (seg.count() < cfg.min_points) return false;
  const double length =
      profile[static_cast<size_t>(seg.last)].x() - profile[static_cast<size_t>(seg.first)].x();
  if (length < cfg.min_length) return false;
  if (std::abs(seg.slopeAngle()) > cfg.max_slope) return false;
  return std::abs(seg.centroid.y() - cfg.expected_height) <= cfg.height_tolerance;
}

void FeatureExtractor::compute(const BeamPoints& points, BeamFeatures& out, GpMode mode,
                               std::span<const double> vertical) {
  const int n = std::min(points.size(), window_.beamCount());
  out.reset(window_.beamCount());
  out.stamp_ns = points.stamp_ns;
  // Compact the valid beams in scan order; s is the arc length along the scan line in x-y.
  index_.clear();
  pts_.clear();
  s_.clear();
  profile_.clear();
  for (int i = 0; i < n; ++i) {
    const auto b = static_cast<size_t>(i);
    const Eigen::Vector3f& p = points.point[b];
    if (!points.valid[b] || !p.allFinite()) continue;
    index_.push_back(i);
    pts_.push_back(p.cast<double>());
    out.height[b] = p.z();
    out.point[b] = p;
  }
  const size_t m = pts_.size();
  computeArcLength();
  for (size_t j = 0; j < m; ++j) profile_.emplace_back(s_[j], pts_[j].z());
  // Local height step of every valid beam (needs no ground).
  h_.resize(m);
  step_.compute(profile_, cfg_.step.radius, period_, h_, cfg_.step.isolated);
  for (size_t j = 0; j < m; ++j) out.step[static_cast<size_t>(index_[j])] = h_[j];
  // Ground segments of the height profile.
  splitter_.segment(profile_, segments_);
  ground_.assign(m, 0);
  for (size_t j = 0; j < m; ++j) out.slope[static_cast<size_t>(index_[j])] = static_cast<float>(M_PI / 2);
  for (const LineSegment& seg : segments_) {
    // A corner point shared by two segments takes the flatter one.
    const auto sl = static_cast<float>(std::abs(seg.slopeAngle()));
    for (int j = seg.first; j <= seg.last; ++j) {
      float& o = out.slope[static_cast<size_t>(index_[static_cast<size_t>(j)])];
      o = std::min(o, sl);
    }
  }
  for (const LineSegment& seg : segments_) {
    if (!isGroundSegment(seg, profile_, cfg_.ground)) continue;
    for (int j = seg.first; j <= seg.last; ++j) ground_[static_cast<size_t>(j)] = 1;
  }
  scratch_.clear();
  for (size_t j = 0; j < m; ++j)
    if (ground_[j]) scratch_.push_back(pts_[j].z());
  out.ground_count = static_cast<int>(scratch_.size());
  bool have_r = false;
  mean_.assign(m, 0.0);
  extra_var_.clear();
  if (cfg_.gp.beam_noise && range_noise_sigma_ > 0.0 && static_cast<int>(vertical.size()) >= n)
    for (size_t j = 0; j < m; ++j)
      extra_var_.push_back(beamHeightVariance(range_noise_sigma_, vertical[static_cast<size_t>(index_[j])]));
  surface_.setExtraVariance(extra_var_);
  if (out.ground_count >= std::max(cfg_.gp.min_ground_points, 1) && fitPlane()) {
    auto predict = [&](std::vector<double>& into, int side) {
      into.assign(m, 0.0);
      return mode == GpMode::Fast ? surface_.predictFast(pts_, s_, ground_, plane_, into, side)
                                  : surface_.predictExact(pts_, s_, ground_, plane_, into, side);
    };
    if (cfg_.gp.one_sided) {
      have_r = predict(mean_, -1) && predict(mean_right_, +1);
      // Keep the side that explains the point better; a side without ground data predicts the prior, which
      // the other side then normally beats.
      if (have_r)
        for (size_t j = 0; j < m; ++j)
          if (std::abs(pts_[j].z() - mean_right_[j]) < std::abs(pts_[j].z() - mean_[j]))
            mean_[j] = mean_right_[j];
    } else {
      have_r = predict(mean_, 0);
    }
  }
  if (have_r) {
    scratch_.clear();
    for (size_t j = 0; j < m; ++j)
      if (ground_[j]) scratch_.push_back(pts_[j].z() - mean_[j]);
    const double mt = median(scratch_);
    for (double& v : scratch_) v = std::abs(v - mt);
    const double st = std::max(kMadToSigma * median(scratch_), cfg_.gp.residual_sigma_floor);
    out.residual_median = mt;
    out.residual_sigma = st;
    for (size_t j = 0; j < m; ++j) {
      const auto b = static_cast<size_t>(index_[j]);
      const double e = pts_[j].z() - mean_[j];
      const double rr = (e - mt) * (e - mt) / (st * st);  // Eq. 5
      if (!std::isfinite(rr)) continue;
      out.residual[b] = static_cast<float>(e);
      out.r[b] = static_cast<float>(rr);
      out.score[b] = static_cast<float>(std::sqrt(std::abs(e - mt) * h_[j]));
      out.valid[b] = 1;
      out.ground[b] = ground_[j];
    }
  }
  window_.evaluate(points, out.d, out.d_valid);
  for (size_t j = 0; j < m; ++j) {
    const auto b = static_cast<size_t>(index_[j]);
    if (!out.valid[b]) {
      out.reason[b] = FeatureReason::NoGround;
      out.d_valid[b] = out.d_valid[b] && std::isfinite(out.d[b]);
    } else {
      out.reason[b] = out.d_valid[b] ? FeatureReason::Ok : FeatureReason::WindowCold;
    }
    if (!std::isfinite(out.d[b])) {
      out.d[b] = 0.0f;
      out.d_valid[b] = 0;
    }
  }
  // Beams the compaction skipped (invalid range) keep reason InvalidRange and zero d.
  for (int i = 0; i < window_.beamCount(); ++i) {
    const auto b = static_cast<size_t>(i);
    if (out.reason[b] == FeatureReason::InvalidRange) {
      out.d[b] = 0.0f;
      out.d_valid[b] = 0;
    }
  }
}

bool FeatureExtractor::fitPlane() {
  // Least-squares plane through the ground points, refit once without points beyond 3 robust sigmas; a
  // degenerate layout (a straight scan line leaves the cross slope undetermined) falls back to a level plane.
  const size_t m = pts_.size();
  plane_ = Eigen::Vector3d::Zero();
  double level = 0.0;
  {
    scratch_.clear();
    for (size_t j = 0; j < m; ++j)
      if (ground_[j]) scratch_.push_back(pts_[j].z());
    level = median(scratch_);
  }
  plane_(0) = level;
  const bool use_plane =
      cfg_.gp.prior == SurfacePrior::Plane || (cfg_.gp.prior == SurfacePrior::Auto && cone_);
  if (!use_plane) return std::isfinite(level);
  double cutoff = std::numeric_limits<double>::infinity();
  for (int pass = 0; pass < 2; ++pass) {
    Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
    Eigen::Vector3d atb = Eigen::Vector3d::Zero();
    int used = 0;
    for (size_t j = 0; j < m; ++j) {
      if (!ground_[j]) continue;
      const Eigen::Vector3d& p = pts_[j];
      const double res = p.z() - (plane_(0) + plane_(1) * p.x() + plane_(2) * p.y());
      if (std::abs(res) > cutoff) continue;
      const Eigen::Vector3d a(1.0, p.x(), p.y());
      ata.noalias() += a * a.transpose();
      atb += a * p.z();
      ++used;
    }
    if (used < 3) break;
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(ata);
    // Condition check: the smallest pivot relative to the largest.
    const Eigen::Vector3d piv = ldlt.vectorD().cwiseAbs();
    if (ldlt.info() != Eigen::Success || piv.minCoeff() < 1e-9 * piv.maxCoeff()) break;
    plane_ = ldlt.solve(atb);
    scratch_.clear();
    for (size_t j = 0; j < m; ++j)
      if (ground_[j])
        scratch_.push_back(
            std::abs(pts_[j].z() - (plane_(0) + plane_(1) * pts_[j].x() + plane_(2) * pts_[j].y())));
    cutoff = 3.0 * kMadToSigma * median(scratch_) + 1e-6;
  }
  return plane_.allFinite();
}

void FeatureExtractor::computeArcLength() {
  // Arc length along a 5-point moving average of the x-y positions: summing raw steps would add the range
  // noise to every step and stretch s by ~20 % on a dense scan, shrinking the guard below one length scale.
  const size_t m = pts_.size();
  s_.assign(m, 0.0);
  Eigen::Vector2d prev = Eigen::Vector2d::Zero();
  for (size_t j = 0; j < m; ++j) {
    const size_t lo = j >= kArcSmoothHalfWidth ? j - kArcSmoothHalfWidth : 0;
    const size_t hi = std::min(m - 1, j + kArcSmoothHalfWidth);
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (size_t t = lo; t <= hi; ++t) c += pts_[t].head<2>();
    c /= static_cast<double>(hi - lo + 1);
    // A step much longer than the smoothing span is a gap: keep its raw length.
    const double raw = j > 0 ? (pts_[j].head<2>() - pts_[j - 1].head<2>()).norm() : 0.0;
    const double smooth = j > 0 ? (c - prev).norm() : 0.0;
    s_[j] = j > 0 ? s_[j - 1] + std::max(smooth, raw > cfg_.segmentation.max_gap ? raw : 0.0) : 0.0;
    prev = c;
  }
  if (full_turn_ && m > 2) {
    const double closing = (pts_[m - 1].head<2>() - pts_[0].head<2>()).norm();
    period_ = closing <= cfg_.segmentation.max_gap ? s_[m - 1] + closing : 0.0;
  } else {
    period_ = 0.0;
  }
  surface_.setCyclic(period_);
}

bool FeatureExtractor::commit(const BeamPoints& points, double travelled, std::span<const uint8_t> keep_out) {
  return window_.advance(points, travelled, keep_out);
}

void FeatureExtractor::process(const BeamPoints& points, double travelled, BeamFeatures& out, GpMode mode,
                               std::span<const double> vertical) {
  compute(points, out, mode, vertical);
  commit(points, travelled);
}

}  // namespace tread
