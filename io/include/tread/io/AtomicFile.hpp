#pragma once
/// @file AtomicFile.hpp
/// Whole-file writes that never leave a half-written file: write beside the target, fsync, rename.

#include <cstdint>
#include <span>
#include <string>

#include "tread/core/Status.hpp"

namespace tread {

/// Writes `bytes` to `path` atomically (a temporary in the same folder renamed over the target).
/// @return IoError naming the path on failure; the previous file, if any, is then untouched.
Status writeFileAtomic(const std::string& path, std::span<const uint8_t> bytes);
/// Same for text.
Status writeFileAtomic(const std::string& path, const std::string& text);
/// fsyncs a file or a folder (a folder after a rename in it, so the rename survives a power cut).
/// @return IoError naming the path.
Status syncPath(const std::string& path);
/// Reads a whole file. @return NotFound / IoError naming the path.
Expected<std::string> readFile(const std::string& path);

}  // namespace tread
