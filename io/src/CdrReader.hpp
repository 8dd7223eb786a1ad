#pragma once
/// @file CdrReader.hpp
/// Bounds-checked reader of one XCDR1 little-endian payload (private to the io module).

#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "tread/core/Status.hpp"

namespace tread {

/// Reads primitives, strings and sequences from a CDR payload that starts with the 4-byte
/// encapsulation header. Alignment is relative to the end of that header, as in XCDR1.
/// Every read is checked against the payload: a short payload throws StatusError(BadInput), so a
/// decoder never reads past the buffer. The decode* functions catch it and return a Status.
class CdrReader {
 public:
  /// @param payload the whole serialized message including the encapsulation header.
  /// @throw StatusError BadInput if the header is missing or not CDR little-endian.
  explicit CdrReader(std::span<const uint8_t> payload);

  uint8_t u8();
  bool boolean();
  int8_t i8() { return static_cast<int8_t>(u8()); }
  uint16_t u16() { return scalar<uint16_t>(); }
  uint32_t u32() { return scalar<uint32_t>(); }
  int32_t i32() { return scalar<int32_t>(); }
  uint64_t u64() { return scalar<uint64_t>(); }
  float f32() { return scalar<float>(); }
  double f64() { return scalar<double>(); }
  /// uint32 length including the terminating NUL, the bytes, the NUL.
  std::string string();
  /// builtin_interfaces/Time (int32 sec, uint32 nanosec) as nanoseconds.
  int64_t time();
  /// Reads a sequence length and checks that `count * min_element_bytes` bytes remain.
  uint32_t sequenceLength(size_t min_element_bytes);
  /// A sequence of a fixed-size primitive (float32[], uint8[], ...).
  /// @param max_count the largest accepted length (core/Limits.hpp), checked before allocating.
  template <typename T>
  std::vector<T> primitiveSequence(uint64_t max_count = UINT64_MAX) {
    const uint32_t n = sequenceLength(sizeof(T));
    if (n > max_count)
      throw StatusError(Status::badInput("CDR sequence of " + std::to_string(n) +
                                         " elements, more than the " + std::to_string(max_count) +
                                         " accepted"));
    if (n == 0) return {};
    align(sizeof(T));
    require(static_cast<size_t>(n) * sizeof(T));
    std::vector<T> out(n);
    std::memcpy(out.data(), data_.data() + pos_, static_cast<size_t>(n) * sizeof(T));
    pos_ += static_cast<size_t>(n) * sizeof(T);
    return out;
  }
  /// Bytes left after the current position.
  size_t remaining() const { return data_.size() - pos_; }

 private:
  template <typename T>
  T scalar() {
    align(sizeof(T));
    require(sizeof(T));
    T v;
    std::memcpy(&v, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  void align(size_t n);
  void require(size_t n) const;

  std::span<const uint8_t> data_;
  size_t pos_ = 0;
};

}  // namespace tread
