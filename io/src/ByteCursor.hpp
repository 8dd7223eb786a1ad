#pragma once
/// @file ByteCursor.hpp
/// Bounds-checked little-endian reader over a byte range, for MCAP records (private to the io module).

#include <cstdint>
#include <cstring>
#include <map>
#include <span>
#include <string>

#include "tread/core/Status.hpp"

namespace tread {

/// Reads fixed-width little-endian integers, length-prefixed strings and byte ranges. Any read past the
/// end throws StatusError(BadInput) with `what` (e.g. "Channel record") in the message.
class ByteCursor {
 public:
  ByteCursor(std::span<const uint8_t> data, std::string what) : data_(data), what_(std::move(what)) {}

  uint8_t u8() { return scalar<uint8_t>(); }
  uint16_t u16() { return scalar<uint16_t>(); }
  uint32_t u32() { return scalar<uint32_t>(); }
  uint64_t u64() { return scalar<uint64_t>(); }
  /// uint32 length + bytes.
  std::string string();
  /// `n` raw bytes.
  std::span<const uint8_t> bytes(uint64_t n);
  /// Map<string, string> (uint32 byte length, then entries).
  std::map<std::string, std::string> stringMap();
  size_t position() const { return pos_; }
  size_t remaining() const { return data_.size() - pos_; }

 private:
  template <typename T>
  T scalar() {
    auto b = bytes(sizeof(T));
    T v;
    std::memcpy(&v, b.data(), sizeof(T));
    return v;
  }

  std::span<const uint8_t> data_;
  std::string what_;
  size_t pos_ = 0;
};

}  // namespace tread
