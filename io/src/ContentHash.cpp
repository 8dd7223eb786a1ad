#include "tread/io/ContentHash.hpp"

#include <cstdint>
#include <cstdio>

namespace tread {

std::string contentHash(std::string_view bytes) {
  // FNV-1a 64: offset basis and prime from the FNV reference (Fowler, Noll, Vo).
  uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    h ^= static_cast<uint8_t>(c);
    h *= 0x100000001b3ULL;
  }
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
  return out;
}

}  // namespace tread
