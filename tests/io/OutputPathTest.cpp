#include "tread/io/OutputPath.hpp"

#include <filesystem>

#include <gtest/gtest.h>

#include "TestData.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

TEST(OutputPath, RefusesAnInputItsLinksAndFilesInsideAnInputFolder) {
  test::TempDir tmp;
  fs::create_directory(tmp / "bag");
  test::writeBytes(tmp / "bag" / "bag_0.db3", "db");
  test::writeBytes(tmp / "robot.yaml", "r");
  fs::create_symlink(tmp / "bag" / "bag_0.db3", tmp / "link.db3");
  const auto inputs = expandInputFiles({(tmp / "bag").string(), (tmp / "robot.yaml").string(), ""});
  EXPECT_EQ(inputs.size(), 3u);  // the folder, the file in it, the robot; the empty option is skipped
  for (const fs::path& out : {tmp / "robot.yaml", tmp / "bag" / "bag_0.db3", tmp / "link.db3"}) {
    const Status s = checkOutputPath("--out", out.string(), inputs);
    EXPECT_EQ(s.code(), StatusCode::BadInput) << out;
    EXPECT_NE(s.message().find("--out " + out.string()), std::string::npos) << s.message();
    EXPECT_NE(s.message().find("input file"), std::string::npos) << s.message();
  }
  EXPECT_TRUE(checkOutputPath("--out", (tmp / "new.smp").string(), inputs).isOk());
  EXPECT_EQ(test::readBytes(tmp / "bag" / "bag_0.db3"), "db");
}

TEST(OutputPath, RefusesAFolderADeviceAndAMissingParent) {
  test::TempDir tmp;
  const Status folder = checkOutputPath("--out", tmp.path().string(), {});
  EXPECT_EQ(folder.code(), StatusCode::BadInput);
  EXPECT_NE(folder.message().find("not a regular file"), std::string::npos);
  EXPECT_EQ(checkOutputPath("--out", "/dev/null", {}).code(), StatusCode::BadInput);
  const Status parent = checkOutputPath("--plot", (tmp / "absent" / "p.png").string(), {});
  EXPECT_EQ(parent.code(), StatusCode::BadInput);
  EXPECT_NE(parent.message().find("--plot"), std::string::npos);
  EXPECT_NE(parent.message().find("does not exist"), std::string::npos);
}

}  // namespace
}  // namespace tread
