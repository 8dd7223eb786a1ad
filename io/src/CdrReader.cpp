#include "CdrReader.hpp"

#include "tread/core/Limits.hpp"

namespace tread {

namespace {
// Encapsulation header size; alignment counts from its end (XCDR1).
constexpr size_t kHeaderBytes = 4;
}  // namespace

CdrReader::CdrReader(std::span<const uint8_t> payload) : data_(payload) {
  if (data_.size() < kHeaderBytes)
    throw StatusError(Status::badInput("CDR payload of " + std::to_string(data_.size()) +
                                       " bytes is shorter than its 4-byte encapsulation header"));
  // 0x0001 = CDR_LE; 0x0000 would be big-endian, which rosbag2 on little-endian hosts never writes.
  if (data_[0] != 0x00 || data_[1] != 0x01)
    throw StatusError(Status::badInput("CDR payload has encapsulation " + std::to_string(data_[0]) + " " +
                                       std::to_string(data_[1]) + ", expected 0 1 (little-endian CDR)"));
  pos_ = kHeaderBytes;
}

void CdrReader::align(size_t n) {
  const size_t rel = pos_ - kHeaderBytes;
  const size_t pad = (n - rel % n) % n;
  require(pad);
  pos_ += pad;
}

void CdrReader::require(size_t n) const {
  if (n > data_.size() - pos_)
    throw StatusError(Status::badInput(
        "CDR payload truncated: needs " + std::to_string(n) + " bytes at offset " + std::to_string(pos_) +
        " but only " + std::to_string(data_.size() - pos_) + " remain of " + std::to_string(data_.size())));
}

uint8_t CdrReader::u8() {
  require(1);
  return data_[pos_++];
}

bool CdrReader::boolean() {
  return u8() != 0;
}

std::string CdrReader::string() {
  const uint32_t n = u32();
  if (n > kMaxMessageStringBytes)
    throw StatusError(Status::badInput("CDR string of " + std::to_string(n) + " bytes, more than the " +
                                       std::to_string(kMaxMessageStringBytes) + " bytes accepted"));
  require(n);
  std::string s(reinterpret_cast<const char*>(data_.data() + pos_), n);
  pos_ += n;
  if (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

int64_t CdrReader::time() {
  const int32_t sec = i32();
  const uint32_t nsec = u32();
  return static_cast<int64_t>(sec) * 1000000000LL + static_cast<int64_t>(nsec);
}

uint32_t CdrReader::sequenceLength(size_t min_element_bytes) {
  const uint32_t n = u32();
  // Checked before any allocation, so a corrupt count cannot request gigabytes.
  if (min_element_bytes > 0 && static_cast<uint64_t>(n) * min_element_bytes > remaining())
    throw StatusError(Status::badInput("CDR payload declares a sequence of " + std::to_string(n) +
                                       " elements but only " + std::to_string(remaining()) +
                                       " bytes remain"));
  return n;
}

}  // namespace tread
