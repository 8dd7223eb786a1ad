// features.yaml load/save (features/src/FeatureConfigFile.cpp), and the loader against mutated files.
#include "tread/features/FeatureConfigFile.hpp"

#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "../common/TestData.hpp"
#include "../common/YamlMutation.hpp"
#include "tread/io/ContentHash.hpp"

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
  c.gp.beam_noise = false;
  c.gp.guard_radius = 0.6;
  c.gp.guard_blocks = 3;
  c.gp.window_length = 4.5;
  c.gp.inducing_spacing = 0.3;
  c.gp.min_ground_points = 9;
  c.gp.residual_sigma_floor = 0.0025;
  c.step.radius = 0.35;
  c.step.wheel_radius = false;
  c.step.isolated = IsolatedStep::Zero;
  const std::string path = (dir / "features.yaml").string();
  ASSERT_TRUE(saveFeatureConfig(path, c));
  auto l = loadFeatureConfig(path);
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
  EXPECT_FALSE(l->gp.beam_noise);
  EXPECT_DOUBLE_EQ(l->gp.guard_radius, 0.6);
  EXPECT_EQ(l->gp.guard_blocks, 3);
  EXPECT_DOUBLE_EQ(l->gp.window_length, 4.5);
  EXPECT_DOUBLE_EQ(l->gp.inducing_spacing, 0.3);
  EXPECT_EQ(l->gp.min_ground_points, 9);
  EXPECT_DOUBLE_EQ(l->gp.residual_sigma_floor, 0.0025);
  EXPECT_DOUBLE_EQ(l->step.radius, 0.35);
  EXPECT_EQ(l->step.isolated, IsolatedStep::Zero);
}

TEST(FeatureConfigFile, TheShippedConfigLoadsAndEqualsTheDefaults) {
  auto l = loadFeatureConfig((test::sourceDir() / "features/config/features.yaml").string());
  ASSERT_TRUE(l) << l.status().message();
  // Every key: the loaded config and the built-in defaults save to the same text (the save writes every key,
  // as SaveThenLoadGivesBackEveryKey checks).
  test::TempDir dir;
  const std::string shipped = (dir / "shipped.yaml").string(), defaults = (dir / "defaults.yaml").string();
  ASSERT_TRUE(saveFeatureConfig(shipped, *l));
  ASSERT_TRUE(saveFeatureConfig(defaults, FeatureConfig{}));
  std::ifstream a(shipped), b(defaults);
  const std::string ta((std::istreambuf_iterator<char>(a)), {}), tb((std::istreambuf_iterator<char>(b)), {});
  EXPECT_EQ(ta, tb);
  EXPECT_NE(ta.find("guard_blocks: 1"), std::string::npos);
  EXPECT_NE(ta.find("radius: wheel_radius"), std::string::npos);
}

TEST(FeatureConfigFile, BeamNoiseOffHashesAsTheConfigBeforeTheKeyExisted) {
  // Boundaries trained before gp.beam_noise hashed a text without the key, and computed their features with
  // sn alone: beam_noise false must give that hash, beam_noise true another.
  FeatureConfig off;
  off.gp.beam_noise = false;
  std::string before = formatFeatureConfig(off);
  const std::string line = "  beam_noise: false\n";
  ASSERT_NE(before.find(line), std::string::npos);
  before.erase(before.find(line), line.size());
  EXPECT_EQ(featureConfigHash(off), contentHash(before));
  EXPECT_NE(featureConfigHash(FeatureConfig{}), featureConfigHash(off));
  // Pinned: the defaults' hash before the key existed (the same rule gives the ISR-M1's samples of a9fdbdd their
  // hash 2686093d71802345 again). A change to the written text changes it, and every stored boundary with it.
  EXPECT_EQ(featureConfigHash(off), "261e72864ad3c67f");
}

