// Harness: the MCAP bag reader with its CRC checks, through the public BagReader::open of a single .mcap
// file.
// Promise (io/Bag.hpp): open and next return a value or a refusal (BadInput, NotFound, Unsupported) naming
// the file, never an exception; every message of a type tread decodes decodes or is refused with BadInput.
// Mutants mostly end at a CRC mismatch here; fuzz_mcap_nocrc reaches the record decoder past it.
#include "FuzzSupport.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tread;
  const std::string path = fuzz::writeInput({data, size}, "input.mcap");
  auto bag = BagReader::open(path);
  if (!bag) {
    fuzz::checkRefusal(bag.status(), "BagReader::open", path);
    return 0;
  }
  fuzz::drainBag(**bag, "BagReader", path);
  return 0;
}
