// The program's entry point (apps/src/main.cpp): `tread --help` lists every command, in the order of a user's
// work whatever order the build links the command files in (the program is a unity build).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "TestData.hpp"

namespace tread {
namespace {

TEST(MainCli, TheHelpListsEveryCommandInTheOrderOfAUsersWork) {
  const auto r = test::runTread("--help");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto listed = r.out.find("Subcommands:");
  ASSERT_NE(listed, std::string::npos) << r.out;
  const std::vector<std::string> order = {"simulate", "calibrate", "sensor",     "features",
                                          "collect",  "train",     "boundaries", "plot-boundary",
                                          "classify", "eval",      "terrain3d",  "bag"};
  size_t at = listed;
  for (const auto& name : order) {
    const auto found = r.out.find("\n  " + name + " ", at);
    ASSERT_NE(found, std::string::npos) << name << " missing or out of order in:\n" << r.out;
    at = found + 1;
  }
  // Nothing else: one line per command after the heading.
  int lines = 0;
  for (size_t i = listed; i < r.out.size(); ++i)
    lines += r.out[i] == '\n' && r.out.compare(i, 3, "\n  ") == 0;
  EXPECT_EQ(lines, static_cast<int>(order.size())) << r.out;
}

TEST(MainCli, AnUnknownCommandIsOneLineNamingIt) {
  auto r = test::runTread("bogus --bag x");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown command 'bogus'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("classify"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  // A known command's own parse error is CLI11's message, as before.
  r = test::runTread("classify --no-such-option");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.find("unknown command"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace tread
