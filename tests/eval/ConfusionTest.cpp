#include "tread/eval/Confusion.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace tread {
namespace {

void addN(Confusion& c, TruthLabel t, PredictedLabel p, int n) {
  for (int i = 0; i < n; ++i) c.add(t, p);
}

// The SVDD paper's Fig. 11(c) figure: specificity 183/190 = 0.9632.
TEST(Confusion, HandComputedMatrix) {
  Confusion c;
  addN(c, TruthLabel::Traversable, PredictedLabel::Traversable, 900);
  addN(c, TruthLabel::Traversable, PredictedLabel::Obstacle, 10);
  addN(c, TruthLabel::Obstacle, PredictedLabel::Traversable, 7);
  addN(c, TruthLabel::Obstacle, PredictedLabel::Obstacle, 183);
  EXPECT_EQ(c.tp, 900);
  EXPECT_EQ(c.fn, 10);
  EXPECT_EQ(c.fp, 7);
  EXPECT_EQ(c.tn, 183);
  EXPECT_NEAR(c.precision(), 900.0 / 907.0, 1e-12);
  EXPECT_NEAR(c.recall(), 900.0 / 910.0, 1e-12);
  EXPECT_NEAR(c.specificity(), 183.0 / 190.0, 1e-12);
  EXPECT_NEAR(c.specificity(), 0.9632, 5e-5);
  EXPECT_NEAR(c.accuracy(), 1083.0 / 1100.0, 1e-12);
  EXPECT_NEAR(c.balancedAccuracy(), 0.5 * (900.0 / 910.0 + 183.0 / 190.0), 1e-12);
  EXPECT_DOUBLE_EQ(c.coverage(), 1.0);
}

TEST(Confusion, UnknownCountsOnlyAsCoverage) {
  Confusion c;
  addN(c, TruthLabel::Traversable, PredictedLabel::Traversable, 60);
  addN(c, TruthLabel::Obstacle, PredictedLabel::Obstacle, 20);
  addN(c, TruthLabel::Traversable, PredictedLabel::Unknown, 15);
  addN(c, TruthLabel::Obstacle, PredictedLabel::Unknown, 5);
  EXPECT_EQ(c.scored(), 100);
  EXPECT_DOUBLE_EQ(c.coverage(), 0.8);
  EXPECT_DOUBLE_EQ(c.precision(), 1.0);
  EXPECT_DOUBLE_EQ(c.recall(), 1.0);
  EXPECT_DOUBLE_EQ(c.specificity(), 1.0);
  EXPECT_EQ(c.traversable(), 75);
  EXPECT_EQ(c.obstacles(), 25);
}

TEST(Confusion, LostPointsAreErrorsInRecallAndSpecificity) {
  Confusion c;
  addN(c, TruthLabel::Traversable, PredictedLabel::Traversable, 90);
  addN(c, TruthLabel::Obstacle, PredictedLabel::Obstacle, 18);
  c.addLost(TruthLabel::Traversable);
  c.addLost(TruthLabel::Obstacle);
  c.addLost(TruthLabel::Obstacle);
  c.addLost(TruthLabel::Ignored);
  EXPECT_EQ(c.lost_traversable, 1);
  EXPECT_EQ(c.lost_obstacle, 2);
  EXPECT_EQ(c.scored(), 111);
  EXPECT_DOUBLE_EQ(c.recall(), 90.0 / 91.0);
  EXPECT_DOUBLE_EQ(c.specificity(), 18.0 / 20.0);
  EXPECT_DOUBLE_EQ(c.precision(), 1.0) << "a lost point has no prediction to be precise about";
  EXPECT_DOUBLE_EQ(c.coverage(), 108.0 / 111.0);
  EXPECT_EQ(c.traversable(), 91);
  EXPECT_EQ(c.obstacles(), 20);
  Confusion sum;
  sum += c;
  EXPECT_EQ(sum.lost_traversable, 1);
  EXPECT_EQ(sum.lost_obstacle, 2);
}

TEST(Confusion, IgnoredTruthIsNotCounted) {
  Confusion c;
  c.add(TruthLabel::Ignored, PredictedLabel::Obstacle);
  c.add(TruthLabel::Ignored, PredictedLabel::Unknown);
  EXPECT_EQ(c.scored(), 0);
  EXPECT_TRUE(std::isnan(c.coverage()));
  EXPECT_TRUE(std::isnan(c.precision()));
}

TEST(Confusion, SumsAdd) {
  Confusion a, b;
  a.add(TruthLabel::Traversable, PredictedLabel::Obstacle);
  b.add(TruthLabel::Obstacle, PredictedLabel::Traversable);
  b.add(TruthLabel::Obstacle, PredictedLabel::Unknown);
  a += b;
  EXPECT_EQ(a.fn, 1);
  EXPECT_EQ(a.fp, 1);
  EXPECT_EQ(a.unknown_obstacle, 1);
  EXPECT_EQ(a.scored(), 3);
}

}  // namespace
}  // namespace tread
