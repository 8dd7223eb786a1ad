#include "tread/svdd/BoundaryStore.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>

#include "TestData.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

const BoundaryKey kKey{"isr-m1", "lms111-1111", "asphalt"};

/// Writes two files whose contents both carry `tag`, so a reader can tell whether a version is whole.
BoundaryStore::FileWriter taggedWriter(const std::string& tag) {
  return [tag](const std::string& dir) {
    std::ofstream(dir + "/a.txt") << tag;
    std::ofstream(dir + "/b.txt") << tag;
    return Status::ok();
  };
}

std::string readTag(const std::string& dir, const std::string& file) {
  return test::readBytes(dir + "/" + file);
}

TEST(BoundaryStore, TheVersionAfterV999999IsLoadable) {
  test::TempDir tmp;
  auto store = BoundaryStore::open((tmp / "store").string(), true);
  ASSERT_TRUE(store) << store.status().message();
  ASSERT_TRUE(store->publish(kKey, taggedWriter("one")));
  fs::rename(fs::path(store->combinationDir(kKey)) / "v000001",
             fs::path(store->combinationDir(kKey)) / "v999999");
  auto next = store->publish(kKey, taggedWriter("two"));
  ASSERT_TRUE(next) << next.status().message();
  EXPECT_EQ(fs::path(*next).filename(), "v1000000");
  auto current = store->currentDir(kKey);
  ASSERT_TRUE(current) << current.status().message();
  EXPECT_EQ(readTag(*current, "a.txt"), "two");
  EXPECT_EQ(store->versions(kKey).size(), 2u);
}

TEST(BoundaryStore, PublishMakesANewCompleteVersionCurrent) {
  test::TempDir tmp;
  auto store = BoundaryStore::open((tmp / "store").string(), true);
  ASSERT_TRUE(store) << store.status().message();
  EXPECT_EQ(store->currentDir(kKey).status().code(), StatusCode::NotFound);
  auto v1 = store->publish(kKey, taggedWriter("one"));
  ASSERT_TRUE(v1) << v1.status().message();
  auto v2 = store->publish(kKey, taggedWriter("two"));
  ASSERT_TRUE(v2) << v2.status().message();
  EXPECT_EQ(fs::path(*v1).filename(), "v000001");
  EXPECT_EQ(fs::path(*v2).filename(), "v000002");
  auto current = store->currentDir(kKey);
  ASSERT_TRUE(current);
  EXPECT_EQ(readTag(*current, "a.txt"), "two");
  const auto versions = store->versions(kKey);
  ASSERT_EQ(versions.size(), 2u);
  EXPECT_FALSE(versions[0].current);
  EXPECT_TRUE(versions[1].current);
  ASSERT_EQ(store->list().size(), 1u);
  EXPECT_EQ(store->list()[0], kKey);
  EXPECT_TRUE(test::strayEntries(store->combinationDir(kKey), {"v000001", "v000002", "current"}).empty());
}

TEST(BoundaryStore, AFailedWriterPublishesNothingAndLeavesNoStagingFolder) {
  test::TempDir tmp;
  auto store = BoundaryStore::open((tmp / "store").string(), true);
  ASSERT_TRUE(store);
  ASSERT_TRUE(store->publish(kKey, taggedWriter("good")));
  auto bad = store->publish(kKey, [](const std::string& dir) {
    std::ofstream(dir + "/a.txt") << "half";
    return Status::badInput("samples.bin: NaN in feature d");
  });
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.status().code(), StatusCode::BadInput);
  EXPECT_EQ(readTag(*store->currentDir(kKey), "a.txt"), "good");
  EXPECT_TRUE(test::strayEntries(store->combinationDir(kKey), {"v000001", "current"}).empty());
}

TEST(BoundaryStore, RefusesAFileAsStoreAndKeysThatCannotNameAFolder) {
  test::TempDir tmp;
  test::writeBytes(tmp / "file", "x");
  auto s = BoundaryStore::open((tmp / "file").string(), true);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.status().code(), StatusCode::BadInput);
  EXPECT_NE(s.status().message().find("not a folder"), std::string::npos);
  EXPECT_EQ(BoundaryStore::open((tmp / "absent").string(), false).status().code(), StatusCode::NotFound);
  // A place where no folder can be made (under a file; /proc) is the user's to fix: BadInput, not IoError.
  EXPECT_EQ(BoundaryStore::open((tmp / "file" / "store").string(), true).status().code(),
            StatusCode::BadInput);
  if (fs::is_directory("/proc")) {
    EXPECT_EQ(BoundaryStore::open("/proc/tread-store", true).status().code(), StatusCode::BadInput);
  }
  auto store = BoundaryStore::open((tmp / "store").string(), true);
  ASSERT_TRUE(store);
  for (const std::string& bad :
       std::vector<std::string>{"", "..", ".hidden", "a/b", "has space", std::string(65, 'x')}) {
    auto r = store->publish({"robot", "sensor", bad}, taggedWriter("x"));
    ASSERT_FALSE(r) << "'" << bad << "'";
    EXPECT_EQ(r.status().code(), StatusCode::BadInput);
    EXPECT_NE(r.status().message().find("terrain key"), std::string::npos);
  }
  EXPECT_TRUE(fs::is_empty(tmp / "store"));
}

