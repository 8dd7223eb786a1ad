#include "ByteCursor.hpp"

namespace tread {

std::span<const uint8_t> ByteCursor::bytes(uint64_t n) {
  if (n > remaining())
    throw StatusError(Status::badInput(what_ + " truncated: needs " + std::to_string(n) +
                                       " bytes at offset " + std::to_string(pos_) + ", has " +
                                       std::to_string(remaining())));
  auto out = data_.subspan(pos_, static_cast<size_t>(n));
  pos_ += static_cast<size_t>(n);
  return out;
}

std::string ByteCursor::string() {
  const uint32_t n = u32();
  auto b = bytes(n);
  return {reinterpret_cast<const char*>(b.data()), b.size()};
}

std::map<std::string, std::string> ByteCursor::stringMap() {
  const uint32_t n = u32();
  ByteCursor inner(bytes(n), what_ + " map");
  std::map<std::string, std::string> out;
  while (inner.remaining() > 0) {
    std::string key = inner.string();
    out[key] = inner.string();
  }
  return out;
}

}  // namespace tread
