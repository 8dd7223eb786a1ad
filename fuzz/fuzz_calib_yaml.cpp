// Harness: CALIB.yaml (loadCalibration, io/CalibrationFile.hpp).
// Promise (doc/calibration.md, "Accepted values"): a calibration or a refusal (BadInput, NotFound) naming the
// file, never an exception; an accepted calibration has beam_count in [1, 100000], one range_bias in [-1, 1]
// m per beam, a range_bias_variance per beam or none, uncalibrated beams inside the table, a table of at most
// one turn, and it matches the planar sensor of its own beam table.
#include <cmath>
#include <numbers>

#include "FuzzSupport.hpp"
#include "tread/core/Limits.hpp"
#include "tread/io/CalibrationFile.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tread;
  const std::string path = fuzz::writeInput({data, size}, "CALIB.yaml");
  auto c = loadCalibration(path);
  if (!c) {
    fuzz::checkRefusal(c.status(), "loadCalibration", path);
    return 0;
  }
  const int n = c->beam_count;
  if (n < 1 || n > kMaxBeamCount) fuzz::fail("loadCalibration: beam_count " + std::to_string(n));
  if (static_cast<int>(c->range_bias.size()) != n) fuzz::fail("loadCalibration: range_bias size");
  for (double b : c->range_bias)
    if (!(std::abs(b) <= 1.0)) fuzz::fail("loadCalibration: range_bias " + std::to_string(b));
  if (!c->range_bias_variance.empty() && static_cast<int>(c->range_bias_variance.size()) != n)
    fuzz::fail("loadCalibration: range_bias_variance size");
  for (int u : c->uncalibrated)
    if (u < 0 || u >= n) fuzz::fail("loadCalibration: uncalibrated beam " + std::to_string(u));
  if (!std::isfinite(c->angle_min) || !std::isfinite(c->angle_increment) || c->angle_increment == 0.0 ||
      std::abs(c->angle_increment) * (n - 1) > 2 * std::numbers::pi * (1 + 1e-9))
    fuzz::fail("loadCalibration: an unusable beam table");
  const SensorModel own = SensorModel::planar(c->sensor_id, c->angle_min, c->angle_increment, n);
  if (Status s = checkCalibrationMatches(*c, own, path); !s)
    fuzz::fail("a calibration does not match its own beam table: " + s.message());
  (void)calibrationHash(*c);
  return 0;
}
