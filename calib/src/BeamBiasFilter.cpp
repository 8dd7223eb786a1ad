#include "tread/calib/BeamBiasFilter.hpp"

#include <stdexcept>

namespace tread {

BeamBiasFilter::BeamBiasFilter(int bins, double prior_variance) {
  if (bins < 0) throw std::invalid_argument("BeamBiasFilter: negative bin count");
  if (!(prior_variance > 0.0)) throw std::invalid_argument("BeamBiasFilter: prior variance must be positive");
  h_.assign(static_cast<size_t>(bins), 0.0);
  v_.assign(static_cast<size_t>(bins), prior_variance);
  n_.assign(static_cast<size_t>(bins), 0);
}

void BeamBiasFilter::update(int bin, double z, double noise_variance) {
  const auto i = static_cast<size_t>(bin);
  // Eq. (1): h' = (s^2 h + v z) / (v + s^2), written as the gain form; Eq. (2): v' = v s^2 / (v + s^2).
  const double k = v_[i] / (v_[i] + noise_variance);
  h_[i] += k * (z - h_[i]);
  v_[i] *= (1.0 - k);
  ++n_[i];
}

}  // namespace tread
