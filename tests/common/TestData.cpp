#include "TestData.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

namespace tread::test {

std::filesystem::path sharedDataDir() {
  if (const char* env = std::getenv("TREAD_SHARED_DATA")) return env;
  return TREAD_SHARED_DATA_DIR;
}

bool haveSharedData(const std::string& sub) {
  return std::filesystem::exists(sharedDataDir() / sub);
}

bool inCi() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) == "true";
}

std::string shellQuote(const std::filesystem::path& p) {
  std::string s(1, '\'');  // built by appending: GCC 12 warns falsely on "'" + string
  s += p.string();
  s += '\'';
  return s;
}

std::string withTopLevelKey(std::string yaml, const std::string& key, const std::string& value) {
  const std::string line = key + ": " + value + "\n";
  for (size_t at = 0; at < yaml.size();) {
    const size_t end = yaml.find('\n', at);
    const size_t stop = end == std::string::npos ? yaml.size() : end + 1;
    if (yaml.compare(at, key.size() + 1, key + ":") == 0) return yaml.replace(at, stop - at, line);
    at = stop;
  }
  if (!yaml.empty() && yaml.back() != '\n') yaml += '\n';
  return yaml + line;
}

std::filesystem::path shortHallScene(const std::filesystem::path& dir, double seconds) {
  std::ifstream in(sourceDir() / "data/scenes/indoor_hall.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::string key = "robot: ../robots/";
  text.replace(text.find(key), key.size(), "robot: " + (sourceDir() / "data/robots").string() + "/");
  text = withTopLevelKey(text, "duration", std::to_string(seconds));
  const std::filesystem::path p = dir / "hall.yaml";
  std::ofstream(p) << text;
  return p;
}

std::string readBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

void writeBytes(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::vector<std::string> strayEntries(const std::filesystem::path& dir,
                                      const std::vector<std::string>& keep) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (std::find(keep.begin(), keep.end(), name) == keep.end()) out.push_back(name);
  }
  return out;
}

std::filesystem::path sourceDir() {
  return TREAD_SOURCE_DIR;
}
std::filesystem::path treadExecutable() {
  return TREAD_EXECUTABLE;
}

std::filesystem::path binaryDir() {
  return TREAD_BINARY_DIR;
}

std::filesystem::path cmakeCommand() {
  return TREAD_CMAKE_COMMAND;
}

std::filesystem::path cxxCompiler() {
  return TREAD_CXX_COMPILER;
}

std::string buildType() {
  return TREAD_BUILD_TYPE;
}

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  std::random_device rd;
  path_ = std::filesystem::temp_directory_path() / ("tread-test-" + std::to_string(getpid()) + "-" +
                                                    std::to_string(counter++) + "-" + std::to_string(rd()));
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

namespace {
std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

RunResult runCommand(const std::string& command_line) {
  TempDir tmp;
  const auto out = tmp / "out.txt";
  const auto err = tmp / "err.txt";
  // Appended, not a chain of operator+ from a literal: g++ 12 warns falsely on that (-Wrestrict).
  std::string cmd = command_line;
  cmd.append(" >'").append(out.string()).append("' 2>'").append(err.string()).append("'");
  const int rc = std::system(cmd.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

RunResult runTread(const std::string& args) {
  return runCommand(shellQuote(treadExecutable()) + " " + args);
}

bool runTreadOk(const std::string& args) {
  const RunResult r = runTread(args);
  EXPECT_EQ(r.exit_code, 0) << args << ": " << r.err;
  return r.exit_code == 0;
}

}  // namespace tread::test
