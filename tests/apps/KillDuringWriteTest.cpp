// Issue 13, part 6: SIGKILL at random moments during calibrate, features, classify and bag convert, and a
// file-size limit (ulimit -f) during a write, leave the complete previous output or none: never a partial
// file, never a stray temporary. Tiny inputs (a 2 s simulated bag) keep each run, and so the test, short.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <random>
#include <thread>

#include <gtest/gtest.h>

#include "SmallBag.hpp"
#include "TestData.hpp"
#include "tread/io/Bag.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;
using test::shellQuote;

// The 20 kills per command in the Release run; under the sanitizers (five times slower per start) a
// few kills cover the same code paths for memory errors, and the CI budget goes to the fuzzers instead.
#ifdef TREAD_SANITIZE_BUILD
constexpr int kKills = 5;
#else
constexpr int kKills = 20;
#endif

/// Runs `tread <args>` in a child and kills it with SIGKILL after `delay`.
void runAndKill(const std::string& args, std::chrono::microseconds delay) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c",
            ("exec " + shellQuote(test::treadExecutable()) + " " + args + " >/dev/null 2>&1").c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::this_thread::sleep_for(delay);
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
}

/// Microseconds of one complete run.
int64_t timeRun(const std::string& args) {
  const auto start = std::chrono::steady_clock::now();
  const auto r = test::runTread(args);
  EXPECT_EQ(r.exit_code, 0) << args << ": " << r.err;
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - start)
      .count();
}

/// A command that writes `outputs` (files in the fixture's folder) and gives the same bytes every run.
void killRepeatedly(const test::SmallBag& f, const std::string& args, const std::vector<std::string>& outputs,
                    uint32_t seed) {
  const int64_t full = timeRun(args);
  std::vector<std::string> reference;
  for (const auto& o : outputs) reference.push_back(test::readBytes(f.tmp / o));
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int64_t> when(0, full * 21 / 20);
  for (int k = 0; k < kKills; ++k) {
    runAndKill(args, std::chrono::microseconds(when(rng)));
    for (size_t i = 0; i < outputs.size(); ++i)
      ASSERT_EQ(test::readBytes(f.tmp / outputs[i]), reference[i]) << "kill " << k << ": " << outputs[i];
  }
  // Nothing beside the outputs once a later run has completed: no temporary it could trip over. The writers'
  // temporaries are unnamed until commit, which links the file to a temporary name and renames that over the
  // output; a kill in the microseconds between the two leaves the named temporary (POSIX has no way to link
  // an unnamed file over an existing one), and the next writer of that output removes it (io/AtomicFileTest).
  timeRun(args);
  for (size_t i = 0; i < outputs.size(); ++i)
    EXPECT_EQ(test::readBytes(f.tmp / outputs[i]), reference[i]) << "after a complete run: " << outputs[i];
  std::vector<std::string> keep = {"scene.yaml", "bag", "robot.yaml", "sensor.yaml"};
  keep.insert(keep.end(), outputs.begin(), outputs.end());
  EXPECT_EQ(test::strayEntries(f.tmp.path(), keep), std::vector<std::string>{});
}

TEST(KillDuringWrite, CalibrateLeavesThePreviousCalibration) {
  test::SmallBag f(2.0);
  ASSERT_FALSE(HasFailure());
  killRepeatedly(f,
                 "calibrate " + f.inputs() + " --min-static 0.5 --out " + shellQuote(f.tmp / "CALIB.yaml") +
                     " --plot " + shellQuote(f.tmp / "calib.png"),
                 {"CALIB.yaml", "calib.png"}, 1);
}

TEST(KillDuringWrite, FeaturesLeavesThePreviousTables) {
  test::SmallBag f(2.0);
  ASSERT_FALSE(HasFailure());
  killRepeatedly(f,
                 "features " + f.inputs() + " --out " + shellQuote(f.tmp / "f.tbt") + " --csv " +
                     shellQuote(f.tmp / "f.csv"),
                 {"f.tbt", "f.csv"}, 2);
}

