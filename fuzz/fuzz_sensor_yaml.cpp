// Harness: the sensor description YAML (loadSensorDescription, io/DescriptionYaml.hpp).
// Promise (doc/descriptions.md, "Accepted values"): a sensor or a refusal (BadInput, NotFound) naming the
// file, never an exception; an accepted sensor has 1..100000 beams with finite angles and unit directions, a
// positive rate, range limits 0 <= min < max, and a scan on its own beam table bins onto it.
#include <cmath>

#include "FuzzSupport.hpp"
#include "tread/core/Limits.hpp"
#include "tread/core/ScanBinner.hpp"
#include "tread/io/DescriptionYaml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tread;
  const std::string path = fuzz::writeInput({data, size}, "sensors/input.yaml");
  auto sensor = loadSensorDescription(path);
  if (!sensor) {
    fuzz::checkRefusal(sensor.status(), "loadSensorDescription", path);
    return 0;
  }
  const SensorModel& s = *sensor;
  const int n = s.beamCount();
  if (n < 1 || n > kMaxBeamCount) fuzz::fail("loadSensorDescription: " + std::to_string(n) + " beams");
  if (!(s.rateHz() > 0.0) || !std::isfinite(s.rateHz())) fuzz::fail("loadSensorDescription: rate_hz");
  if (!(s.rangeMin() >= 0.0 && s.rangeMin() < s.rangeMax()) || !std::isfinite(s.rangeMax()))
    fuzz::fail("loadSensorDescription: range limits");
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(s.angles()[static_cast<size_t>(i)]) || std::abs(s.direction(i).norm() - 1.0) > 1e-9)
      fuzz::fail("loadSensorDescription: beam " + std::to_string(i) + " has a bad angle or direction");
  LaserScan scan;
  scan.angle_min = static_cast<float>(s.angleMin());
  scan.angle_increment = static_cast<float>(s.angleIncrement());
  scan.angle_max = scan.angle_min + scan.angle_increment * static_cast<float>(n - 1);
  scan.range_min = static_cast<float>(s.rangeMin());
  scan.range_max = static_cast<float>(s.rangeMax());
  scan.ranges.assign(static_cast<size_t>(n), static_cast<float>(0.5 * (s.rangeMin() + s.rangeMax())));
  BinnedScan binned;
  if (Status st = ScanBinner(s).bin(scan, binned); !st)
    fuzz::fail("a scan on the sensor's own beam table does not bin: " + st.message());
  return 0;
}
