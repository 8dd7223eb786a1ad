// `cmake --install`: the program and the shipped descriptions and configurations under a prefix, at the
// paths they have in the repository, so that an installed robot file still finds the files it names and the
// installed program runs a command from any folder (doc/install.md).
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "TestData.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;
using test::q;

TEST(Install, TheProgramAndItsShippedFilesRunFromThePrefix) {
  test::TempDir dir;
  const fs::path prefix = dir / "prefix";
  const test::RunResult install = test::runCommand(q(test::cmakeCommand()) + " --install " +
                                                   q(test::binaryDir()) + " --prefix " + q(prefix));
  ASSERT_EQ(install.exit_code, 0) << install.out << install.err;
  const fs::path tread = prefix / "bin" / "tread";
  const fs::path share = prefix / "share" / "tread";
  ASSERT_TRUE(fs::exists(tread));
  // Every shipped configuration, byte for byte, where the repository has it.
  for (const char* file :
       {"data/robots/tetra_ds.yaml", "data/sensors/urg04lx.yaml", "data/casia/corridor.yaml",
        "data/label_maps/casia.yaml", "features/config/features.yaml", "svdd/config/training.yaml",
        "baseline/config/baseline.yaml", "runtime/config/runtime.yaml", "terrain/config/terrain.yaml"}) {
    SCOPED_TRACE(file);
    ASSERT_TRUE(fs::exists(share / file));
    EXPECT_EQ(test::readBytes(share / file), test::readBytes(test::sourceDir() / file));
  }
  EXPECT_TRUE(fs::exists(prefix / "share" / "doc" / "tread" / "README.md"));
  EXPECT_TRUE(fs::exists(prefix / "share" / "doc" / "tread" / "LICENSE"));

  // The installed program, run from a folder that is neither the build nor the source, on installed files
  // only: the scene names its robot (../robots/tetra_ds.yaml) relative to itself.
  const std::string in_dir = "cd " + q(dir.path()) + " && ";
  auto run = test::runCommand(in_dir + q(tread) + " --version");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.out.rfind("tread ", 0), 0u) << run.out;
  run = test::runCommand(in_dir + q(tread) + " simulate --scene " +
                         q(share / "data/scenes/flat_urg04lx.yaml") + " --seed 1 --out flat");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  run = test::runCommand(in_dir + q(tread) + " calibrate --bag flat --robot " +
                         q(share / "data/robots/tetra_ds.yaml") + " --sensor " +
                         q(share / "data/sensors/urg04lx.yaml") + " --out calib.yaml");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(fs::exists(dir / "calib.yaml"));
}

TEST(Install, ACMakeProjectBuildsAgainstTheInstalledLibraries) {
  test::TempDir dir;
  const fs::path prefix = dir / "prefix";
  const std::string cmake = q(test::cmakeCommand());
  auto run = test::runCommand(cmake + " --install " + q(test::binaryDir()) + " --prefix " + q(prefix));
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_TRUE(fs::exists(prefix / "lib" / "cmake" / "tread" / "treadConfig.cmake"));
  EXPECT_TRUE(fs::exists(prefix / "include" / "tread" / "runtime" / "Classifier.hpp"));
  // tests/install_consumer: find_package(tread), one program linking tread::runtime and tread::sim, built
  // with this build's compiler (a sanitizer build's libraries need its run time) outside both trees.
  const fs::path build = dir / "consumer";
  run = test::runCommand(cmake + " -S " + q(test::sourceDir() / "tests" / "install_consumer") + " -B " +
                         q(build) + " -DCMAKE_PREFIX_PATH=" + q(prefix) + " -DCMAKE_CXX_COMPILER=" +
                         q(test::cxxCompiler()) + " -DCMAKE_BUILD_TYPE=" + test::buildType());
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  run = test::runCommand(cmake + " --build " + q(build));
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  run = test::runCommand("cd " + q(dir.path()) + " && " + q(build / "flat_floor_baseline") + " " +
                         q(prefix / "share" / "tread"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  // 30 s of the URG-04LX at 10 Hz on one flat floor: every scan classified, the floor beams traversable.
  long long scans = -1, beams = -1, traversable = -1, obstacle = -1, unknown = -1;
  ASSERT_EQ(std::sscanf(run.out.c_str(), "scans %lld beams %lld traversable %lld obstacle %lld unknown %lld",
                        &scans, &beams, &traversable, &obstacle, &unknown),
            5)
      << run.out;
  EXPECT_EQ(scans, 300) << run.out;
  EXPECT_EQ(traversable + obstacle + unknown, beams) << run.out;
  EXPECT_GT(traversable, 9 * obstacle) << run.out;
}

}  // namespace
}  // namespace tread
