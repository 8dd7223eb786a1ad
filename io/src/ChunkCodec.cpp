#include "ChunkCodec.hpp"

#include <lz4frame.h>
// ZSTD_decompressBound (stable since zstd 1.4.0) is in zstd.h's static-linking section; libzstd exports it.
#define ZSTD_STATIC_LINKING_ONLY
#include <zstd.h>

#include <algorithm>
#include <memory>
#include <new>

namespace tread {

namespace {
// A chunk claiming more than this is treated as corrupt rather than allocated (rosbag2 chunks are ~1 MB).
constexpr uint64_t kMaxChunkBytes = uint64_t{4} << 30;
// LZ4 turns one input byte into at most 255 output bytes (a match length grows by 255 per extension byte).
constexpr uint64_t kMaxLz4Ratio = 255;
}  // namespace

Expected<std::vector<uint8_t>> compressChunk(std::span<const uint8_t> raw, const std::string& compression) {
  if (compression.empty()) return std::vector<uint8_t>(raw.begin(), raw.end());
  if (compression == "lz4") {
    LZ4F_preferences_t prefs{};
    prefs.frameInfo.contentSize = raw.size();
    std::vector<uint8_t> out(LZ4F_compressFrameBound(raw.size(), &prefs));
    const size_t n = LZ4F_compressFrame(out.data(), out.size(), raw.data(), raw.size(), &prefs);
    if (LZ4F_isError(n))
      return Status::internal(std::string("lz4 compression failed: ") + LZ4F_getErrorName(n));
    out.resize(n);
    return out;
  }
  if (compression == "zstd") {
    std::vector<uint8_t> out(ZSTD_compressBound(raw.size()));
    const size_t n = ZSTD_compress(out.data(), out.size(), raw.data(), raw.size(), ZSTD_CLEVEL_DEFAULT);
    if (ZSTD_isError(n))
      return Status::internal(std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
    out.resize(n);
    return out;
  }
  return Status::unsupported("unknown chunk compression '" + compression + "' (none, lz4, zstd)");
}

Expected<std::vector<uint8_t>> decompressChunk(std::span<const uint8_t> packed,
                                               const std::string& compression, uint64_t uncompressed_size) {
  if (uncompressed_size > kMaxChunkBytes)
    return Status::badInput("chunk claims " + std::to_string(uncompressed_size) + " uncompressed bytes");
  if (compression.empty()) {
    if (packed.size() != uncompressed_size)
      return Status::badInput("uncompressed chunk holds " + std::to_string(packed.size()) +
                              " bytes, header says " + std::to_string(uncompressed_size));
    return std::vector<uint8_t>(packed.begin(), packed.end());
  }
  if (compression != "zstd" && compression != "lz4")
    return Status::unsupported("unknown chunk compression '" + compression + "'");
  // The declared size must be one the compressed bytes can produce, checked before allocating: a few bytes
  // of a corrupt chunk must not make the reader allocate and clear gigabytes.
  if (compression == "zstd") {
    const unsigned long long bound = ZSTD_decompressBound(packed.data(), packed.size());
    if (bound == ZSTD_CONTENTSIZE_ERROR) return Status::badInput("zstd chunk is corrupt: not zstd frames");
    if (uncompressed_size > bound)
      return Status::badInput("zstd chunk of " + std::to_string(packed.size()) +
                              " bytes decompresses to at most " + std::to_string(bound) +
                              " bytes, header says " + std::to_string(uncompressed_size));
  } else if (uncompressed_size / kMaxLz4Ratio > packed.size()) {
    return Status::badInput("lz4 chunk of " + std::to_string(packed.size()) +
                            " bytes cannot decompress to the " + std::to_string(uncompressed_size) +
                            " bytes its header says");
  }
  std::vector<uint8_t> out(static_cast<size_t>(uncompressed_size));
  if (compression == "zstd") {
    const size_t n = ZSTD_decompress(out.data(), out.size(), packed.data(), packed.size());
    if (ZSTD_isError(n))
      return Status::badInput(std::string("zstd chunk is corrupt: ") + ZSTD_getErrorName(n));
    if (n != uncompressed_size)
      return Status::badInput("zstd chunk decompressed to " + std::to_string(n) + " bytes, header says " +
                              std::to_string(uncompressed_size));
    return out;
  }
  if (compression == "lz4") {
    LZ4F_dctx* ctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION)))
      return Status::internal("cannot create an lz4 decompression context");
    size_t in_pos = 0, out_pos = 0;
    size_t hint = 1;
    while (hint != 0 && in_pos < packed.size()) {
      size_t in_n = packed.size() - in_pos;
      size_t out_n = out.size() - out_pos;
      hint = LZ4F_decompress(ctx, out.data() + out_pos, &out_n, packed.data() + in_pos, &in_n, nullptr);
      if (LZ4F_isError(hint)) {
        LZ4F_freeDecompressionContext(ctx);
        return Status::badInput(std::string("lz4 chunk is corrupt: ") + LZ4F_getErrorName(hint));
      }
      in_pos += in_n;
      out_pos += out_n;
      // No progress with room left means the frame wants more output than the header declared.
      if (in_n == 0 && out_n == 0) break;
    }
    LZ4F_freeDecompressionContext(ctx);
    if (hint != 0 || out_pos != uncompressed_size)
      return Status::badInput("lz4 chunk decompressed to " + std::to_string(out_pos) + " bytes (frame " +
                              (hint != 0 ? "incomplete" : "complete") + "), header says " +
                              std::to_string(uncompressed_size));
    return out;
  }
  return Status::unsupported("unknown chunk compression '" + compression + "'");
}

