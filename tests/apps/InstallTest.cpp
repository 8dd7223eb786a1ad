// `cmake --install`: the program and the shipped descriptions and configurations under a prefix, at the
// paths they have in the repository, so that an installed robot file still finds the files it names and the
// installed program runs a command from any folder (doc/install.md).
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

}  // namespace
}  // namespace tread
