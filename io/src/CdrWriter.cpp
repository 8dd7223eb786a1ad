#include "CdrWriter.hpp"

namespace tread {

namespace {
constexpr size_t kHeaderBytes = 4;
}  // namespace

CdrWriter::CdrWriter() : bytes_{0x00, 0x01, 0x00, 0x00} {}

void CdrWriter::align(size_t n) {
  const size_t rel = bytes_.size() - kHeaderBytes;
  bytes_.resize(bytes_.size() + (n - rel % n) % n, 0);
}

void CdrWriter::string(const std::string& s) {
  u32(static_cast<uint32_t>(s.size() + 1));
  bytes_.insert(bytes_.end(), s.begin(), s.end());
  bytes_.push_back(0);
}

void CdrWriter::time(int64_t ns) {
  int64_t sec = ns / 1000000000LL;
  int64_t nsec = ns % 1000000000LL;
  if (nsec < 0) {
    nsec += 1000000000LL;
    sec -= 1;
  }
  i32(static_cast<int32_t>(sec));
  u32(static_cast<uint32_t>(nsec));
}

}  // namespace tread
