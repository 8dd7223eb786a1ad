#pragma once
/// @file Utf8.hpp
/// Whether text read from a file is valid UTF-8. YAML text is Unicode (YAML 1.2, section 5.2): yaml-cpp reads
/// other bytes as they are but its emitter replaces them by U+FFFD, so a reader whose values are written back
/// (bag convert rewrites metadata.yaml) refuses them instead of changing them unseen.

#include <string_view>

namespace tread {

/// True when `s` is well-formed UTF-8 (RFC 3629): no overlong forms, no surrogates, nothing above U+10FFFF.
bool isValidUtf8(std::string_view s);

}  // namespace tread
