#pragma once
/// @file SyntheticSamples.hpp
/// Footprint samples drawn from a plausible floor (for the trainer, store and CLI tests): d and r are squared
/// standard-normal ratios, the residual a few millimetres, the step and the score small positive heights.

#include <cmath>
#include <random>

#include "tread/core/SensorModel.hpp"
#include "tread/io/SamplesFile.hpp"

namespace tread::test {

inline SampleSet syntheticSamples(const SensorModel& sensor, const std::string& robot, int n, uint64_t seed,
                                  double with_d_fraction = 1.0, const std::string& material = "asphalt") {
  SampleSet set;
  SamplesHeader& h = set.header;
  h.robot = robot;
  h.sensor_id = sensor.id();
  h.beam_count = sensor.beamCount();
  h.angle_min = sensor.angleMin();
  h.angle_increment = sensor.angleIncrement();
  h.feature_config_hash = "0123456789abcdef";
  h.collection = "footprint";
  h.margin = 0.02;
  h.horizon = 3.0;
  h.sources = {"synthetic.bag"};
  h.materials = {material};
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < n; ++i) {
    Sample s;
    s.stamp_ns = 1'000'000'000LL + static_cast<int64_t>(i / 50) * 20'000'000LL;
    s.bin = static_cast<uint16_t>(i % sensor.beamCount());
    s.d_valid = u(rng) < with_d_fraction ? 1 : 0;
    const double zd = g(rng), zr = g(rng);
    const double e = 0.004 * zr;
    const double step = 0.006 * std::abs(g(rng)) + 0.002;
    s.features = {s.d_valid ? static_cast<float>(zd * zd) : 0.0f, static_cast<float>(zr * zr),
                  static_cast<float>(e), static_cast<float>(step),
                  static_cast<float>(std::sqrt(std::abs(e) * step))};
    s.x = static_cast<float>(i * 0.001);
    s.y = 0.0f;
    set.samples.push_back(s);
  }
  return set;
}

}  // namespace tread::test
