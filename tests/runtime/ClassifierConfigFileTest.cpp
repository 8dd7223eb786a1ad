#include "tread/runtime/ClassifierConfigFile.hpp"

#include <fstream>

#include <gtest/gtest.h>

#include "TestData.hpp"

namespace tread {
namespace {

TEST(ClassifierConfigFile, TheShippedFileHoldsTheBuiltInDefaults) {
  auto c = loadClassifierConfig((test::sourceDir() / "runtime/config/runtime.yaml").string());
  ASSERT_TRUE(c) << c.status().message();
  const ClassifierParams d;
  EXPECT_EQ(c->levels.risky_band, d.levels.risky_band);
  EXPECT_EQ(c->levels.min_material_probability, d.levels.min_material_probability);
  EXPECT_EQ(c->grid.resolution, d.grid.resolution);
  EXPECT_EQ(c->grid.size, d.grid.size);
  EXPECT_EQ(c->grid.obstacle_log_odds, d.grid.obstacle_log_odds);
  EXPECT_EQ(c->grid.free_log_odds, d.grid.free_log_odds);
  EXPECT_EQ(c->grid.margin_saturation, d.grid.margin_saturation);
  EXPECT_EQ(c->grid.risky_material_weight, d.grid.risky_material_weight);
  EXPECT_EQ(c->grid.drop_log_odds, d.grid.drop_log_odds);
  EXPECT_EQ(c->grid.cloud_obstacle_log_odds, d.grid.cloud_obstacle_log_odds);
  EXPECT_EQ(c->grid.min_log_odds, d.grid.min_log_odds);
  EXPECT_EQ(c->grid.max_log_odds, d.grid.max_log_odds);
  EXPECT_EQ(c->grid.decay_time, d.grid.decay_time);
  EXPECT_EQ(c->grid.min_looks, d.grid.min_looks);
  EXPECT_EQ(c->grid.occupied_thresh, d.grid.occupied_thresh);
  EXPECT_EQ(c->grid.risky_value, d.grid.risky_value);
  EXPECT_EQ(c->grid.global_map, d.grid.global_map);
  EXPECT_EQ(c->grid.height_test, d.grid.height_test);
  EXPECT_EQ(c->grid.height_z, d.grid.height_z);
  EXPECT_EQ(c->grid.floor_offset_time_constant, d.grid.floor_offset_time_constant);
  EXPECT_EQ(c->grid.height_attitude_sigma, d.grid.height_attitude_sigma);
  EXPECT_EQ(c->drops.enabled, d.drops.enabled);
  EXPECT_EQ(c->drops.min_depth, d.drops.min_depth);
  EXPECT_EQ(c->drops.max_range_fraction, d.drops.max_range_fraction);
}

TEST(ClassifierConfigFile, BadValuesNameFileAndKey) {
  test::TempDir dir;
  const auto bad = [&](const std::string& text, const std::string& key) {
    std::ofstream(dir / "r.yaml") << text;
    auto c = loadClassifierConfig((dir / "r.yaml").string());
    ASSERT_FALSE(c) << text;
    EXPECT_EQ(c.status().code(), StatusCode::BadInput);
    EXPECT_NE(c.status().message().find("r.yaml"), std::string::npos) << c.status().message();
    EXPECT_NE(c.status().message().find(key), std::string::npos) << c.status().message();
  };
  bad("grid: {risky_value: 100}\n", "risky_value");
  bad("grid: {size: abc}\n", "size");
  bad("levels: {risky_band: 2}\n", "risky_band");
  bad("grid: {colour: red}\n", "colour");
  bad("drops: 3\n", "drops");
  bad("grid: {margin_saturation: 0}\n", "margin_saturation");
  bad("extra: 1\n", "extra");
  bad("grid: {height_z: -1}\n", "height_z");
  bad("grid: {height_test: maybe}\n", "height_test");
}

}  // namespace
}  // namespace tread
