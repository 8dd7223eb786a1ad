#pragma once
/// @file ChunkCodec.hpp
/// MCAP chunk compression: "" (none), "lz4" (LZ4 frame format) and "zstd"; and the zstd frames of rosbag2's
/// MESSAGE compression (private to the io module).

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "tread/core/Status.hpp"

struct ZSTD_DCtx_s;

namespace tread {

/// Compresses `raw` with `compression` ("", "lz4" or "zstd"). @return Unsupported for another name.
Expected<std::vector<uint8_t>> compressChunk(std::span<const uint8_t> raw, const std::string& compression);
/// Decompresses to exactly `uncompressed_size` bytes. @return BadInput if the data is corrupt or does not
/// decompress to that size, Unsupported for an unknown compression.
Expected<std::vector<uint8_t>> decompressChunk(std::span<const uint8_t> packed,
                                               const std::string& compression, uint64_t uncompressed_size);

/// Incremental decompression of zstd frames (any number of them, with or without a declared size), fed in
/// pieces: one loop for a message in memory and a storage file streamed to disk.
class ZstdStreamDecoder {
 public:
  using Sink = std::function<Status(std::span<const uint8_t>)>;
  ZstdStreamDecoder();
  /// Decompresses all of `input`, handing each decompressed block to `sink` in order.
  /// @return BadInput "corrupt zstd data: ..." for data that is not zstd, or the sink's first failure.
  Status feed(std::span<const uint8_t> input, const Sink& sink);
  /// True when the data fed so far ends where a frame ends (a stream cut inside a frame does not).
  bool atFrameEnd() const { return left_ == 0; }

 private:
  std::unique_ptr<ZSTD_DCtx_s, size_t (*)(ZSTD_DCtx_s*)> ctx_;
  std::vector<uint8_t> block_;
  size_t left_ = 0;  ///< ZSTD_decompressStream's last hint: 0 at a frame's end
};

/// True when `bytes` start with a zstd frame's magic number (0xFD2FB528, little-endian), which no CDR payload
/// can (those start with the encapsulation 00 00 or 00 01).
bool startsWithZstdFrame(std::span<const uint8_t> bytes);
/// Decompresses zstd frames whose decompressed size is not known beforehand, as rosbag2's MESSAGE
/// compression writes them, to at most `max_bytes`. @return BadInput if corrupt, truncated or larger.
Expected<std::vector<uint8_t>> decompressZstdFrames(std::span<const uint8_t> packed, uint64_t max_bytes);

}  // namespace tread
