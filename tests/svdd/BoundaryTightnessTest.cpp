#include "tread/svdd/BoundaryTightness.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace tread {
namespace {

/// A present model over `names`, box [0, side]^n in scaled units, scale per feature, accepting `fraction`.
BoundaryModelEntry model(std::vector<std::string> names, double side, double scale, double fraction) {
  BoundaryModelEntry e;
  e.present = true;
  e.gamma = 0.5;
  e.nu = 0.01;
  for (const auto& n : names) {
    e.scales.push_back({n, FeatureTransform::Identity, scale, false});
    e.box_lower.push_back(0.0);
    e.box_upper.push_back(side);
  }
  SvddCvCell other;
  other.gamma = 2.0;
  other.nu = 0.01;
  other.volume = 0.001;
  SvddCvCell chosen;
  chosen.gamma = 0.5;
  chosen.nu = 0.01;
  chosen.volume = fraction;
  e.cv = {other, chosen};
  return e;
}

TEST(BoundaryTightness, TheAcceptedVolumeIsInUnscaledFeatureUnits) {
  const BoundaryModelEntry e = model({"d", "score"}, 4.0, 0.01, 0.25);
  EXPECT_NEAR(acceptedVolume(e), 0.25 * (4.0 * 0.01) * (4.0 * 0.01), 1e-15) << "the chosen cell, not another";
  BoundaryModelEntry absent;
  EXPECT_TRUE(std::isnan(acceptedVolume(absent)));
}

TEST(BoundaryTightness, TheSmallestVolumeWinsAmongComparableModels) {
  std::vector<BoundaryManifest> m(3);
  m[0].moving = model({"d", "score"}, 4.0, 0.02, 0.3);
  m[1].moving = model({"d", "score"}, 4.0, 0.01, 0.3);  // half the spread per feature: a quarter the volume
  m[2].moving = model({"d", "score"}, 4.0, 0.01, 0.5);
  for (auto& x : m) x.single_scan = model({"residual"}, 4.0, 0.01, 0.5);
  EXPECT_EQ(tightestBoundary(m), 1u);
  // Different moving features: compare single_scan instead.
  m[2].moving = model({"d", "r"}, 4.0, 0.001, 0.1);
  m[0].single_scan = model({"residual"}, 4.0, 0.005, 0.5);
  EXPECT_EQ(tightestBoundary(m), 0u);
  // Nothing comparable at all.
  m[1].single_scan = model({"step"}, 4.0, 0.01, 0.5);
  EXPECT_FALSE(tightestBoundary(m));
  EXPECT_FALSE(tightestBoundary({}));
}

}  // namespace
}  // namespace tread