bool startsWithZstdFrame(std::span<const uint8_t> bytes) {
  return bytes.size() >= 4 && bytes[0] == 0x28 && bytes[1] == 0xB5 && bytes[2] == 0x2F && bytes[3] == 0xFD;
}

Expected<std::vector<uint8_t>> decompressZstdFrames(std::span<const uint8_t> packed, uint64_t max_bytes) {
  // Malformed frames are refused before anything grows. The bound trusts a frame's declared size, so the
  // reserve is also capped by the packed size (a few bytes may declare 256 MiB); the vector grows past it if
  // the data really holds more, and max_bytes stops it.
  const unsigned long long bound = ZSTD_decompressBound(packed.data(), packed.size());
  if (bound == ZSTD_CONTENTSIZE_ERROR) return Status::badInput("not zstd frames, or corrupt ones");
  constexpr unsigned long long kReserveRatio = 16;
  std::vector<uint8_t> out;
  out.reserve(static_cast<size_t>(
      std::min({bound, static_cast<unsigned long long>(max_bytes), kReserveRatio * packed.size()})));
  ZstdStreamDecoder decoder;
  const Status s = decoder.feed(packed, [&](std::span<const uint8_t> block) {
    if (out.size() + block.size() > max_bytes)
      return Status::badInput("zstd data decompresses to more than " + std::to_string(max_bytes) + " bytes");
    out.insert(out.end(), block.begin(), block.end());
    return Status::ok();
  });
  if (!s) return s;
  if (!decoder.atFrameEnd()) return Status::badInput("zstd data ends inside a frame (truncated)");
  return out;
}

ZstdStreamDecoder::ZstdStreamDecoder()
    : ctx_(ZSTD_createDCtx(), ZSTD_freeDCtx), block_(ZSTD_DStreamOutSize()) {
  if (!ctx_) throw std::bad_alloc();
}

Status ZstdStreamDecoder::feed(std::span<const uint8_t> input, const Sink& sink) {
  if (input.empty()) return Status::ok();  // no call: with no input zstd would hint at a next frame's header
  ZSTD_inBuffer in{input.data(), input.size(), 0};
  while (true) {
    ZSTD_outBuffer out{block_.data(), block_.size(), 0};
    left_ = ZSTD_decompressStream(ctx_.get(), &out, &in);
    if (ZSTD_isError(left_))
      return Status::badInput(std::string("corrupt zstd data: ") + ZSTD_getErrorName(left_));
    if (out.pos > 0)
      if (Status s = sink({block_.data(), out.pos}); !s) return s;
    // Done once the input is consumed and nothing waits in the context: the block was not filled, or the
    // frame ended with it. (Calling again with no input at a frame's end would start on the next frame's
    // header, and its size hint would read as a frame cut short.)
    if (in.pos == in.size && (out.pos < out.size || left_ == 0)) return Status::ok();
  }
}

}  // namespace tread
