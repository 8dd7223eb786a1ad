// Harness: CARMEN logs (loadCarmenLog, io/CarmenLog.hpp), plain text or gzip.
// Promise: a log or a refusal (BadInput, NotFound) naming the file, never an exception; every scan of a log
// has as many ranges as its FLASER count (1..100000) and a finite angle table within 180 degrees.
#include <cmath>

#include "FuzzSupport.hpp"
#include "tread/core/Limits.hpp"
#include "tread/io/CarmenLog.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tread;
  // Named as a user's file would be: .gz for gzip data (its magic), .log for the rest, so that plain text
  // reaches the parser rather than the refusal of a gzip name on plain text.
  const bool gzip = size >= 2 && data[0] == 0x1f && data[1] == 0x8b;
  const std::string path = fuzz::writeInput({data, size}, gzip ? "input.log.gz" : "input.log");
  auto log = loadCarmenLog(path);
  if (!log) {
    fuzz::checkRefusal(log.status(), "loadCarmenLog", path);
    return 0;
  }
  for (const auto& s : log->scans) {
    const auto n = static_cast<int64_t>(s.scan.ranges.size());
    if (n < 1 || n > kMaxRangesPerScan)
      fuzz::fail("loadCarmenLog: a scan of " + std::to_string(n) + " ranges");
    if (!std::isfinite(s.scan.angle_min) || !std::isfinite(s.scan.angle_increment) ||
        !(s.scan.angle_increment > 0.0f) || s.scan.angle_max - s.scan.angle_min > 3.1416f)
      fuzz::fail("loadCarmenLog: a bad angle table at line " + std::to_string(s.line));
  }
  return 0;
}
