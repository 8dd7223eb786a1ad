#include "tread/core/Utf8.hpp"

#include <cstddef>

namespace tread {

namespace {

/// The length of the sequence a lead byte starts (RFC 3629, section 4), or 0 for a byte that cannot lead.
size_t sequenceLength(unsigned char lead) {
  if (lead < 0x80) return 1;
  if (lead >= 0xC2 && lead <= 0xDF) return 2;  // 0xC0 and 0xC1 only start overlong forms
  if ((lead >> 4) == 0xE) return 3;
  if (lead >= 0xF0 && lead <= 0xF4) return 4;  // above 0xF4 is beyond U+10FFFF
  return 0;
}

bool isContinuation(unsigned char b) {
  return (b >> 6) == 0x2;
}

}  // namespace

size_t utf8SequenceLength(std::string_view s, size_t i) {
  if (i >= s.size()) return 0;
  const auto lead = static_cast<unsigned char>(s[i]);
  const size_t n = sequenceLength(lead);
  if (n == 0 || i + n > s.size()) return 0;
  for (size_t k = 1; k < n; ++k)
    if (!isContinuation(static_cast<unsigned char>(s[i + k]))) return 0;
  const auto second = n > 1 ? static_cast<unsigned char>(s[i + 1]) : 0;
  if (lead == 0xE0 && second < 0xA0) return 0;   // overlong three-byte form
  if (lead == 0xED && second >= 0xA0) return 0;  // UTF-16 surrogates U+D800..U+DFFF
  if (lead == 0xF0 && second < 0x90) return 0;   // overlong four-byte form
  if (lead == 0xF4 && second >= 0x90) return 0;  // beyond U+10FFFF
  return n;
}

bool isValidUtf8(std::string_view s) {
  for (size_t i = 0; i < s.size();) {
    const size_t n = utf8SequenceLength(s, i);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

}  // namespace tread
