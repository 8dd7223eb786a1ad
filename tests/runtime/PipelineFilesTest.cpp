// loadPipelineFiles: the one loader of robot, sensor, calibration, features and pipeline files behind every
// command and makeClassifier.
#include "tread/runtime/PipelineFiles.hpp"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "TestData.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

std::string dataFile(const std::string& relative) {
  return (test::sourceDir() / "data" / relative).string();
}

PipelineFiles files(const std::string& robot, const std::string& sensor = "",
                    const std::string& pipeline = "") {
  PipelineFiles f;
  f.robot = robot;
  f.sensor = sensor;
  f.pipeline_config = pipeline;
  return f;
}

TEST(PipelineFiles, TheRobotGivesTheSensorItsFeaturesFileAndTheStepWindow) {
  // The CASIA car names a features file for its VLP-16, with a 0.4 m step window of its own.
  auto casia = loadPipelineFiles(files(dataFile("robots/casia_vehicle.yaml")));
  ASSERT_TRUE(casia) << casia.status().message();
  ASSERT_TRUE(casia->robot);
  EXPECT_EQ(casia->sensor.id(), "casia-vlp16");
  EXPECT_EQ(fs::weakly_canonical(casia->features_file),
            fs::weakly_canonical(dataFile("casia/features.yaml")));
  EXPECT_DOUBLE_EQ(casia->config.features.step.radius, 0.4);
  EXPECT_DOUBLE_EQ(casia->config.features.ground.height_tolerance, 0.3)
      << "the file's value, not the default";
  EXPECT_FALSE(casia->calibration);
  // The Tetra-DS names none: the defaults, whose step window is the robot's wheel radius (resolved here, the
  // word kept for fit-gp).
  auto tetra = loadPipelineFiles(files(dataFile("robots/tetra_ds.yaml")));
  ASSERT_TRUE(tetra) << tetra.status().message();
  EXPECT_EQ(tetra->sensor.id(), "urg04lx");
  EXPECT_EQ(tetra->features_file, "");
  EXPECT_FALSE(tetra->config.features.step.wheel_radius);
  EXPECT_DOUBLE_EQ(tetra->config.features.step.radius, tetra->robot->wheel_radius);
  EXPECT_TRUE(tetra->features_as_written.step.wheel_radius);
}

TEST(PipelineFiles, ASensorFileReplacesTheRobotsSensorAndItsFeaturesFile) {
  auto other =
      loadPipelineFiles(files(dataFile("robots/casia_vehicle.yaml"), dataFile("sensors/urg04lx.yaml")));
  ASSERT_TRUE(other) << other.status().message();
  EXPECT_EQ(other->sensor.id(), "urg04lx");
  EXPECT_EQ(other->features_file, "") << "the car's features file is for its own sensor";
  // Without a robot the window has no wheel to take its radius from: it stays unresolved.
  auto alone = loadPipelineFiles(files("", dataFile("sensors/urg04lx.yaml")));
  ASSERT_TRUE(alone) << alone.status().message();
  EXPECT_FALSE(alone->robot);
  EXPECT_TRUE(alone->config.features.step.wheel_radius);
}

TEST(PipelineFiles, RefusesNeitherRobotNorSensorAndNamesABadFile) {
  EXPECT_EQ(loadPipelineFiles({}).status().code(), StatusCode::BadInput);
  test::TempDir dir;
  const fs::path bad = dir / "pipeline.yaml";
  std::ofstream(bad) << "imu:\n  gyro_propagation: sometimes\n";
  auto refused = loadPipelineFiles(files(dataFile("robots/tetra_ds.yaml"), "", bad.string()));
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.status().code(), StatusCode::BadInput);
  EXPECT_NE(refused.status().message().find(bad.string()), std::string::npos) << refused.status().message();
  auto missing = loadPipelineFiles(files((dir / "none.yaml").string()));
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.status().message().find("none.yaml"), std::string::npos) << missing.status().message();
}

}  // namespace
}  // namespace tread
