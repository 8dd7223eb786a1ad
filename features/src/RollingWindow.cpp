#include "tread/features/RollingWindow.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tread {

RollingWindow::RollingWindow(int beam_count, const RollingWindowConfig& config)
    : beams_(beam_count), cfg_(config) {
  if (beam_count <= 0) throw std::invalid_argument("RollingWindow: beam_count must be positive");
  if (config.size < 2) throw std::invalid_argument("RollingWindow: size must be at least 2");
  if (config.min_entries < 2 || config.min_entries > config.size)
    throw std::invalid_argument("RollingWindow: min_entries must lie in [2, size]");
  if (cfg_.recompute_every < 1) cfg_.recompute_every = 1;
  const auto n = static_cast<size_t>(beam_count);
  ring_.assign(n * static_cast<size_t>(cfg_.size), 0.0f);
  head_.assign(n, 0);
  count_.assign(n, 0);
  mean_.assign(n, 0.0);
  m2_.assign(n, 0.0);
  since_recompute_.assign(n, 0);
}

void RollingWindow::clear() {
  std::fill(head_.begin(), head_.end(), 0);
  std::fill(count_.begin(), count_.end(), 0);
  std::fill(mean_.begin(), mean_.end(), 0.0);
  std::fill(m2_.begin(), m2_.end(), 0.0);
  std::fill(since_recompute_.begin(), since_recompute_.end(), 0);
  pushed_ = false;
  last_push_distance_ = 0.0;
}

double RollingWindow::sigma(int beam) const {
  const auto b = static_cast<size_t>(beam);
  const double var = count_[b] > 1 ? m2_[b] / (count_[b] - 1) : 0.0;
  return std::max(std::sqrt(std::max(var, 0.0)), cfg_.sigma_floor);
}

void RollingWindow::evaluate(const BeamPoints& points, std::span<float> d,
                             std::span<uint8_t> available) const {
  const int n = std::min(points.size(), beams_);
  for (int i = 0; i < n; ++i) {
    const auto b = static_cast<size_t>(i);
    const float z = points.height[b];
    if (!points.valid[b] || !std::isfinite(z) || count_[b] < cfg_.min_entries) {
      d[b] = 0.0f;
      available[b] = 0;
      continue;
    }
    const double s = sigma(i);
    const double dz = z - mean_[b];
    d[b] = static_cast<float>(dz * dz / (s * s));  // Eq. 4
    available[b] = 1;
  }
  for (size_t b = static_cast<size_t>(n); b < d.size(); ++b) {
    d[b] = 0.0f;
    available[b] = 0;
  }
}

bool RollingWindow::advance(const BeamPoints& points, double travelled, std::span<const uint8_t> keep_out) {
  if (!std::isfinite(travelled)) return false;
  if (pushed_ && travelled - last_push_distance_ < cfg_.advance_distance) return false;
  pushed_ = true;
  last_push_distance_ = travelled;
  const int n = std::min(points.size(), beams_);
  for (int i = 0; i < n; ++i) {
    const auto b = static_cast<size_t>(i);
    if (!points.valid[b] || !std::isfinite(points.height[b])) continue;
    if (b < keep_out.size() && keep_out[b]) continue;
    push(b, points.height[b]);
  }
  return true;
}

void RollingWindow::push(size_t b, float value) {
  const auto k = static_cast<size_t>(cfg_.size);
  float* slots = ring_.data() + b * k;
  const auto h = static_cast<size_t>(head_[b]);
  const double x = value;
  if (count_[b] == cfg_.size) {
    // Welford removal of the oldest entry (the one about to be overwritten).
    const double old = slots[h];
    const int c = count_[b];
    const double mean_without = (c * mean_[b] - old) / (c - 1);
    m2_[b] -= (old - mean_[b]) * (old - mean_without);
    mean_[b] = mean_without;
    count_[b] = c - 1;
  }
  slots[h] = value;
  head_[b] = static_cast<int>((h + 1) % k);
  const int c = ++count_[b];
  const double delta = x - mean_[b];
  mean_[b] += delta / c;
  m2_[b] += delta * (x - mean_[b]);
  if (m2_[b] < 0.0) m2_[b] = 0.0;
  if (++since_recompute_[b] >= cfg_.recompute_every) recompute(b);
}

void RollingWindow::recompute(size_t b) {
  since_recompute_[b] = 0;
  const auto k = static_cast<size_t>(cfg_.size);
  const float* slots = ring_.data() + b * k;
  const int c = count_[b];
  // The filled slots are the c before head (mod k).
  double sum = 0.0;
  for (int j = 0; j < c; ++j)
    sum += slots[(static_cast<size_t>(head_[b]) + k - 1 - static_cast<size_t>(j)) % k];
  const double mean = c > 0 ? sum / c : 0.0;
  double m2 = 0.0;
  for (int j = 0; j < c; ++j) {
    const double dv = slots[(static_cast<size_t>(head_[b]) + k - 1 - static_cast<size_t>(j)) % k] - mean;
    m2 += dv * dv;
  }
  mean_[b] = mean;
  m2_[b] = m2;
}

}  // namespace tread
