#pragma once
/// @file TestData.hpp
/// Where tests find the shared real recordings, the source tree and scratch folders.

#include <filesystem>
#include <string>
#include <vector>

namespace tread::test {

/// ../shared/data beside the checkout.
std::filesystem::path sharedDataDir();
/// True if `sharedDataDir()/sub` exists.
bool haveSharedData(const std::string& sub);
/// True when running in CI (environment CI=true): then missing shared data is a failure, not a skip.
bool inCi();
/// The repository's source folder.
std::filesystem::path sourceDir();
/// Path of the built `tread` program.
std::filesystem::path treadExecutable();
/// The build folder, and the cmake program that configured it (for `cmake --install`).
std::filesystem::path binaryDir();
std::filesystem::path cmakeCommand();
/// The C++ compiler and build type of this build (a project built against its installed libraries uses them).
std::filesystem::path cxxCompiler();
std::string buildType();
/// A path single-quoted for the shell command line of runTread().
std::string shellQuote(const std::filesystem::path& p);
/// shellQuote() by a short name for command lines (`using test::q;` in a test file).
inline std::string q(const std::filesystem::path& p) {
  return shellQuote(p);
}
/// The whole file as bytes ("" when it cannot be read).
std::string readBytes(const std::filesystem::path& p);
/// Replaces the file with these bytes.
void writeBytes(const std::filesystem::path& p, const std::string& bytes);
/// `yaml` with its top-level `key` set to `value`: the key's line replaced, or appended when absent (a YAML
/// file with a key twice is refused, so a test cannot override a key by appending it).
std::string withTopLevelKey(std::string yaml, const std::string& key, const std::string& value);
/// A copy of data/scenes/indoor_hall.yaml in `dir` (hall.yaml) shortened to `seconds`, its robot path made
/// absolute so that the copy simulates from anywhere.
std::filesystem::path shortHallScene(const std::filesystem::path& dir, double seconds);
/// Names of the entries of `dir` other than `keep`: the temporaries a writer may have left behind.
std::vector<std::string> strayEntries(const std::filesystem::path& dir, const std::vector<std::string>& keep);

/// A fresh empty folder under the system temp dir, removed by the destructor.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// Result of running the `tread` program.
struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};
/// Runs a shell command line (its words shell-quoted by the caller), capturing stdout and stderr.
RunResult runCommand(const std::string& command_line);
/// Runs `tread <args>` (args are shell-quoted by the caller), capturing stdout and stderr.
RunResult runTread(const std::string& args);
/// Runs `tread <args>` and returns whether it exited 0; any other exit records a non-fatal test failure that
/// names the command and its stderr (for test bodies that run a chain of commands).
bool runTreadOk(const std::string& args);

}  // namespace tread::test

/// Skips the test when the shared data folder is absent, or fails it in CI (where it must be present).
#define TREAD_REQUIRE_SHARED_DATA(sub)                                             \
  do {                                                                             \
    if (!::tread::test::haveSharedData(sub)) {                                     \
      if (::tread::test::inCi()) FAIL() << "shared data missing in CI: " << (sub); \
      GTEST_SKIP() << "shared data not present: " << (sub);                        \
    }                                                                              \
  } while (0)
