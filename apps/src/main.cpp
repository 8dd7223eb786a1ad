// tread: terrain traversability from a tilted 2D lidar. This file only dispatches to the commands.
#include <algorithm>
#include <array>
#include <iostream>
#include <string_view>

#include "Command.hpp"
#include "HeldStderr.hpp"
#include "tread/core/JoinedText.hpp"

namespace tread::app {

std::vector<CommandFactory>& commandFactories() {
  static std::vector<CommandFactory> factories;
  return factories;
}

bool registerCommand(CommandFactory factory) {
  commandFactories().push_back(std::move(factory));
  return true;
}

std::string oneLine(const std::string& message) {
  // Some libraries (sqlite's "malformed database schema") report over several lines; the promise is one
  // line per error, so line breaks and the indentation after them fold into one space.
  std::string out;
  out.reserve(message.size());
  bool gap = false;
  for (const char c : message) {
    if (c == '\n' || c == '\r') {
      gap = true;
      continue;
    }
    if (gap && (c == ' ' || c == '\t')) continue;
    if (gap && !out.empty()) out += ' ';
    gap = false;
    out += c;
  }
  return out;
}

namespace {

/// Where `tread --help` lists a command: in the order of a user's work, not in the order the program's files
/// happen to register themselves at start-up (which the build decides).
size_t helpRank(const std::string& name) {
  static constexpr std::array<std::string_view, 12> kOrder = {
      "simulate",   "calibrate",     "sensor",   "features", "collect",   "train",
      "boundaries", "plot-boundary", "classify", "eval",     "terrain3d", "bag"};
  return static_cast<size_t>(std::find(kOrder.begin(), kOrder.end(), name) - kOrder.begin());
}

}  // namespace

int reportStatus(const Status& status) {
  if (status.isOk()) return kExitOk;
  std::cerr << "tread: " << oneLine(status.message()) << "\n";
  const bool bad_input = status.code() == StatusCode::BadInput || status.code() == StatusCode::NotFound ||
                         status.code() == StatusCode::Unsupported;
  return bad_input ? kExitBadInput : kExitInternal;
}

}  // namespace tread::app

int main(int argc, char** argv) {
  using namespace tread::app;
  CLI::App app{"tread: terrain traversability for mobile robots from a tilted 2D lidar"};
  app.set_version_flag("--version", std::string("tread ") + TREAD_VERSION);
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose,
               "With a run refused as bad input, print the warnings written before the refusal too");
  app.require_subcommand(1);
  std::vector<std::unique_ptr<Command>> made;
  for (auto& factory : commandFactories()) made.push_back(factory());
  std::stable_sort(made.begin(), made.end(), [](const auto& a, const auto& b) {
    return std::pair(helpRank(a->name()), a->name()) < std::pair(helpRank(b->name()), b->name());
  });
  std::vector<std::pair<std::unique_ptr<Command>, CLI::App*>> commands;
  for (auto& cmd : made) {
    CLI::App* sub = app.add_subcommand(cmd->name(), cmd->description());
    cmd->setup(*sub);
    commands.emplace_back(std::move(cmd), sub);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // CLI11 says "A subcommand is required" for `tread bogus`: name the word it did not know instead.
    if (argc > 1 && argv[1][0] != '-' && std::none_of(commands.begin(), commands.end(), [&](const auto& c) {
          return c.first->name() == argv[1];
        })) {
      const std::string known =
          tread::joinedText(commands, ", ", [](const auto& c) { return c.first->name(); });
      std::cerr << "tread: unknown command '" << argv[1] << "' (commands: " << known
                << "; see tread --help)\n";
      return kExitBadInput;
    }
    std::cerr << "tread: " << e.what() << "\n";
    return kExitBadInput;
  }
  // Warnings written while the inputs load are held until the work starts (HeldStderr.hpp): a run refused
  // as bad input then prints its one error line alone.
  HeldStderr held(std::cerr.rdbuf());
  std::cerr.rdbuf(&held);
  setHeldStderr(&held);
  int exit_code = kExitInternal;
  try {
    for (auto& [cmd, sub] : commands)
      if (sub->parsed()) {
        exit_code = cmd->run(*sub);
        break;
      }
  } catch (const tread::StatusError& e) {
    exit_code = reportStatus(e.status());
  } catch (const std::exception& e) {
    std::cerr << "tread: internal error: " << oneLine(e.what()) << "\n";
    exit_code = kExitInternal;
  }
  held.finish(exit_code, verbose);
  setHeldStderr(nullptr);
  std::cerr.rdbuf(held.realBuffer());
  return exit_code;
}
