#pragma once
/// @file OptionChecks.hpp
/// Checks of numeric command-line options beyond CLI11's own: CLI::Range lets NaN through (every comparison
/// with NaN is false), so a number option that must be finite takes finiteIn().

#include <cmath>
#include <string>

#include <CLI/CLI.hpp>

#include "tread/core/NumberText.hpp"

namespace tread::app {

/// A finite number in [lo, hi]; CLI11 reports anything else as a usage error (exit 2).
inline CLI::Validator finiteIn(double lo, double hi) {
  const std::string range = "[" + messageText(lo) + ", " + messageText(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        double v = 0.0;
        size_t used = 0;
        try {
          v = std::stod(text, &used);
        } catch (const std::exception&) {
          return "must be a number in " + range;
        }
        if (used != text.size() || !std::isfinite(v) || v < lo || v > hi)
          return "must be a number in " + range;
        return "";
      },
      range);
}

/// A whole number in [0, 2^64 - 1], digits only (CLI11 would saturate 99999999999999999999 to 2^64 - 1 and
/// take "-1" as 2^64 - 1): seeds.
inline CLI::Validator unsigned64() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const bool digits =
            !text.empty() && text.find_first_not_of("0123456789") == std::string::npos && text.size() <= 20;
        if (!digits || (text.size() == 20 && text > "18446744073709551615"))
          return "must be a whole number in [0, 18446744073709551615]";
        return "";
      },
      "UINT64");
}

}  // namespace tread::app
