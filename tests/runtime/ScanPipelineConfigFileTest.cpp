// pipeline.yaml (runtime/src/ScanPipelineConfigFile.cpp): the shipped file, every key, ranges, and the loader
// against mutated files.
#include "tread/runtime/ScanPipelineConfigFile.hpp"

#include <fstream>

#include <gtest/gtest.h>

#include "../common/TestData.hpp"
#include "../common/YamlMutation.hpp"

namespace tread {
namespace {

const char* const kEveryKey = R"(imu:
  mode: raw
  time_constant: 2.5
  max_age: 0.3
  gyro_propagation: false
stamps:
  latency: 0.015
  zero_uses_log_time: false
  repeated: skip
  jump_back_restart: 5.0
deskew:
  enabled: false
  max_extrapolation: 0.1
keep_out:
  residual_sigmas: 5.5
angle_offset_warning: 0.4
)";

TEST(ScanPipelineConfigFile, TheShippedConfigHoldsTheDefaults) {
  auto c = loadScanPipelineConfig((test::sourceDir() / "runtime/config/pipeline.yaml").string());
  ASSERT_TRUE(c) << c.status().message();
  const ScanPipelineConfig d;
  EXPECT_EQ(c->imu.mode, d.imu.mode);
  EXPECT_EQ(c->imu.time_constant, d.imu.time_constant);
  EXPECT_EQ(c->imu.max_age, d.imu.max_age);
  EXPECT_EQ(c->imu.gyro_propagation, d.imu.gyro_propagation);
  EXPECT_EQ(c->stamps.latency, d.stamps.latency);
  EXPECT_EQ(c->stamps.zero_uses_log_time, d.stamps.zero_uses_log_time);
  EXPECT_EQ(c->stamps.repeated, d.stamps.repeated);
  EXPECT_EQ(c->stamps.jump_back_restart, d.stamps.jump_back_restart);
  EXPECT_EQ(c->deskew.enabled, d.deskew.enabled);
  EXPECT_EQ(c->deskew.max_extrapolation, d.deskew.max_extrapolation);
  EXPECT_EQ(c->keep_out.residual_sigmas, d.keep_out.residual_sigmas);
  EXPECT_EQ(c->angle_offset_warning, d.angle_offset_warning);
}

TEST(ScanPipelineConfigFile, EveryKeyIsReadAndTheFeaturesAreKept) {
  test::TempDir dir;
  const std::string path = (dir / "p.yaml").string();
  std::ofstream(path) << kEveryKey;
  ScanPipelineConfig base;
  base.features.window.size = 7;  // not the pipeline file's to change
  auto c = loadScanPipelineConfig(path, base);
  ASSERT_TRUE(c) << c.status().message();
  EXPECT_EQ(c->imu.mode, ImuMode::Raw);
  EXPECT_DOUBLE_EQ(c->imu.time_constant, 2.5);
  EXPECT_DOUBLE_EQ(c->imu.max_age, 0.3);
  EXPECT_FALSE(c->imu.gyro_propagation);
  EXPECT_DOUBLE_EQ(c->stamps.latency, 0.015);
  EXPECT_FALSE(c->stamps.zero_uses_log_time);
  EXPECT_EQ(c->stamps.repeated, RepeatedStamp::Skip);
  EXPECT_DOUBLE_EQ(c->stamps.jump_back_restart, 5.0);
  EXPECT_FALSE(c->deskew.enabled);
  EXPECT_DOUBLE_EQ(c->deskew.max_extrapolation, 0.1);
  EXPECT_DOUBLE_EQ(c->keep_out.residual_sigmas, 5.5);
  EXPECT_DOUBLE_EQ(c->angle_offset_warning, 0.4);
  EXPECT_EQ(c->features.window.size, 7);
}

TEST(ScanPipelineConfigFile, ValuesOutsideTheirDocumentedRangeAreRefused) {
  test::TempDir dir;
  const std::string path = (dir / "p.yaml").string();
  test::expectRefusedNamingKey(path,
                               {
                                   {"imu: {mode: gravity}\n", "imu.mode"},
                                   {"imu: {time_constant: 0}\n", "imu.time_constant"},
                                   {"imu: {max_age: -1}\n", "imu.max_age"},
                                   {"stamps: {latency: 7200}\n", "stamps.latency"},
                                   {"stamps: {repeated: ignore}\n", "stamps.repeated"},
                                   {"stamps: {jump_back_restart: -1}\n", "stamps.jump_back_restart"},
                                   {"deskew: {max_extrapolation: 11}\n", "deskew.max_extrapolation"},
                                   {"deskew: 3\n", "deskew"},
                                   {"keep_out: {residual_sigmas: -1}\n", "keep_out.residual_sigmas"},
                                   {"angle_offset_warning: 0.6\n", "angle_offset_warning"},
                                   {"imu: {mdoe: raw}\n", "imu.mdoe"},
                               },
                               [](const std::string& p) { return loadScanPipelineConfig(p); });
  EXPECT_EQ(loadScanPipelineConfig((dir / "absent.yaml").string()).status().code(), StatusCode::NotFound);
}

TEST(ScanPipelineConfigFile, MutatedFilesLoadOrNameTheKey) {
  test::TempDir dir;
  EXPECT_GT(test::checkYamlMutations(kEveryKey, dir.path(), "pipeline.yaml",
                                     [](const std::string& p) { return loadScanPipelineConfig(p); }),
            100);
}

}  // namespace
}  // namespace tread