TEST(BoundaryStore, RemoveTakesTheWholeCombination) {
  test::TempDir tmp;
  auto store = BoundaryStore::open((tmp / "store").string(), true);
  ASSERT_TRUE(store);
  ASSERT_TRUE(store->publish(kKey, taggedWriter("x")));
  const BoundaryKey other{"isr-m1", "lms111-1111", "granite"};
  ASSERT_TRUE(store->publish(other, taggedWriter("y")));
  EXPECT_TRUE(store->remove(kKey));
  EXPECT_EQ(store->currentDir(kKey).status().code(), StatusCode::NotFound);
  EXPECT_EQ(store->remove(kKey).code(), StatusCode::NotFound);
  ASSERT_EQ(store->list().size(), 1u);
  EXPECT_EQ(store->list()[0], other);
  EXPECT_TRUE(test::strayEntries(tmp / "store" / "isr-m1" / "lms111-1111", {"granite"}).empty());
}

TEST(BoundaryStore, ConcurrentWritersEachPublishAWholeVersion) {
  test::TempDir tmp;
  auto store = BoundaryStore::open((tmp / "store").string(), true);
  ASSERT_TRUE(store);
  constexpr int kEach = 15;
  auto writer = [&](const std::string& who) {
    for (int i = 0; i < kEach; ++i) {
      auto r = store->publish(kKey, taggedWriter(who + std::to_string(i)));
      ASSERT_TRUE(r) << r.status().message();
    }
  };
  std::thread a(writer, "a"), b(writer, "b");
  a.join();
  b.join();
  const auto versions = store->versions(kKey);
  ASSERT_EQ(versions.size(), 2u * kEach);
  for (const BoundaryVersion& v : versions)
    EXPECT_EQ(readTag(v.dir, "a.txt"), readTag(v.dir, "b.txt")) << v.dir;
  auto current = store->currentDir(kKey);
  ASSERT_TRUE(current);
  EXPECT_EQ(readTag(*current, "a.txt"), readTag(*current, "b.txt"));
}

TEST(BoundaryStore, StagingFoldersOfDeadWritersAreCleanedByTheNextPublish) {
  test::TempDir tmp;
  auto store = BoundaryStore::open((tmp / "store").string(), true);
  ASSERT_TRUE(store);
  ASSERT_TRUE(store->publish(kKey, taggedWriter("x")));
  // A child that exits at once gives a pid that is certainly dead afterwards.
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  const fs::path combo = store->combinationDir(kKey);
  fs::create_directory(combo / (".staging-" + std::to_string(child) + "-1"));
  fs::create_directory(combo / (".staging-" + std::to_string(::getpid()) + "-2"));  // alive: kept
  ASSERT_TRUE(store->publish(kKey, taggedWriter("y")));
  EXPECT_FALSE(fs::exists(combo / (".staging-" + std::to_string(child) + "-1")));
  EXPECT_TRUE(fs::exists(combo / (".staging-" + std::to_string(::getpid()) + "-2")));
}

/// Publishes one version of kKey and removes its `current` pointer, whose path it returns, for a test to put
/// something else there.
fs::path publishedWithoutPointer(BoundaryStore& store) {
  EXPECT_TRUE(store.publish(kKey, taggedWriter("x")));
  const fs::path current = fs::path(store.combinationDir(kKey)) / "current";
  fs::remove(current);
  return current;
}

TEST(BoundaryStore, APointerOutsideTheVersionsIsRefused) {
  test::TempDir tmp;
  auto store = BoundaryStore::open((tmp / "store").string(), true);
  ASSERT_TRUE(store);
  const fs::path current = publishedWithoutPointer(*store);
  fs::create_symlink("../../../../etc", current);
  auto dir = store->currentDir(kKey);
  ASSERT_FALSE(dir);
  EXPECT_EQ(dir.status().code(), StatusCode::BadInput);
}

TEST(BoundaryStore, ADamagedPointerIsListedAndReportedNotTakenForAMissingBoundary) {
  test::TempDir tmp;
  auto store = BoundaryStore::open((tmp / "store").string(), true);
  ASSERT_TRUE(store);
  const fs::path current = publishedWithoutPointer(*store);
  test::writeBytes(current, "v000001");  // a plain file where the link was
  auto dir = store->currentDir(kKey);
  ASSERT_FALSE(dir);
  EXPECT_EQ(dir.status().code(), StatusCode::BadInput) << "not NotFound: the combination has a boundary";
  EXPECT_NE(dir.status().message().find(current.string()), std::string::npos) << dir.status().message();
  ASSERT_EQ(store->list().size(), 1u) << "listed, so that its users report it";
  fs::remove(current);
  EXPECT_EQ(store->currentDir(kKey).status().code(), StatusCode::NotFound);
  EXPECT_TRUE(store->list().empty());
}

}  // namespace
}  // namespace tread