TEST(FeatureConfigFile, StepRadiusIsTheRobotsWheelRadiusOrANumber) {
  test::TempDir dir;
  const std::string path = (dir / "features.yaml").string();
  auto load = [&](const std::string& text) {
    std::ofstream(path) << text;
    return loadFeatureConfig(path);
  };
  auto wheel = load("step:\n  radius: wheel_radius\n");
  ASSERT_TRUE(wheel) << wheel.status().message();
  EXPECT_TRUE(wheel->step.wheel_radius);
  FeatureConfig resolved = *wheel;
  applyRobotToFeatureConfig(resolved, 0.075);
  EXPECT_FALSE(resolved.step.wheel_radius);
  EXPECT_DOUBLE_EQ(resolved.step.radius, 0.075);
  // The resolved window is a number like any other: the hash of the Tetra-DS's features equals an explicit
  // 0.075 m, so samples and boundaries record what the features used.
  auto explicit_radius = load("step:\n  radius: 0.075\n");
  ASSERT_TRUE(explicit_radius) << explicit_radius.status().message();
  EXPECT_FALSE(explicit_radius->step.wheel_radius);
  applyRobotToFeatureConfig(*explicit_radius, 0.3);  // a number is kept whatever the robot
  EXPECT_DOUBLE_EQ(explicit_radius->step.radius, 0.075);
  EXPECT_EQ(featureConfigHash(resolved), featureConfigHash(*explicit_radius));
  EXPECT_NE(featureConfigHash(resolved), featureConfigHash(*wheel));
  // Anything else is refused naming the key and both accepted forms.
  for (const char* text : {"step:\n  radius: wheel\n", "step:\n  radius:\n", "step:\n  radius: [0.1]\n"}) {
    auto wrong = load(text);
    ASSERT_FALSE(wrong) << text;
    EXPECT_NE(wrong.status().message().find("step.radius"), std::string::npos) << wrong.status().message();
    EXPECT_NE(wrong.status().message().find("a number [m] or wheel_radius"), std::string::npos)
        << wrong.status().message();
  }
  auto quoted = load("step:\n  radius: \"wheel_radius\"\n");
  ASSERT_TRUE(quoted) << quoted.status().message();
  EXPECT_TRUE(quoted->step.wheel_radius);
}

TEST(FeatureConfigFile, UnknownKeyIsBadInputNamingFileLineAndKey) {
  test::TempDir dir;
  const std::string path = (dir / "bad.yaml").string();
  writeText(path, "window:\n  size: 20\ngp:\n  length_scale: 0.5\n  lenght_scale: 0.4\n");
  auto l = loadFeatureConfig(path);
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
  auto l = loadFeatureConfig(path);
  ASSERT_FALSE(l);
  EXPECT_EQ(l.status().code(), StatusCode::BadInput);
  EXPECT_NE(l.status().message().find("noise_sigma"), std::string::npos) << l.status().message();
}

TEST(FeatureConfigFile, MissingFileIsNotFound) {
  test::TempDir dir;
  auto l = loadFeatureConfig((dir / "absent.yaml").string());
  ASSERT_FALSE(l);
  EXPECT_EQ(l.status().code(), StatusCode::NotFound);
}

TEST(FeatureConfigFile, MutatedFilesLoadOrNameTheKey) {
  test::TempDir dir;
  const std::string valid = (dir / "valid.yaml").string();
  ASSERT_TRUE(saveFeatureConfig(valid, FeatureConfig{}));
  std::ifstream in(valid);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_GT(test::checkYamlMutations(text, dir.path(), "features.yaml", loadFeatureConfig), 250);
}

TEST(FeatureConfigFile, ValuesOutsideTheirDocumentedRangeAreRefused) {
  test::TempDir dir;
  const std::string path = (dir / "f.yaml").string();
  test::expectRefusedNamingKey(
      path,
      {
          {"window:\n  size: 1\n", "window.size"},
          {"window:\n  size: 10001\n", "window.size"},
          {"window:\n  min_entries: 30\n", "window.min_entries"},  // above size 20
          {"window:\n  sigma_floor: 0\n", "window.sigma_floor"},
          {"window:\n  advance_distance: -0.01\n", "window.advance_distance"},
          {"window:\n  recompute_every: 0\n", "window.recompute_every"},
          {"segmentation:\n  tolerance: 0\n", "segmentation.tolerance"},
          {"segmentation:\n  min_points: 1\n", "segmentation.min_points"},
          {"ground:\n  max_slope: 1.6\n", "ground.max_slope"},
          {"ground:\n  expected_height: 11\n", "ground.expected_height"},
          {"gp:\n  length_scale: 0\n", "gp.length_scale"},
          {"gp:\n  noise_sigma: 1.5\n", "gp.noise_sigma"},
          {"gp:\n  prior: linear\n", "gp.prior"},
          {"gp:\n  guard_blocks: 0\n", "gp.guard_blocks"},
          {"gp:\n  window_length: 0.4\n", "gp.window_length"},  // not above guard_radius 0.5
          {"gp:\n  residual_sigma_floor: 0\n", "gp.residual_sigma_floor"},
          {"step:\n  radius: -0.1\n", "step.radius"},
          {"step:\n  isolated: flat\n", "step.isolated"},
          {"window: 3\n", "window"},
      },
      loadFeatureConfig);
  std::ofstream(path, std::ios::trunc) << "ground:\n  expected_height: -0.3\nstep:\n  radius: 0\n";
  auto l = loadFeatureConfig(path);
  ASSERT_TRUE(l) << l.status().message();
  EXPECT_DOUBLE_EQ(l->ground.expected_height, -0.3);
}

}  // namespace
}  // namespace tread
