#pragma once
/// @file SimRandom.hpp
/// Portable random numbers: std::mt19937_64 (fully specified by the standard) with our own distributions,
/// because the standard distributions are implementation-defined and would break byte-identical output.

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace tread {

class SimRandom {
 public:
  explicit SimRandom(uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1): the top 53 bits of one draw.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [a, b).
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  /// Standard normal by the Box-Muller transform (both values of a pair are used).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * std::numbers::pi * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * std::numbers::pi * u2);
  }
  uint64_t bits() { return engine_(); }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace tread
