// Harness: the sqlite3 (.db3) bag reader, through the public BagReader::open of a single .db3 file, then
// SensorLogReader on the same file when it has a /scan topic.
// Promise (io/Bag.hpp, io/SensorLog.hpp): open and next return a value or a refusal (BadInput, NotFound,
// Unsupported) naming the file, never an exception; every message of a type tread decodes decodes or is
// refused with BadInput; the input file is never modified (sqlite is opened immutable).
#include <cstring>

#include "FuzzSupport.hpp"
#include "tread/io/SensorLog.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tread;
  const std::string path = fuzz::writeInput({data, size}, "input.db3");
  auto bag = BagReader::open(path);
  if (!bag) {
    fuzz::checkRefusal(bag.status(), "BagReader::open", path);
  } else {
    fuzz::drainBag(**bag, "BagReader", path);
    bool has_scan = false;
    for (const auto& t : (*bag)->topics()) has_scan |= t.name == "/scan";
    if (has_scan) {
      auto log = SensorLogReader::open(path, SensorLogTopics{});
      if (!log) {
        fuzz::checkRefusal(log.status(), "SensorLogReader::open", path);
      } else {
        SensorLogEvent event;
        while (true) {
          auto more = (*log)->next(event);
          if (!more) {
            fuzz::checkRefusal(more.status(), "SensorLogReader::next", path);
            break;
          }
          if (!*more) break;
        }
      }
    }
  }
  // Opened immutable and read-only: the bytes on disk are the input's.
  auto after = fuzz::readBack(path);
  if (after.size() != size || (size > 0 && std::memcmp(after.data(), data, size) != 0))
    fuzz::fail("the reader modified its input " + path);
  for (const char* side : {"-wal", "-shm", "-journal"})
    if (std::filesystem::exists(path + side)) fuzz::fail("the reader created " + path + side);
  return 0;
}
