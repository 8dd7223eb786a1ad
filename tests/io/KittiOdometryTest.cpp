// KITTI odometry poses.txt and calib.txt (io/KittiOdometry.hpp): the shared sequence-00 files, and every kind
// of bad line named by file and line.
#include "tread/io/KittiOdometry.hpp"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "TestData.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

fs::path kittiDir() {
  return test::sharedDataDir() / "semantickitti-00";
}

const char* const kIdentityPose = "1 0 0 0 0 1 0 0 0 0 1 0\n";
const char* const kPoseOneMetreForward = "1 0 0 0 0 1 0 0 0 0 1 1\n";  // camera z is forward
const char* const kTr = "Tr: 0 -1 0 0 0 0 -1 0 1 0 0 0\n";             // velodyne x forward -> camera z

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
}

/// Expects BadInput whose message starts with "<path>: line <line>:" and contains `what`.
template <typename T>
void expectBadLine(const Expected<T>& r, const fs::path& path, int line, const std::string& what) {
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::BadInput);
  const std::string m = r.status().message();
  EXPECT_EQ(m.rfind(path.string() + ": line " + std::to_string(line) + ":", 0), 0u) << m;
  EXPECT_NE(m.find(what), std::string::npos) << m;
}

TEST(KittiOdometry, SharedPosesAreSixFramesAbout086MetresApartAlongTheLidarX) {
  TREAD_REQUIRE_SHARED_DATA("semantickitti-00");
  auto poses = readKittiPoses((kittiDir() / "poses.txt").string());
  ASSERT_TRUE(poses) << poses.status().message();
  auto calib = readKittiCalibration((kittiDir() / "calib.txt").string());
  ASSERT_TRUE(calib) << calib.status().message();
  ASSERT_EQ(poses->size(), 6u);  // one per scan of the folder (data README)
  // Pose 0 is the identity to the file's 7 digits ("... 0.9999999 -4.440892e-16").
  EXPECT_TRUE((*poses)[0].isApprox(Eigen::Isometry3d::Identity(), 1e-6));
  // Row 2 of pose 1, as printed in the file: "... 0.002066324 0.001155958 0.9999971 0.8586941".
  EXPECT_DOUBLE_EQ((*poses)[1].matrix()(2, 3), 0.8586941);
  EXPECT_DOUBLE_EQ((*poses)[1].matrix()(2, 0), 0.002066324);
  for (size_t i = 1; i < poses->size(); ++i) {
    const Eigen::Isometry3d a = calib->lidarPose((*poses)[i - 1]), b = calib->lidarPose((*poses)[i]);
    const Eigen::Vector3d step = b.translation() - a.translation();
    SCOPED_TRACE("frame " + std::to_string(i));
    // The car drives forward (lidar +x) about 0.86 m per frame (camera z: 0.8587 m in pose 1), drifting 5 cm
    // left and rising 3 cm per frame (camera -x and -y of pose 1 through Tr).
    EXPECT_NEAR(step.norm(), 0.86, 0.02);
    EXPECT_GT(step.x(), 0.85);
    EXPECT_LT(std::abs(step.y()), 0.1);
    EXPECT_LT(std::abs(step.z()), 0.05);
  }
}

TEST(KittiOdometry, SharedCalibrationHoldsTheFourProjectionsAndTr) {
  TREAD_REQUIRE_SHARED_DATA("semantickitti-00");
  auto calib = readKittiCalibration((kittiDir() / "calib.txt").string());
  ASSERT_TRUE(calib) << calib.status().message();
  for (bool has : calib->has_projection) EXPECT_TRUE(has);
  EXPECT_DOUBLE_EQ(calib->projection[0](0, 0), 718.856);
  EXPECT_DOUBLE_EQ(calib->projection[1](0, 3), -386.1448);
  EXPECT_DOUBLE_EQ(calib->projection[3](2, 3), 4.915215e-03);
  // Tr maps the velodyne's forward axis to the camera's optical axis (z) and its up axis to camera -y.
  const Eigen::Matrix3d r = calib->velo_to_cam.linear();
  EXPECT_GT((r * Eigen::Vector3d::UnitX()).z(), 0.999);
  EXPECT_GT(-(r * Eigen::Vector3d::UnitZ()).y(), 0.999);
  EXPECT_DOUBLE_EQ(calib->velo_to_cam.translation().z(), -2.921968648686e-01);
}

TEST(KittiOdometry, LidarPoseConjugatesTheCameraPoseByTr) {
  test::TempDir dir;
  writeText(dir / "calib.txt", kTr);
  writeText(dir / "poses.txt", std::string(kIdentityPose) + kPoseOneMetreForward);
  auto calib = readKittiCalibration((dir / "calib.txt").string());
  auto poses = readKittiPoses((dir / "poses.txt").string());
  ASSERT_TRUE(calib) << calib.status().message();
  ASSERT_TRUE(poses) << poses.status().message();
  // One metre along the camera's z is one metre along the lidar's x.
  const Eigen::Vector3d t = calib->lidarPose((*poses)[1]).translation();
  EXPECT_NEAR(t.x(), 1.0, 1e-12);
  EXPECT_NEAR(t.y(), 0.0, 1e-12);
  EXPECT_NEAR(t.z(), 0.0, 1e-12);
}

