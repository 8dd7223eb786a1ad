#pragma once
/// @file NumberText.hpp
/// The two ways tread prints a number: exactly (files that must read back to the same value) and briefly
/// (messages for people).

#include <string>

namespace tread {

/// The shortest text that reads back to exactly `v` (std::to_chars): 0.1 stays "0.1".
std::string roundTripText(double v);
/// Nine significant digits (printf %.9g): enough to tell values apart in a message, short enough to read.
std::string messageText(double v);

}  // namespace tread
