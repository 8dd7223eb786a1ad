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

}  // namespace tread::app