TEST(KittiOdometry, CarriageReturnsAndAFileWithoutFinalNewlineRead) {
  test::TempDir dir;
  writeText(dir / "poses.txt", "1 0 0 0 0 1 0 0 0 0 1 0\r\n1 0 0 0 0 1 0 0 0 0 1 2");
  auto poses = readKittiPoses((dir / "poses.txt").string());
  ASSERT_TRUE(poses) << poses.status().message();
  ASSERT_EQ(poses->size(), 2u);
  EXPECT_DOUBLE_EQ((*poses)[1].translation().z(), 2.0);
}

TEST(KittiOdometry, EveryBadPoseLineIsNamedByFileAndLine) {
  test::TempDir dir;
  const fs::path p = dir / "poses.txt";
  const std::pair<const char*, const char*> cases[] = {
      {"1 0 0 0 0 1 0 0 0 0 1\n", "got 11"},
      {"1 0 0 0 0 1 0 0 0 0 1 0 7\n", "got 13"},
      {"1 0 0 0 0 1 0 0 0 0 1 x\n", "'x' is not a finite number"},
      {"1 0 0 0 0 1 0 0 0 0 1 nan\n", "'nan' is not a finite number"},
      {"1 0 0 0 0 1 0 0 0 0 1 inf\n", "'inf' is not a finite number"},
      {"1 0 0 0 0 1 0 0 0 0 1 0.5m\n", "'0.5m' is not a finite number"},
      {"2 0 0 0 0 1 0 0 0 0 1 0\n", "not a rotation"},
      {"-1 0 0 0 0 1 0 0 0 0 1 0\n", "not a rotation"},  // a reflection
      {"\n", "empty line"},
  };
  for (const auto& [line, what] : cases) {
    SCOPED_TRACE(line);
    // The bad line is line 3, after two good ones.
    writeText(p, std::string(kIdentityPose) + kIdentityPose + line + kIdentityPose);
    expectBadLine(readKittiPoses(p.string()), p, 3, what);
  }
}

TEST(KittiOdometry, AnEmptyOrMissingPosesFileIsAnError) {
  test::TempDir dir;
  writeText(dir / "poses.txt", "");
  auto empty = readKittiPoses((dir / "poses.txt").string());
  ASSERT_FALSE(empty);
  EXPECT_EQ(empty.status().code(), StatusCode::BadInput);
  EXPECT_NE(empty.status().message().find((dir / "poses.txt").string()), std::string::npos);
  auto absent = readKittiPoses((dir / "absent.txt").string());
  ASSERT_FALSE(absent);
  EXPECT_EQ(absent.status().code(), StatusCode::NotFound);
  auto absent_calib = readKittiCalibration((dir / "absent.txt").string());
  ASSERT_FALSE(absent_calib);
  EXPECT_EQ(absent_calib.status().code(), StatusCode::NotFound);
}

TEST(KittiOdometry, EveryBadCalibrationLineIsNamedByFileAndLine) {
  test::TempDir dir;
  const fs::path p = dir / "calib.txt";
  const std::string p0 = "P0: 700 0 600 0 0 700 180 0 0 0 1 0\n";
  const std::pair<std::string, const char*> cases[] = {
      {"P1 700 0 600 0 0 700 180 0 0 0 1 0\n", "expected 'KEY: 12 numbers'"},
      {"P4: 700 0 600 0 0 700 180 0 0 0 1 0\n", "unknown key 'P4'"},
      {"Tr_imu_velo: 1 0 0 0 0 1 0 0 0 0 1 0\n", "unknown key 'Tr_imu_velo'"},
      {p0, "key 'P0' repeated"},
      {"P2: 700 0 600 0 0 700 180 0\n", "got 8"},
      {"P2: 700 0 600 0 0 700 180 0 0 0 1 zero\n", "'zero' is not a finite number"},
      {"Tr: 1 0 0 0 0 1 0 0 0 0 1 0\nTr: 1 0 0 0 0 1 0 0 0 0 1 0\n", "key 'Tr' repeated"},
      {"Tr: 1 1 0 0 0 1 0 0 0 0 1 0\n", "not a rotation"},
  };
  for (const auto& [line, what] : cases) {
    SCOPED_TRACE(line);
    // Line 1 a good P0, line 2 blank (allowed), the bad line is line 3.
    writeText(p, p0 + "\n" + line + kTr);
    // The repeated-Tr case fails on its second Tr, line 4.
    const int bad_line = std::string(what).find("'Tr' repeated") != std::string::npos ? 4 : 3;
    expectBadLine(readKittiCalibration(p.string()), p, bad_line, what);
  }
}

TEST(KittiOdometry, CalibrationWithoutTrIsAnErrorNamingTheFile) {
  test::TempDir dir;
  const fs::path p = dir / "calib.txt";
  writeText(p, "P0: 700 0 600 0 0 700 180 0 0 0 1 0\n");
  auto c = readKittiCalibration(p.string());
  ASSERT_FALSE(c);
  EXPECT_EQ(c.status().code(), StatusCode::BadInput);
  EXPECT_NE(c.status().message().find(p.string() + ": no 'Tr:'"), std::string::npos) << c.status().message();
  // Tr alone is enough (the projections are not needed for registration).
  writeText(p, kTr);
  auto tr_only = readKittiCalibration(p.string());
  ASSERT_TRUE(tr_only) << tr_only.status().message();
  for (bool has : tr_only->has_projection) EXPECT_FALSE(has);
}

}  // namespace
}  // namespace tread
