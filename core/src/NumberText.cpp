#include "tread/core/NumberText.hpp"

#include <charconv>
#include <cstdio>

namespace tread {

std::string roundTripText(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string messageText(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace tread
