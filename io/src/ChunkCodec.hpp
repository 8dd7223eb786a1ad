#pragma once
/// @file ChunkCodec.hpp
/// MCAP chunk compression: "" (none), "lz4" (LZ4 frame format) and "zstd" (private to the io module).

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "tread/core/Status.hpp"

namespace tread {

/// Compresses `raw` with `compression` ("", "lz4" or "zstd"). @return Unsupported for another name.
Expected<std::vector<uint8_t>> compressChunk(std::span<const uint8_t> raw, const std::string& compression);
/// Decompresses to exactly `uncompressed_size` bytes. @return BadInput if the data is corrupt or does not
/// decompress to that size, Unsupported for an unknown compression.
Expected<std::vector<uint8_t>> decompressChunk(std::span<const uint8_t> packed,
                                               const std::string& compression, uint64_t uncompressed_size);

}  // namespace tread
