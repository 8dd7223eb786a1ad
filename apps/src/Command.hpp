#pragma once
/// @file Command.hpp
/// Self-registering subcommands of the `tread` program.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "tread/core/Status.hpp"

namespace tread::app {

/// Exit codes: 0 success, 2 bad input or usage, 1 internal error.
inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;
inline constexpr int kExitBadInput = 2;

/// One `tread <name>` command.
class Command {
 public:
  virtual ~Command() = default;
  virtual std::string name() const = 0;
  virtual std::string description() const = 0;
  /// Declares the options on the command's own CLI11 subcommand (nested subcommands allowed).
  virtual void setup(CLI::App& sub) = 0;
  /// Runs after a successful parse. @return the exit code.
  virtual int run(CLI::App& sub) = 0;
};

using CommandFactory = std::function<std::unique_ptr<Command>()>;

/// Adds a command factory; call from a namespace-scope initializer in the command's file.
bool registerCommand(CommandFactory factory);
std::vector<CommandFactory>& commandFactories();

/// Prints a Status as one line on stderr (line breaks in the message folded) and maps it to an exit code
/// (BadInput/NotFound -> 2, else 1).
int reportStatus(const Status& status);
/// `message` with its line breaks (and the indentation after them) folded into single spaces.
std::string oneLine(const std::string& message);

}  // namespace tread::app