TEST(KillDuringWrite, ClassifyLeavesThePreviousPredictions) {
  test::SmallBag f(2.0);
  ASSERT_FALSE(HasFailure());
  killRepeatedly(f, "classify --method baseline " + f.inputs() + " --out " + shellQuote(f.tmp / "p.tbt"),
                 {"p.tbt"}, 3);
}

TEST(KillDuringWrite, BagConvertLeavesNoBagOrAWholeOne) {
  test::SmallBag f(2.0);
  ASSERT_FALSE(HasFailure());
  const fs::path out = f.tmp / "converted";
  const std::string args = "bag convert " + shellQuote(f.bag) + " " + shellQuote(out);
  const int64_t full = timeRun(args);
  auto whole = BagReader::open(out.string());
  ASSERT_TRUE(whole) << whole.status().message();
  const auto count = [](BagReader& r) {
    int64_t n = 0;
    BagMessage m;
    for (auto more = r.next(m); more && *more; more = r.next(m)) ++n;
    return n;
  };
  const int64_t messages = count(**whole);
  ASSERT_GT(messages, 0);
  std::mt19937 rng(4);
  std::uniform_int_distribution<int64_t> when(0, full * 21 / 20);
  for (int k = 0; k < kKills; ++k) {
    fs::remove_all(out);
    runAndKill(args, std::chrono::microseconds(when(rng)));
    if (!fs::exists(out)) continue;
    auto b = BagReader::open(out.string());
    ASSERT_TRUE(b) << "kill " << k << ": " << b.status().message();
    EXPECT_EQ(count(**b), messages) << "kill " << k;
  }
  fs::remove_all(out);
  timeRun(args);  // cleans what the killed runs left beside the output
  EXPECT_EQ(test::strayEntries(f.tmp.path(), {"scene.yaml", "bag", "robot.yaml", "sensor.yaml", "converted"}),
            std::vector<std::string>{});
}

/// `sh -c 'ulimit -f BLOCKS; exec tread ARGS'`: exit 2, or killed by SIGXFSZ; never exit 1 or 0.
void expectSizeLimitRefused(const std::string& args, const std::string& what) {
  const std::string cmd =
      "ulimit -f 16; exec " + shellQuote(test::treadExecutable()) + " " + args + " >/dev/null 2>&1";
  const int rc = std::system(("sh -c " + shellQuote(cmd) + " 2>/dev/null").c_str());
  const bool by_signal = WIFSIGNALED(rc) || (WIFEXITED(rc) && WEXITSTATUS(rc) == 128 + SIGXFSZ);
  EXPECT_TRUE(by_signal || (WIFEXITED(rc) && WEXITSTATUS(rc) == 2)) << what << ": status " << rc;
}

TEST(KillDuringWrite, AFileSizeLimitLeavesThePreviousOutput) {
  test::SmallBag f(2.0);
  ASSERT_FALSE(HasFailure());
  const std::string features = "features " + f.inputs() + " --out " + shellQuote(f.tmp / "f.tbt");
  timeRun(features);
  const std::string before = test::readBytes(f.tmp / "f.tbt");
  ASSERT_GT(before.size(), 16u * 1024u);
  expectSizeLimitRefused(features, "features");
  EXPECT_EQ(test::readBytes(f.tmp / "f.tbt"), before);
  expectSizeLimitRefused("bag convert " + shellQuote(f.bag) + " " + shellQuote(f.tmp / "converted"),
                         "bag convert");
  EXPECT_FALSE(fs::exists(f.tmp / "converted"));
  // The next run removes what the limited bag writer left (its process is gone).
  timeRun("bag convert " + shellQuote(f.bag) + " " + shellQuote(f.tmp / "converted"));
  EXPECT_EQ(test::strayEntries(f.tmp.path(),
                               {"scene.yaml", "bag", "robot.yaml", "sensor.yaml", "f.tbt", "converted"}),
            std::vector<std::string>{});
}

}  // namespace
}  // namespace tread
