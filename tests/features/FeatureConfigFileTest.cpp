// features.yaml load/save (apps/src/FeatureConfigFile.cpp, compiled into test_features by
// tests/CMakeLists.txt).
#include "FeatureConfigFile.hpp"

#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "../common/TestData.hpp"

namespace tread {
namespace {

void writeText(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

TEST(FeatureConfigFile, SaveThenLoadGivesBackEveryKey) {
  test::TempDir dir;
  FeatureConfig c;
  c.window = {15, 5, 0.03, 0.004, 17};
  c.segmentation = {0.025, 0.4, 4};
  c.ground = {0.2, -0.01, 0.06, 0.12, 6};
  c.gp.hyper = {0.031, 0.42, 0.0041};
  c.gp.prior = SurfacePrior::Plane;
  c.gp.one_sided = true;
  c.gp.guard_radius = 0.6;
  c.gp.guard_blocks = 3;
  c.gp.window_length = 4.5;
  c.gp.inducing_spacing = 0.3;
  c.gp.min_ground_points = 9;
  c.gp.residual_sigma_floor = 0.0025;
  c.step.radius = 0.35;
  const std::string path = (dir / "features.yaml").string();
  ASSERT_TRUE(app::saveFeatureConfig(path, c));
  auto l = app::loadFeatureConfig(path);
  ASSERT_TRUE(l) << l.status().message();
  EXPECT_EQ(l->window.size, 15);
  EXPECT_EQ(l->window.min_entries, 5);
  EXPECT_DOUBLE_EQ(l->window.advance_distance, 0.03);
  EXPECT_DOUBLE_EQ(l->window.sigma_floor, 0.004);
  EXPECT_EQ(l->window.recompute_every, 17);
  EXPECT_DOUBLE_EQ(l->segmentation.tolerance, 0.025);
  EXPECT_DOUBLE_EQ(l->segmentation.max_gap, 0.4);
  EXPECT_EQ(l->segmentation.min_points, 4);
  EXPECT_DOUBLE_EQ(l->ground.max_slope, 0.2);
  EXPECT_DOUBLE_EQ(l->ground.expected_height, -0.01);
  EXPECT_DOUBLE_EQ(l->ground.height_tolerance, 0.06);
  EXPECT_DOUBLE_EQ(l->ground.min_length, 0.12);
  EXPECT_EQ(l->ground.min_points, 6);
  EXPECT_DOUBLE_EQ(l->gp.hyper.signal_sigma, 0.031);
  EXPECT_DOUBLE_EQ(l->gp.hyper.length_scale, 0.42);
  EXPECT_DOUBLE_EQ(l->gp.hyper.noise_sigma, 0.0041);
  EXPECT_EQ(l->gp.prior, SurfacePrior::Plane);
  EXPECT_TRUE(l->gp.one_sided);
  EXPECT_DOUBLE_EQ(l->gp.guard_radius, 0.6);
  EXPECT_EQ(l->gp.guard_blocks, 3);
  EXPECT_DOUBLE_EQ(l->gp.window_length, 4.5);
  EXPECT_DOUBLE_EQ(l->gp.inducing_spacing, 0.3);
  EXPECT_EQ(l->gp.min_ground_points, 9);
  EXPECT_DOUBLE_EQ(l->gp.residual_sigma_floor, 0.0025);
  EXPECT_DOUBLE_EQ(l->step.radius, 0.35);
}

TEST(FeatureConfigFile, TheShippedConfigLoadsAndEqualsTheDefaults) {
  auto l = app::loadFeatureConfig((test::sourceDir() / "features/config/features.yaml").string());
  ASSERT_TRUE(l) << l.status().message();
  // Every key: the loaded config and the built-in defaults save to the same text (the save writes every key,
  // as SaveThenLoadGivesBackEveryKey checks).
  test::TempDir dir;
  const std::string shipped = (dir / "shipped.yaml").string(), defaults = (dir / "defaults.yaml").string();
  ASSERT_TRUE(app::saveFeatureConfig(shipped, *l));
  ASSERT_TRUE(app::saveFeatureConfig(defaults, FeatureConfig{}));
  std::ifstream a(shipped), b(defaults);
  const std::string ta((std::istreambuf_iterator<char>(a)), {}), tb((std::istreambuf_iterator<char>(b)), {});
  EXPECT_EQ(ta, tb);
  EXPECT_NE(ta.find("guard_blocks: 1"), std::string::npos);
  EXPECT_NE(ta.find("radius: 0.4"), std::string::npos);
}

TEST(FeatureConfigFile, UnknownKeyIsBadInputNamingFileLineAndKey) {
  test::TempDir dir;
  const std::string path = (dir / "bad.yaml").string();
  writeText(path, "window:\n  size: 20\ngp:\n  length_scale: 0.5\n  lenght_scale: 0.4\n");
  auto l = app::loadFeatureConfig(path);
  ASSERT_FALSE(l);
  EXPECT_EQ(l.status().code(), StatusCode::BadInput);
  const std::string msg = l.status().message();
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("lenght_scale"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 5"), std::string::npos) << msg;
}

TEST(FeatureConfigFile, BadValueIsBadInputNamingTheKey) {
  test::TempDir dir;
  const std::string path = (dir / "bad.yaml").string();
  writeText(path, "gp:\n  noise_sigma: -1\n");
  auto l = app::loadFeatureConfig(path);
  ASSERT_FALSE(l);
  EXPECT_EQ(l.status().code(), StatusCode::BadInput);
  EXPECT_NE(l.status().message().find("noise_sigma"), std::string::npos) << l.status().message();
}

TEST(FeatureConfigFile, MissingFileIsNotFound) {
  test::TempDir dir;
  auto l = app::loadFeatureConfig((dir / "absent.yaml").string());
  ASSERT_FALSE(l);
  EXPECT_EQ(l.status().code(), StatusCode::NotFound);
}

}  // namespace
}  // namespace tread
