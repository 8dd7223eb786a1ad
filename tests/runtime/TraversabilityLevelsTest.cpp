#include "tread/runtime/TraversabilityLevels.hpp"

#include <limits>

#include <gtest/gtest.h>

#include "tread/core/Labels.hpp"
#include "tread/runtime/BeamClassifier.hpp"

namespace tread {
namespace {

constexpr uint8_t kTrav = labelCode(PredictedLabel::Traversable), kObst = labelCode(PredictedLabel::Obstacle),
                  kUnk = labelCode(PredictedLabel::Unknown);
constexpr uint8_t kSafe = labelCode(TraversabilityLevel::Safe),
                  kRisky = labelCode(TraversabilityLevel::Risky),
                  kObstacle = labelCode(TraversabilityLevel::Obstacle),
                  kUnknown = labelCode(TraversabilityLevel::Unknown);

TEST(TraversabilityLevels, TheBandAroundTheBoundaryIsRiskyOnBothSides) {
  const LevelParams p{0.1, 0.7};
  EXPECT_EQ(levelOf(kTrav, 0.5f, false, p), kSafe);
  EXPECT_EQ(levelOf(kTrav, 0.1f, false, p), kSafe) << "the band is open at its edge";
  EXPECT_EQ(levelOf(kTrav, 0.05f, false, p), kRisky);
  EXPECT_EQ(levelOf(kObst, -0.05f, false, p), kRisky);
  EXPECT_EQ(levelOf(kObst, -0.5f, false, p), kObstacle);
  EXPECT_EQ(levelOf(kUnk, 0.5f, false, p), kUnknown);
}

TEST(TraversabilityLevels, UncertainMaterialIsAtLeastRiskyButAnObstacleStaysOne) {
  const LevelParams p{0.1, 0.7};
  EXPECT_EQ(levelOf(kTrav, 0.9f, true, p), kRisky);
  EXPECT_EQ(levelOf(kObst, -0.9f, true, p), kObstacle);
  EXPECT_EQ(levelOf(kTrav, std::numeric_limits<float>::quiet_NaN(), false, p), kSafe)
      << "a classifier without scores has no band";
}

TEST(TraversabilityLevels, AssignLevelsFillsEveryBeam) {
  BeamDecisions d;
  d.reset(3);
  d.label = {kTrav, kObst, kUnk};
  d.margin = {0.02f, -0.8f, 0.0f};
  assignLevels(d, LevelParams{});
  EXPECT_EQ(d.level, (std::vector<uint8_t>{kRisky, kObstacle, kUnknown}));
}

TEST(TraversabilityLevels, ParametersOutsideTheirRangeAreRefusedByName) {
  EXPECT_TRUE(validateLevelParams({0.0, 1.0}));
  const Status a = validateLevelParams({1.5, 0.7});
  EXPECT_FALSE(a);
  EXPECT_NE(a.message().find("risky_band"), std::string::npos);
  const Status b = validateLevelParams({0.1, -0.1});
  EXPECT_NE(b.message().find("min_material_probability"), std::string::npos);
}

}  // namespace
}  // namespace tread
