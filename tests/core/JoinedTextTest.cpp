// joinedText: a list as one piece of a message.
#include "tread/core/JoinedText.hpp"

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace tread {
namespace {

struct Named {
  std::string name;
  int id = 0;
};

TEST(JoinedText, PutsTheSeparatorBetweenNeighboursOnly) {
  EXPECT_EQ(joinedText(std::vector<std::string>{}), "");
  EXPECT_EQ(joinedText(std::vector<std::string>{"road"}), "road");
  EXPECT_EQ(joinedText(std::vector<std::string>{"road", "grass", "gravel"}), "road, grass, gravel");
  EXPECT_EQ(joinedText(std::vector<std::string>{"d", "score"}, " "), "d score");
  EXPECT_EQ(joinedText(std::vector<std::string>{"", ""}), ", ") << "an empty item is still an item";
}

TEST(JoinedText, WritesEachItemAsItsTextProjection) {
  const std::vector<Named> items = {{"road", 1}, {"kerb", 2}};
  EXPECT_EQ(joinedText(items, ", ", &Named::name), "road, kerb");
  EXPECT_EQ(joinedText(items, "; ", [](const Named& n) { return n.name + "=" + std::to_string(n.id); }),
            "road=1; kerb=2");
  const std::vector<size_t> picked = {1, 0};
  EXPECT_EQ(joinedText(picked, " / ", [&](size_t i) -> const std::string& { return items[i].name; }),
            "kerb / road");
}

}  // namespace
}  // namespace tread
