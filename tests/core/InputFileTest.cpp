#include "tread/core/InputFile.hpp"

#include <sys/stat.h>

#include <chrono>
#include <filesystem>

#include <gtest/gtest.h>

#include "TestData.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

TEST(InputFile, ReadsARegularFileAndItsLink) {
  test::TempDir tmp;
  test::writeBytes(tmp / "a.yaml", "abc");
  fs::create_symlink(tmp / "a.yaml", tmp / "link.yaml");
  for (const char* name : {"a.yaml", "link.yaml"}) {
    auto r = readInputFile((tmp / name).string());
    ASSERT_TRUE(r) << r.status().message();
    EXPECT_EQ(*r, "abc");
  }
  test::writeBytes(tmp / "empty", "");
  EXPECT_EQ(*readInputFile((tmp / "empty").string()), "");
}

TEST(InputFile, RefusesWhatIsNotARegularFileByNameWithoutBlocking) {
  test::TempDir tmp;
  ASSERT_EQ(::mkfifo((tmp / "fifo").c_str(), 0644), 0);
  fs::create_symlink("loop", tmp / "loop");
  fs::create_symlink("gone", tmp / "dangling");
  const std::vector<std::tuple<fs::path, StatusCode, std::string>> cases = {
      {tmp / "fifo", StatusCode::BadInput, "FIFO"},
      {tmp.path(), StatusCode::BadInput, "folder"},
      {"/dev/zero", StatusCode::BadInput, "device"},
      {tmp / "loop", StatusCode::BadInput, "symbolic link loop"},
      {tmp / "dangling", StatusCode::NotFound, "missing file"},
      {tmp / "absent", StatusCode::NotFound, "no such file"},
  };
  const auto start = std::chrono::steady_clock::now();
  for (const auto& [path, code, what] : cases) {
    for (const Status& s : {checkInputFile(path.string()), readInputFile(path.string()).status()}) {
      EXPECT_EQ(s.code(), code) << path;
      EXPECT_NE(s.message().find(path.string() + ": "), std::string::npos) << s.message();
      EXPECT_NE(s.message().find(what), std::string::npos) << s.message();
    }
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
}

TEST(InputFile, RefusesAFileAboveTheBoundBeforeReadingIt) {
  test::TempDir tmp;
  test::writeBytes(tmp / "big", std::string(1000, 'x'));
  auto r = readInputFile((tmp / "big").string(), 999);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::BadInput);
  EXPECT_NE(r.status().message().find("999"), std::string::npos) << r.status().message();
  EXPECT_TRUE(readInputFile((tmp / "big").string(), 1000));
}

}  // namespace
}  // namespace tread
