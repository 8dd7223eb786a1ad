#pragma once
/// @file JoinedText.hpp
/// A list as one piece of a message ("road, grass"): the terrains of a store, the topics of a bag, the
/// files of a run.

#include <functional>
#include <ranges>
#include <string>
#include <string_view>

namespace tread {

/// The items of a range as one text, `separator` between two neighbours; each item is written as
/// `text(item)` (the item itself by default). An empty range gives "".
template <std::ranges::input_range Range, typename Text = std::identity>
std::string joinedText(const Range& items, std::string_view separator = ", ", Text text = {}) {
  std::string out;
  bool first = true;
  for (const auto& item : items) {
    if (!first) out += separator;
    out += std::invoke(text, item);
    first = false;
  }
  return out;
}

}  // namespace tread
