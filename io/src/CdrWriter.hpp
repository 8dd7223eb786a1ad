#pragma once
/// @file CdrWriter.hpp
/// Writer of one XCDR1 little-endian payload (private to the io module).

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace tread {

/// Appends primitives, strings and sequences after the encapsulation header 00 01 00 00, padding to
/// each primitive's natural alignment relative to the end of the header (XCDR1, as rosbag2 writes).
class CdrWriter {
 public:
  CdrWriter();

  void u8(uint8_t v) { bytes_.push_back(v); }
  void boolean(bool v) { u8(v ? 1 : 0); }
  void i8(int8_t v) { u8(static_cast<uint8_t>(v)); }
  void u32(uint32_t v) { scalar(v); }
  void i32(int32_t v) { scalar(v); }
  void f32(float v) { scalar(v); }
  void f64(double v) { scalar(v); }
  void string(const std::string& s);
  /// builtin_interfaces/Time from nanoseconds (floor division, so nanosec is in [0, 1e9)).
  void time(int64_t ns);
  template <typename T>
  void primitiveSequence(const std::vector<T>& v) {
    u32(static_cast<uint32_t>(v.size()));
    if (v.empty()) return;
    align(sizeof(T));
    const size_t at = bytes_.size();
    bytes_.resize(at + v.size() * sizeof(T));
    std::memcpy(bytes_.data() + at, v.data(), v.size() * sizeof(T));
  }
  /// @return the payload, header included.
  std::vector<uint8_t> take() { return std::move(bytes_); }

 private:
  template <typename T>
  void scalar(T v) {
    align(sizeof(T));
    const size_t at = bytes_.size();
    bytes_.resize(at + sizeof(T));
    std::memcpy(bytes_.data() + at, &v, sizeof(T));
  }
  void align(size_t n);

  std::vector<uint8_t> bytes_;
};

}  // namespace tread
