#pragma once
/// @file AsciiCase.hpp
/// Case-insensitive matching of names from files and bags (extensions, topic names): ASCII only, since the
/// names it compares are.

#include <cctype>
#include <string>

namespace tread {

/// `s` with the ASCII letters A-Z as a-z; every other byte as it is.
inline std::string asciiLowerCase(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace tread
