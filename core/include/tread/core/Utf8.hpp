#pragma once
/// @file Utf8.hpp
/// Whether text read from a file is valid UTF-8. YAML text is Unicode (YAML 1.2, section 5.2): yaml-cpp reads
/// other bytes as they are but its emitter replaces them by U+FFFD, so a reader whose values are written back
/// (bag convert rewrites metadata.yaml) refuses them instead of changing them unseen.

#include <cstddef>
#include <string_view>

namespace tread {

/// True when `s` is well-formed UTF-8 (RFC 3629): no overlong forms, no surrogates, nothing above U+10FFFF.
bool isValidUtf8(std::string_view s);

/// The length of the well-formed UTF-8 sequence that starts at byte `i` of `s` (1 to 4), or 0 when the bytes
/// there are not one (a writer of JSON, which must be UTF-8, replaces such a byte by U+FFFD).
size_t utf8SequenceLength(std::string_view s, size_t i);

}  // namespace tread
