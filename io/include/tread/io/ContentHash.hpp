#pragma once
/// @file ContentHash.hpp
/// A short content hash for provenance (which feature configuration or calibration a sample or a boundary
/// was made with). Not cryptographic: it detects a changed input, not a forged one.

#include <string>
#include <string_view>

namespace tread {

/// FNV-1a 64 of the bytes, as 16 lowercase hex digits.
std::string contentHash(std::string_view bytes);

}  // namespace tread
