#include "tread/features/GroundSurfaceGp.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

namespace tread {

namespace {
/// Relative jitter on K_uu: inducing points l/3 apart make it nearly singular.
constexpr double kJitter = 1e-8;
/// Windows between rebuilds of the sliding Gram sums from zero (bounds add/remove round-off).
constexpr int kRebuildEvery = 32;
double planeAt(const Eigen::Vector3d& plane, const Eigen::Vector3d& p) {
  return plane(0) + plane(1) * p.x() + plane(2) * p.y();
}
}  // namespace

GroundSurfaceGp::GroundSurfaceGp(const GroundGpConfig& config) : cfg_(config), exact_(config.hyper) {
  setHyperparameters(config.hyper);
}

void GroundSurfaceGp::setHyperparameters(const GpHyperparameters& hyper) {
  cfg_.hyper = hyper;
  exact_.setHyperparameters(hyper);
  inv_two_l2_ = 0.5 / (hyper.length_scale * hyper.length_scale);
  sf2_ = hyper.signal_sigma * hyper.signal_sigma;
}

int GroundSurfaceGp::countGround(std::span<const uint8_t> ground) const {
  int c = 0;
  for (uint8_t g : ground) c += g ? 1 : 0;
  return c;
}

int GroundSurfaceGp::assignBlocks(std::span<const double> s) {
  const size_t n = s.size();
  gb_ = std::max(cfg_.guard_blocks, 1);
  const double len = std::max(cfg_.guard_radius * cfg_.hyper.length_scale / gb_, 1e-6);
  win_ = std::max(gb_ + 1,
                  static_cast<int>(std::ceil(cfg_.window_length * gb_ / std::max(cfg_.guard_radius, 1e-6))));
  cyclic_ = false;
  if (period_ > 0.0 && n > 0 && period_ >= s[n - 1]) {
    const int nb = static_cast<int>(std::floor(period_ / len));
    // A closed line needs at least the guard plus one block each side to be worth wrapping.
    if (nb >= 2 * gb_ + 3) {
      cyclic_ = true;
      blocks_ = nb;
      block_length_ = period_ / nb;
      win_ = std::min(win_, (nb - 1) / 2);
    }
  }
  if (!cyclic_) {
    block_length_ = len;
    blocks_ = n > 0 ? static_cast<int>(std::floor(s[n - 1] / len)) + 1 : 0;
  }
  block_.resize(n);
  for (size_t i = 0; i < n; ++i)
    block_[i] = std::clamp(static_cast<int>(std::floor(s[i] / block_length_)), 0, blocks_ - 1);
  return blocks_;
}

bool GroundSurfaceGp::guarded(int block, int target, int side) const {
  int delta = block - target;
  if (cyclic_) {
    // Signed cyclic difference in (-blocks/2, blocks/2].
    delta = ((delta % blocks_) + blocks_) % blocks_;
    if (delta > blocks_ / 2) delta -= blocks_;
  }
  if (std::abs(delta) <= gb_) return true;
  if (side < 0 && delta > 0) return true;
  if (side > 0 && delta < 0) return true;
  // The fast path's window: beyond it the kernel is dropped (exp(-12.5) at 5 l); the exact path keeps all.
  return false;
}

void GroundSurfaceGp::setExtraVariance(std::span<const double> variance) {
  extra_var_.resize(variance.size());
  for (size_t i = 0; i < variance.size(); ++i)
    extra_var_[i] = std::isfinite(variance[i]) && variance[i] > 0.0 ? variance[i] : 0.0;
}

bool GroundSurfaceGp::predictFast(std::span<const Eigen::Vector3d> p, std::span<const double> s,
                                  std::span<const uint8_t> ground, const Eigen::Vector3d& plane,
                                  std::span<double> mean, int side) {
  if (countGround(ground) < std::max(cfg_.min_ground_points, 1)) return false;
  const int nb = assignBlocks(s);
  extendSequence(p, s, ground, plane);
  indexExtendedBlocks();
  placeInducingPoints();
  computeKernelRows();
  layoutBlockGrams();
  for (int b = 0; b < extended_blocks_; ++b) sumBlockGram(b);
  computeBandedKuu();
  int steps = 0;
  for (int b = pad_; b < pad_ + nb; ++b) {
    if (block_begin_[static_cast<size_t>(b)] == block_begin_[static_cast<size_t>(b) + 1]) continue;
    // Add/remove drift: rebuild the sums from zero every kRebuildEvery windows.
    if (steps++ % kRebuildEvery == 0) resetSlidingSums();
    slideGuardedWindow(b, side);
    predictBlock(b, p, plane, mean);
  }
  return true;
}

// Extended sequence (exy_, ez_, es_, eblock_, eorig_, eground_): the points with z taken relative to the
// plane. With wrap, the last pad_ = k+1 blocks are copied before the start and the first k+1 after the end
// (arc length shifted by the period), so every window is a contiguous run. Block ids are offset by pad_.
void GroundSurfaceGp::extendSequence(std::span<const Eigen::Vector3d> p, std::span<const double> s,
                                     std::span<const uint8_t> ground, const Eigen::Vector3d& plane) {
  const size_t n = p.size();
  const int nb = blocks_;
  pad_ = cyclic_ ? std::min(win_ + 1, nb) : 0;
  extended_blocks_ = nb + 2 * pad_;
  exy_.clear();
  ez_.clear();
  es_.clear();
  eblock_.clear();
  eorig_.clear();
  eground_.clear();
  esqrt_weight_.clear();
  const bool weighted = extra_var_.size() == n;
  const double sn2 = cfg_.hyper.noise_sigma * cfg_.hyper.noise_sigma;
  auto add = [&](size_t i, double shift, int block_shift) {
    exy_.emplace_back(p[i].x(), p[i].y());
    ez_.push_back(p[i].z() - planeAt(plane, p[i]));
    es_.push_back(s[i] + shift);
    eblock_.push_back(block_[i] + block_shift + pad_);
    eorig_.push_back(static_cast<int>(i));
    eground_.push_back(ground[i]);
    esqrt_weight_.push_back(weighted ? std::sqrt(sn2 / (sn2 + extra_var_[i])) : 1.0);
  };
  if (pad_ > 0)
    for (size_t i = 0; i < n; ++i)
      if (block_[i] >= nb - pad_) add(i, -period_, -nb);
  for (size_t i = 0; i < n; ++i) add(i, 0.0, 0);
  if (pad_ > 0)
    for (size_t i = 0; i < n; ++i)
      if (block_[i] < pad_) add(i, period_, nb);
}

// block_begin_: the first extended point of each extended block (an empty block starts where the next
// does), so block b's points are [block_begin_[b], block_begin_[b + 1]).
void GroundSurfaceGp::indexExtendedBlocks() {
  const size_t ne = exy_.size();
  const int neb = extended_blocks_;
  block_begin_.assign(static_cast<size_t>(neb) + 1, static_cast<int>(ne));
  for (size_t i = ne; i-- > 0;) block_begin_[static_cast<size_t>(eblock_[i])] = static_cast<int>(i);
  for (int b = neb - 1; b >= 0; --b)
    block_begin_[static_cast<size_t>(b)] =
        std::min(block_begin_[static_cast<size_t>(b)], block_begin_[static_cast<size_t>(b) + 1]);
}

// Inducing points (inducing_): the first point at or past each inducing_spacing * l along the line;
// inducing_begin_[b] is the first of them in block b or later.
void GroundSurfaceGp::placeInducingPoints() {
  const size_t ne = exy_.size();
  const int neb = extended_blocks_;
  const double step = cfg_.hyper.length_scale * std::max(cfg_.inducing_spacing, 0.01);
  inducing_.clear();
  double next = -1e300;
  for (size_t i = 0; i < ne; ++i) {
    if (es_[i] < next) continue;
    inducing_.push_back(static_cast<int>(i));
    next = es_[i] + step;
  }
  inducing_begin_.assign(static_cast<size_t>(neb) + 1, 0);
  size_t u = 0;
  for (int b = 0; b <= neb; ++b) {
    while (u < inducing_.size() && eblock_[static_cast<size_t>(inducing_[u])] < b) ++u;
    inducing_begin_[static_cast<size_t>(b)] = static_cast<int>(u);
  }
}

// Block b's band: the inducing points within k = win_ blocks of it, [bandLo(b), bandHi(b)).
int GroundSurfaceGp::bandLo(int b) const {
  return inducing_begin_[static_cast<size_t>(std::max(0, b - win_))];
}

int GroundSurfaceGp::bandHi(int b) const {
  return inducing_begin_[static_cast<size_t>(std::min(extended_blocks_, b + win_ + 1))];
}

// Kernel rows (krow_ at krow_offset_): each point against the inducing points of its own block's band.
void GroundSurfaceGp::computeKernelRows() {
  const size_t ne = exy_.size();
  krow_offset_.resize(ne + 1);
  size_t total = 0;
  for (size_t i = 0; i < ne; ++i) {
    krow_offset_[i] = static_cast<int>(total);
    total += static_cast<size_t>(bandHi(eblock_[i]) - bandLo(eblock_[i]));
  }
  krow_offset_[ne] = static_cast<int>(total);
  if (krow_.size() < total) krow_.resize(total);
  if (kexp_.size() < total) kexp_.resize(total);
  for (size_t i = 0; i < ne; ++i) {
    const int lo = bandLo(eblock_[i]), hi = bandHi(eblock_[i]);
    float* arg = kexp_.data() + krow_offset_[i];
    for (int u = lo; u < hi; ++u)
      arg[u - lo] = static_cast<float>(
          (exy_[i] - exy_[static_cast<size_t>(inducing_[static_cast<size_t>(u)])]).squaredNorm() *
          -inv_two_l2_);
  }
  // The data-to-inducing kernel values in single precision (relative error ~1e-7, far below what the mean
  // needs: it only changes the basis functions slightly); Eigen's float exp runs four lanes per SSE register.
  Eigen::Map<Eigen::ArrayXf> arg(kexp_.data(), static_cast<Eigen::Index>(total));
  arg = arg.exp();
  Eigen::Map<Eigen::ArrayXd>(krow_.data(), static_cast<Eigen::Index>(total)) = sf2_ * arg.cast<double>();
}

// Ground points per block (block_ground_) and where each block's Gram sum lives in gram_ / gvec_. Only
// blocks with ground points have one (the others would be zero).
void GroundSurfaceGp::layoutBlockGrams() {
  const size_t ne = exy_.size();
  const int neb = extended_blocks_;
  gram_offset_.resize(static_cast<size_t>(neb) + 1);
  gvec_offset_.resize(static_cast<size_t>(neb) + 1);
  block_ground_.assign(static_cast<size_t>(neb), 0);
  for (size_t i = 0; i < ne; ++i) block_ground_[static_cast<size_t>(eblock_[i])] += eground_[i] ? 1 : 0;
  size_t gtotal = 0, vtotal = 0;
  for (int b = 0; b < neb; ++b) {
    const size_t w =
        block_ground_[static_cast<size_t>(b)] > 0 ? static_cast<size_t>(bandHi(b) - bandLo(b)) : 0;
    gram_offset_[static_cast<size_t>(b)] = static_cast<int>(gtotal);
    gvec_offset_[static_cast<size_t>(b)] = static_cast<int>(vtotal);
    gtotal += w * w;
    vtotal += w;
  }
  if (gram_.size() < gtotal) gram_.resize(gtotal);
  if (gvec_.size() < vtotal) gvec_.resize(vtotal);
}

// Block b's Gram sums over its ground points: sum w k k^T (lower triangle) and sum w k y, w = sn^2 / (sn^2 +
// the point's own variance), 1 without it (every point of a block shares the block's band).
void GroundSurfaceGp::sumBlockGram(int b) {
  if (block_ground_[static_cast<size_t>(b)] == 0) return;
  const auto w = static_cast<Eigen::Index>(bandHi(b) - bandLo(b));
  Eigen::Map<Eigen::MatrixXd> g(gram_.data() + gram_offset_[static_cast<size_t>(b)], w, w);
  Eigen::Map<Eigen::VectorXd> v(gvec_.data() + gvec_offset_[static_cast<size_t>(b)], w);
  // The kernel rows of a block's points are consecutive columns of one w x n_b matrix: add each run of
  // consecutive ground points with one symmetric rank-k update.
  g.triangularView<Eigen::Lower>().setZero();
  v.setZero();
  const int i1 = block_begin_[static_cast<size_t>(b) + 1];
  for (int i = block_begin_[static_cast<size_t>(b)]; i < i1;) {
    if (!eground_[static_cast<size_t>(i)]) {
      ++i;
      continue;
    }
    int j = i;
    while (j < i1 && eground_[static_cast<size_t>(j)]) ++j;
    Eigen::Map<const Eigen::MatrixXd> kr(krow_.data() + krow_offset_[static_cast<size_t>(i)], w, j - i);
    Eigen::Map<const Eigen::VectorXd> yr(ez_.data() + i, j - i);
    Eigen::Map<const Eigen::VectorXd> sw(esqrt_weight_.data() + i, j - i);
    if ((sw.array() == 1.0).all()) {
      g.selfadjointView<Eigen::Lower>().rankUpdate(kr);
      v.noalias() += kr * yr;
    } else {
      // Weighted (each point's own noise): sum w k k^T = (k sqrt(w)) (k sqrt(w))^T and sum w k y, with the
      // scaled columns in scratch so that the packed rank-k update stays.
      const size_t cells = static_cast<size_t>(w) * static_cast<size_t>(j - i);
      if (wk_.size() < cells) wk_.resize(cells);
      if (wy_.size() < static_cast<size_t>(j - i)) wy_.resize(static_cast<size_t>(j - i));
      Eigen::Map<Eigen::MatrixXd> ks(wk_.data(), w, j - i);
      Eigen::Map<Eigen::VectorXd> ys(wy_.data(), j - i);
      ks.noalias() = kr * sw.asDiagonal();
      ys = sw.cwiseProduct(yr);
      g.selfadjointView<Eigen::Lower>().rankUpdate(ks);
      v.noalias() += ks * ys;
    }
    i = j;
  }
}

// Banded K_uu (kuu_, band_ wide): each inducing point against the following ones up to the widest band.
// Also sizes the sliding accumulators, which use the same banded layout.
void GroundSurfaceGp::computeBandedKuu() {
  band_ = 0;
  for (int b = 0; b < extended_blocks_; ++b) band_ = std::max(band_, bandHi(b) - bandLo(b));
  const size_t band = static_cast<size_t>(band_);
  const size_t nu = inducing_.size();
  if (kuu_.size() < nu * band) kuu_.resize(nu * band);
  for (size_t u = 0; u < nu; ++u) {
    double* row = kuu_.data() + u * band;
    const Eigen::Vector2d& pu = exy_[static_cast<size_t>(inducing_[u])];
    const size_t hi = std::min(nu, u + band);
    for (size_t v = u; v < hi; ++v)
      row[v - u] = (exy_[static_cast<size_t>(inducing_[v])] - pu).squaredNorm() * -inv_two_l2_;
    for (size_t v = hi; v < u + band; ++v) row[v - u] = -1e300;
    Eigen::Map<Eigen::ArrayXd> r(row, band_);
    r = sf2_ * r.exp();
  }
  if (acc_.size() < nu * band) acc_.resize(nu * band);
  if (accv_.size() < nu) accv_.resize(nu);
}

// The Gram sums of the blocks a window uses are accumulated in global (banded, lower) inducing coordinates
// (acc_, accv_): as b advances the used blocks are two sliding runs (left and right of the guard), so each
// step adds and removes a few blocks' sums instead of re-adding the whole window (the assembly cost m^2 per
// used block). This empties the accumulator.
void GroundSurfaceGp::resetSlidingSums() {
  const size_t nu = inducing_.size();
  const size_t acc_size = nu * static_cast<size_t>(band_);
  std::fill(acc_.begin(), acc_.begin() + static_cast<std::ptrdiff_t>(acc_size), 0.0);
  std::fill(accv_.begin(), accv_.begin() + static_cast<std::ptrdiff_t>(nu), 0.0);
  used_ground_ = 0;
  left_ = right_ = BlockRun{};
}

// Adds (sign 1) or removes (sign -1) block c's Gram sums to or from the accumulator.
void GroundSurfaceGp::addBlockGram(int c, double sign) {
  const int cg = block_ground_[static_cast<size_t>(c)];
  if (cg == 0) return;
  used_ground_ += sign > 0 ? cg : -cg;
  const int c0 = bandLo(c);
  const auto wc = static_cast<Eigen::Index>(bandHi(c) - c0);
  const double* g = gram_.data() + gram_offset_[static_cast<size_t>(c)];
  const double* gv = gvec_.data() + gvec_offset_[static_cast<size_t>(c)];
  for (Eigen::Index j = 0; j < wc; ++j) {
    double* dst = acc_.data() + static_cast<size_t>(c0 + j) * static_cast<size_t>(band_);
    Eigen::Map<Eigen::VectorXd>(dst, wc - j) +=
        sign * Eigen::Map<const Eigen::VectorXd>(g + j * wc + j, wc - j);
    accv_[static_cast<size_t>(c0 + j)] += sign * gv[j];
  }
}

// Moves a used run to [new_lo, new_hi): removes the blocks it leaves, adds those it enters.
void GroundSurfaceGp::moveRun(BlockRun& run, int new_lo, int new_hi) {
  new_hi = std::max(new_lo, new_hi);
  if (new_lo >= run.hi || new_hi <= run.lo) {
    for (int c = run.lo; c < run.hi; ++c) addBlockGram(c, -1.0);
    for (int c = new_lo; c < new_hi; ++c) addBlockGram(c, 1.0);
  } else {
    for (int c = run.lo; c < new_lo; ++c) addBlockGram(c, -1.0);
    for (int c = new_lo; c < run.lo; ++c) addBlockGram(c, 1.0);
    for (int c = new_hi; c < run.hi; ++c) addBlockGram(c, -1.0);
    for (int c = run.hi; c < new_hi; ++c) addBlockGram(c, 1.0);
  }
  run.lo = new_lo;
  run.hi = new_hi;
}

// Block b's window: the blocks within k of it outside the guard b-gb_..b+gb_, on one side only if side != 0.
void GroundSurfaceGp::slideGuardedWindow(int b, int side) {
  const int k = win_, neb = extended_blocks_;
  moveRun(left_, std::max(0, b - k), side > 0 ? std::max(0, b - k) : std::max(0, b - gb_));
  moveRun(right_, side < 0 ? std::min(neb, b + k + 1) : std::min(neb, b + gb_ + 1), std::min(neb, b + k + 1));
}

// The DTC / projected-process system of the band [u0, u0 + m): a_ = sn^2 K_uu + K_ud W K_du (lower triangle
// only, jitter on the diagonal) and w_ = K_ud W y, W the points' weights (sumBlockGram), from the accumulated
// sums of the window's blocks.
void GroundSurfaceGp::assembleDtcSystem(int u0, int m) {
  if (a_.size() < static_cast<size_t>(m * m)) a_.resize(static_cast<size_t>(m * m));
  if (w_.size() < static_cast<size_t>(m)) w_.resize(static_cast<size_t>(m));
  Eigen::Map<Eigen::MatrixXd> a(a_.data(), m, m);
  const double sn2 = cfg_.hyper.noise_sigma * cfg_.hyper.noise_sigma;
  const double sn2sf2 = sn2 * (1.0 + kJitter);
  for (Eigen::Index u = 0; u < m; ++u) {
    const size_t off = static_cast<size_t>(u0 + u) * static_cast<size_t>(band_);
    a.col(u).tail(m - u) = sn2 * Eigen::Map<const Eigen::VectorXd>(kuu_.data() + off, m - u) +
                           Eigen::Map<const Eigen::VectorXd>(acc_.data() + off, m - u);
    a(u, u) = sn2sf2 * kuu_[off] + acc_[off];
  }
  Eigen::Map<Eigen::VectorXd>(w_.data(), m) = Eigen::Map<const Eigen::VectorXd>(accv_.data() + u0, m);
}

// The guarded mean at block b's points, mu(x) = k_u(x)^T (sn^2 K_uu + K_ud W K_du)^-1 K_ud W y; the plane
// where the window has no ground or the system is not positive definite.
void GroundSurfaceGp::predictBlock(int b, std::span<const Eigen::Vector3d> p, const Eigen::Vector3d& plane,
                                   std::span<double> mean) {
  if (used_ground_ <= 0) {
    predictPlane(b, p, plane, mean);
    return;
  }
  const int u0 = bandLo(b);
  const int m = bandHi(b) - u0;
  assembleDtcSystem(u0, m);
  Eigen::Map<Eigen::MatrixXd> a(a_.data(), m, m);
  Eigen::Map<Eigen::VectorXd> wv(w_.data(), m);
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Lower> llt(a);
  if (llt.info() != Eigen::Success) {
    predictPlane(b, p, plane, mean);
    return;
  }
  llt.solveInPlace(wv);
  const int q1 = block_begin_[static_cast<size_t>(b) + 1];
  for (int i = block_begin_[static_cast<size_t>(b)]; i < q1; ++i) {
    Eigen::Map<const Eigen::VectorXd> kr(krow_.data() + krow_offset_[static_cast<size_t>(i)], m);
    const auto o = static_cast<size_t>(eorig_[static_cast<size_t>(i)]);
    mean[o] = planeAt(plane, p[o]) + kr.dot(wv);
  }
}

// The prior alone at block b's points.
void GroundSurfaceGp::predictPlane(int b, std::span<const Eigen::Vector3d> p, const Eigen::Vector3d& plane,
                                   std::span<double> mean) const {
  const int q1 = block_begin_[static_cast<size_t>(b) + 1];
  for (int i = block_begin_[static_cast<size_t>(b)]; i < q1; ++i) {
    const auto o = static_cast<size_t>(eorig_[static_cast<size_t>(i)]);
    mean[o] = planeAt(plane, p[o]);
  }
}

bool GroundSurfaceGp::predictExact(std::span<const Eigen::Vector3d> p, std::span<const double> s,
                                   std::span<const uint8_t> ground, const Eigen::Vector3d& plane,
                                   std::span<double> mean, int side) {
  if (countGround(ground) < std::max(cfg_.min_ground_points, 1)) return false;
  const int nb = assignBlocks(s);
  xy_.clear();
  z_.clear();
  ground_var_.clear();
  ground_index_.clear();
  const bool weighted = extra_var_.size() == p.size();
  for (size_t i = 0; i < p.size(); ++i) {
    if (!ground[i]) continue;
    xy_.emplace_back(p[i].x(), p[i].y());
    z_.push_back(p[i].z() - planeAt(plane, p[i]));
    ground_var_.push_back(weighted ? extra_var_[i] : 0.0);
    ground_index_.push_back(static_cast<int>(i));
  }
  if (!exact_.fit(xy_, z_, 0.0, ground_var_)) return false;
  for (int b = 0; b < nb; ++b) {
    q_.clear();
    for (size_t i = 0; i < p.size(); ++i)
      if (block_[i] == b) q_.emplace_back(p[i].x(), p[i].y());
    if (q_.empty()) continue;
    excluded_.assign(ground_index_.size(), 0);
    for (size_t g = 0; g < ground_index_.size(); ++g)
      excluded_[g] = guarded(block_[static_cast<size_t>(ground_index_[g])], b, side) ? 1 : 0;
    out_.assign(q_.size(), 0.0);
    exact_.leaveOutMeans(excluded_, q_, out_);
    size_t j = 0;
    for (size_t i = 0; i < p.size(); ++i)
      if (block_[i] == b) mean[i] = planeAt(plane, p[i]) + out_[j++];
  }
  return true;
}

}  // namespace tread
