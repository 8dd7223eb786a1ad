// Harness: the MCAP record decoder with the CRC checks bypassed (McapFileReader::Crc::Skip, private to io),
// so that mutated chunks, schemas, channels and messages are decoded instead of ending at a CRC mismatch.
// Promise (io/src/McapFileReader.hpp): open and next return a value or a refusal (BadInput, NotFound,
// Unsupported) naming the file, never an exception; every message of a type tread decodes decodes or is
// refused with BadInput; after rewind() the same number of messages reads again.
#include "FuzzSupport.hpp"
#include "McapFileReader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tread;
  const std::string path = fuzz::writeInput({data, size}, "input.mcap");
  auto reader = McapFileReader::open(path, McapFileReader::Crc::Skip);
  if (!reader) {
    fuzz::checkRefusal(reader.status(), "McapFileReader::open", path);
    return 0;
  }
  const int64_t first = fuzz::drainBag(**reader, "McapFileReader", path);
  if (Status s = (*reader)->rewind(); !s) fuzz::fail("McapFileReader::rewind: " + s.message());
  const int64_t again = fuzz::drainBag(**reader, "McapFileReader after rewind", path);
  if (again != first)
    fuzz::fail("McapFileReader: " + std::to_string(first) + " messages, then " + std::to_string(again) +
               " after rewind");
  return 0;
}
