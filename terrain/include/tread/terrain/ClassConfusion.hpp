#pragma once
/// @file ClassConfusion.hpp
/// A confusion matrix over N classes (rows truth, columns predicted) and its row-normalised table, in the
/// form of the terrain-adaptive paper's Table II.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

namespace tread {

template <int N>
struct ClassConfusion {
  std::array<std::array<int64_t, N>, N> counts{};  ///< counts[truth][predicted]

  int64_t rowTotal(int truth) const {
    int64_t n = 0;
    for (int64_t v : counts[static_cast<size_t>(truth)]) n += v;
    return n;
  }
  /// counts / row total (NaN for an empty row).
  double rate(int truth, int predicted) const {
    const int64_t n = rowTotal(truth);
    return n > 0 ? static_cast<double>(counts[static_cast<size_t>(truth)][static_cast<size_t>(predicted)]) /
                       static_cast<double>(n)
                 : std::nan("");
  }
  /// The row-normalised table with the row totals. @param names one per class.
  std::string table(const std::array<const char*, N>& names) const {
    // Columns as wide as the longest name (at least 7), so that the rates stand under their names.
    int width = 7;
    for (const char* n : names) width = std::max(width, static_cast<int>(std::string(n).size()));
    std::string s = "truth \\ predicted  ";
    char buf[160];
    for (const char* n : names) {
      std::snprintf(buf, sizeof buf, " %-*s", width, n);
      s += buf;
    }
    s += " (n)\n";
    for (int t = 0; t < N; ++t) {
      std::snprintf(buf, sizeof buf, "%-19s", names[static_cast<size_t>(t)]);
      s += buf;
      for (int p = 0; p < N; ++p) {
        std::snprintf(buf, sizeof buf, " %-*.3f", width, rate(t, p));
        s += buf;
      }
      std::snprintf(buf, sizeof buf, " (%lld)\n", static_cast<long long>(rowTotal(t)));
      s += buf;
    }
    return s;
  }
};

}  // namespace tread
