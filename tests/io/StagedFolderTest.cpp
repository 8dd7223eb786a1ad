#include "tread/io/StagedFolder.hpp"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "TestData.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

TEST(StagedFolder, NothingIsVisibleUntilCommitted) {
  test::TempDir dir;
  {
    auto f = StagedFolder::create((dir / "out").string());
    ASSERT_TRUE(f) << f.status().message();
    std::ofstream((fs::path((*f)->dir()) / "a.txt").string()) << "a";
    EXPECT_FALSE(fs::exists(dir / "out"));
    ASSERT_TRUE((*f)->commit());
    EXPECT_TRUE((*f)->committed());
  }
  EXPECT_EQ(test::readBytes(dir / "out/a.txt"), "a");
  EXPECT_TRUE(test::strayEntries(dir.path(), {"out"}).empty());
}

TEST(StagedFolder, ADroppedFolderLeavesNothing) {
  test::TempDir dir;
  {
    auto f = StagedFolder::create((dir / "out").string());
    ASSERT_TRUE(f);
    std::ofstream((fs::path((*f)->dir()) / "a.txt").string()) << "a";
  }
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(StagedFolder, RefusesAnExistingTargetAndAMissingParent) {
  test::TempDir dir;
  fs::create_directory(dir / "out");
  auto exists = StagedFolder::create((dir / "out").string());
  ASSERT_FALSE(exists);
  EXPECT_EQ(exists.status().code(), StatusCode::BadInput);
  EXPECT_EQ(StagedFolder::create((dir / "no/out").string()).status().code(), StatusCode::NotFound);
}

TEST(StagedFolder, AStagingFolderOfAKilledWriterIsRemovedByTheNext) {
  test::TempDir dir;
  // pid 2^22 + 1 is above Linux's pid_max limit: no such process.
  const fs::path stale = dir / ".out.partial-4194305";
  fs::create_directory(stale);
  auto f = StagedFolder::create((dir / "out").string());
  ASSERT_TRUE(f);
  EXPECT_FALSE(fs::exists(stale));
}

}  // namespace
}  // namespace tread
