// Harness: rosbag2's metadata.yaml (readBagMetadata, private to io; BagReader::open reads a bag folder's
// metadata.yaml through it).
// Promise (io/src/BagMetadata.hpp): a value or a refusal (BadInput, NotFound, Unsupported) naming the file,
// never an exception (yaml-cpp's included); what renderBagMetadata writes for a value reads back and renders
// to the same text (bag convert writes metadata.yaml this way).
#include "BagMetadata.hpp"
#include "FuzzSupport.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tread;
  const std::string path = fuzz::writeInput({data, size}, "bag/metadata.yaml");
  auto meta = readBagMetadata(path);
  if (!meta) {
    fuzz::checkRefusal(meta.status(), "readBagMetadata", path);
    return 0;
  }
  const std::string text = renderBagMetadata(*meta);
  const std::string again_path = fuzz::writeInput(
      {reinterpret_cast<const uint8_t*>(text.data()), text.size()}, "rendered/metadata.yaml");
  auto again = readBagMetadata(again_path);
  if (!again)
    fuzz::fail("renderBagMetadata wrote a file readBagMetadata refuses: " + again.status().message());
  if (renderBagMetadata(*again) != text) fuzz::fail("renderBagMetadata(read(render(m))) != render(m)");
  return 0;
}
