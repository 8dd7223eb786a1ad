// DatasetReplay: every frame of a dataset folder through one pipeline per ring; a frame without points is a
// scan without returns, replayed and counted, and so are points with a faulty ring field.
#include "tread/runtime/DatasetReplay.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <vector>

#include <gtest/gtest.h>

#include "TestData.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

/// A description of the CASIA folder's table, 1.8 m above the road.
SensorModel casiaSensor() {
  auto grid = DatasetScanLines::gridOf("casia");
  EXPECT_TRUE(grid) << grid.status().message();
  MountPose mount;
  mount.z = 1.8;
  grid->setMount(mount);
  return *grid;
}

/// A CASIA frame of `n` points on ring `ring`, 8 m ahead and spread over +-20 deg (float32 x, y, z,
/// intensity, ring).
void writeReplayCasiaFrame(const fs::path& file, int n, float ring) {
  std::ofstream bin(file, std::ios::binary);
  for (int i = 0; i < n; ++i) {
    const float az = -0.35f + 0.7f * static_cast<float>(i) / static_cast<float>(n);
    const float rec[5] = {8.0f * std::cos(az), 8.0f * std::sin(az), -1.8f, 10.0f, ring};
    bin.write(reinterpret_cast<const char*>(rec), sizeof rec);
  }
}

TEST(DatasetReplay, AFrameWithoutPointsIsAScanWithoutReturnsAndIsCounted) {
  test::TempDir tmp;
  fs::create_directories(tmp / "frames");
  writeReplayCasiaFrame(tmp / "frames" / "1000.bin", 200, 3.0f);
  std::ofstream(tmp / "frames" / "2000.bin") << "";  // a copy that stopped short
  writeReplayCasiaFrame(tmp / "frames" / "3000.bin", 200, 3.0f);
  auto replay = DatasetReplay::open(tmp.path().string(), "casia", casiaSensor(), ScanPipelineConfig{});
  ASSERT_TRUE(replay) << replay.status().message();
  int64_t lines = 0, with_points = 0;
  const Status s = (*replay)->run(
      [&](const ScanResult&, const DatasetScanLine& line) {
        ++lines;
        with_points += std::count(line.valid.begin(), line.valid.end(), uint8_t{1}) > 0;
        return Status::ok();
      },
      false);
  ASSERT_TRUE(s) << s.message();
  EXPECT_EQ((*replay)->framesWithoutPoints(), 1);
  EXPECT_EQ(with_points, 2) << "ring 3 of the two frames with points";
  EXPECT_EQ(lines, 3 * 7) << "every frame's 7 scan lines are replayed, the empty frame's too";
  EXPECT_EQ((*replay)->faults().points_without_ring, 0);
}

TEST(DatasetReplay, PointsWithAFaultyRingAreLeftOffTheLinesAndCountedWithoutStoppingTheRun) {
  test::TempDir tmp;
  fs::create_directories(tmp / "frames");
  writeReplayCasiaFrame(tmp / "frames" / "1000.bin", 200, 3.0f);
  writeReplayCasiaFrame(tmp / "frames" / "2000.bin", 50, NAN);  // a frame whose ring fields are garbage
  writeReplayCasiaFrame(tmp / "frames" / "3000.bin", 200, 3.0f);
  auto replay = DatasetReplay::open(tmp.path().string(), "casia", casiaSensor(), ScanPipelineConfig{});
  ASSERT_TRUE(replay) << replay.status().message();
  int64_t lines = 0;
  const Status s = (*replay)->run(
      [&](const ScanResult&, const DatasetScanLine&) {
        ++lines;
        return Status::ok();
      },
      false);
  ASSERT_TRUE(s) << s.message();
  EXPECT_EQ(lines, 3 * 7);
  EXPECT_EQ((*replay)->faults().points_without_ring, 50);
  EXPECT_EQ((*replay)->framesWithFaultyRings(), 1);
  EXPECT_EQ((*replay)->framesWithoutPoints(), 1) << "the faulty frame put no point on a line";
}

TEST(DatasetReplay, ADescriptionOfAnotherTableIsRefusedNamingTheFolderAndBothTables) {
  test::TempDir tmp;
  fs::create_directories(tmp / "frames");
  writeReplayCasiaFrame(tmp / "frames" / "1000.bin", 200, 3.0f);
  // The VLP-16 preset as it is: 1,800 bins of 0.2 deg, where the folder's bins are 0.1 deg.
  auto preset = findSensorPreset("vlp16_ring");
  ASSERT_TRUE(preset);
  const SensorModel coarse = SensorModel::fromPreset(*preset, "casia-vlp16");
  auto replay = DatasetReplay::open(tmp.path().string(), "casia", coarse, ScanPipelineConfig{});
  ASSERT_FALSE(replay);
  EXPECT_EQ(replay.status().code(), StatusCode::BadInput);
  const std::string m = replay.status().message();
  EXPECT_EQ(m.rfind(tmp.path().string() + ": ", 0), 0u) << m;
  EXPECT_NE(m.find("3600 bins of 0.1 deg from -180 deg"), std::string::npos) << m;
  EXPECT_NE(m.find("sensor 'casia-vlp16' describes 1800 bins of 0.2 deg"), std::string::npos) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos) << "one line";
  // The folder's own table, at any mount, is taken, with angle_min rounded to 9 digits as a description's
  // text may write it (within the 1e-6 rad the samples' and boundaries' table checks allow).
  EXPECT_TRUE(DatasetReplay::open(tmp.path().string(), "casia", casiaSensor(), ScanPipelineConfig{}));
  const SensorModel grid = casiaSensor();
  const SensorModel rounded = SensorModel::ring("casia-vlp16", grid.elevation(), -3.14159265,
                                                grid.angleIncrement(), grid.beamCount());
  EXPECT_TRUE(DatasetReplay::open(tmp.path().string(), "casia", rounded, ScanPipelineConfig{}));
  // A step 1e-8 rad off is another table, and the message shows the difference.
  const SensorModel off = SensorModel::ring("casia-vlp16", grid.elevation(), grid.angleMin(),
                                            grid.angleIncrement() + 1e-8, grid.beamCount());
  auto refused = DatasetReplay::open(tmp.path().string(), "casia", off, ScanPipelineConfig{});
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.status().message().find("3600 bins of 0.100000573 deg"), std::string::npos)
      << refused.status().message();
}

}  // namespace
}  // namespace tread
