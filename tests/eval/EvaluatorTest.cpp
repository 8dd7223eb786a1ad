#include "tread/eval/Evaluator.hpp"

#include <limits>

#include <gtest/gtest.h>

#include "EvalFixtures.hpp"

namespace tread {
namespace {

TEST(Evaluator, TraversableTopsOfRaisedPiecesAreCountedBySurface) {
  // Beam 0 is the open floor, beam 1 the traversable top of a box (wider than the footprint), rejected.
  TruthSet t = test::smallTruth(2);
  for (TruthScan& s : t.scans) {
    s.cls = {0, 0, 1, 2};
    s.type = {0, 1, 2, 0};
  }
  const Predictions p = test::smallPredictions(2, {0, 1, 1, 2}, {1.0f, -1.0f, -0.5f, std::nanf("")}, "svdd");
  auto r = Evaluator::evaluate(p, "pred.tbt", t);
  ASSERT_TRUE(r) << r.status().message();
  ASSERT_EQ(r->by_surface.size(), 2u);
  EXPECT_DOUBLE_EQ(r->by_surface.at(0).recall(), 1.0);
  EXPECT_EQ(r->by_surface.at(1).fn, 2);
  EXPECT_DOUBLE_EQ(r->by_surface.at(1).recall(), 0.0);
  EXPECT_EQ(r->by_type.count(1), 0u) << "a traversable top is no obstacle of its type";
}

TEST(Evaluator, CountsPooledPerTypeAndPerHeight) {
  const TruthSet t = test::smallTruth(3);
  // beam 0 trav -> trav, beam 1 box -> obstacle, beam 2 stairs -> traversable (missed), beam 3 no return.
  const Predictions p =
      test::smallPredictions(3, {0, 1, 0, 2}, {1.0f, -1.0f, 0.5f, std::nanf("")}, "baseline");
  auto r = Evaluator::evaluate(p, "pred.tbt", t);
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_EQ(r->name, "baseline");
  EXPECT_EQ(r->scans, 3);
  EXPECT_EQ(r->ignored_beams, 3) << "no-return truth is left out";
  EXPECT_EQ(r->pooled.tp, 3);
  EXPECT_EQ(r->pooled.tn, 3);
  EXPECT_EQ(r->pooled.fp, 3);
  EXPECT_EQ(r->pooled.fn, 0);
  EXPECT_DOUBLE_EQ(r->pooled.specificity(), 0.5);
  EXPECT_DOUBLE_EQ(r->by_type.at(1).specificity(), 1.0);
  EXPECT_DOUBLE_EQ(r->by_type.at(2).specificity(), 0.0);
  // Traversable beams by what they hit: beam 0, the open floor, kept in every scan; obstacles never counted.
  ASSERT_EQ(r->by_surface.size(), 1u);
  EXPECT_EQ(r->by_surface.at(0).tp, 3);
  EXPECT_EQ(r->by_surface.at(0).obstacles(), 0);
  const auto& bins = Evaluator::heightBins();
  for (size_t b = 0; b < bins.size(); ++b) {
    if (bins[b].name == "height 2-4 cm") {
      EXPECT_EQ(r->by_height[b].tn, 3) << "a nominal 4 cm box";
    }
    if (bins[b].name == "depth 10-30 cm") {
      EXPECT_EQ(r->by_height[b].fp, 3) << "a 15 cm stair";
    }
    if (bins[b].name == "height 4-10 cm") {
      EXPECT_EQ(r->by_height[b].obstacles(), 0);
    }
  }
  ASSERT_TRUE(r->roc.has_value());
  EXPECT_EQ(r->scored_with_score, 9);
  // Positive scores 1.0; obstacles -1.0 and 0.5: every traversable outranks every obstacle.
  EXPECT_DOUBLE_EQ(r->roc->auc(), 1.0);
}

TEST(Evaluator, SigmaBinsUseTheBeamsOwnHeightAndNoise) {
  TruthSet t = test::smallTruth(2);
  // Beam 1 is a box side hit 2 mm up (the box is nominally 4 cm), beam 2 a stair hit 15 cm down.
  for (auto& s : t.scans) s.own_height = {0.0f, 0.002f, -0.15f, std::nanf("")};
  Predictions p = test::smallPredictions(2, {0, 0, 1, 2}, {1.0f, 0.5f, -1.0f, std::nanf("")}, "svdd");
  auto plain = Evaluator::evaluate(p, "pred.tbt", t);
  ASSERT_TRUE(plain);
  EXPECT_TRUE(plain->by_sigma.empty()) << "no sigma_h column, no sigma bins";
  p.has_sigma_h = true;
  for (auto& s : p.scans) s.sigma_h = {0.01f, 0.01f, 0.01f, 0.01f};
  auto r = Evaluator::evaluate(p, "pred.tbt", t);
  ASSERT_TRUE(r) << r.status().message();
  const auto& bins = Evaluator::sigmaBins();
  ASSERT_EQ(r->by_sigma.size(), bins.size());
  EXPECT_EQ(bins.front().lo, 0.0);
  EXPECT_EQ(bins.back().lo, 5.0);
  // 0.2 sigma: the floor beside a step, missed; 15 sigma: at least 5 sigma_h, detected.
  EXPECT_EQ(r->by_sigma.front().fp, 2);
  EXPECT_EQ(r->by_sigma.front().tn, 0);
  EXPECT_EQ(r->by_sigma.back().tn, 2);
  EXPECT_EQ(r->by_sigma.back().fp, 0);
  for (size_t b = 1; b + 1 < bins.size(); ++b) EXPECT_EQ(r->by_sigma[b].obstacles(), 0);
  // Traversable beams never enter the sigma bins; a beam without sigma_h is left out of them.
  for (auto& s : p.scans) s.sigma_h[2] = std::nanf("");
  auto no_sigma = Evaluator::evaluate(p, "pred.tbt", t);
  ASSERT_TRUE(no_sigma);
  EXPECT_EQ(no_sigma->by_sigma.back().obstacles(), 0);
}

TEST(Evaluator, InfiniteScoresAreRankedAndNaNScoresLeftOutOfTheRoc) {
  const TruthSet t = test::smallTruth(1);
  // Beam 0 (traversable) is as sure as a score gets, beams 1 and 2 (obstacles) the opposite and NaN.
  const float inf = std::numeric_limits<float>::infinity();
  const Predictions p = test::smallPredictions(1, {0, 1, 1, 2}, {inf, -inf, std::nanf(""), 0.0f}, "b");
  auto r = Evaluator::evaluate(p, "pred.tbt", t);
  ASSERT_TRUE(r) << r.status().message();
  ASSERT_TRUE(r->roc.has_value());
  EXPECT_EQ(r->scored_with_score, 2) << "the NaN beam has no rank; the two infinite ones have";
  EXPECT_DOUBLE_EQ(r->roc->auc(), 1.0);
  // The same two beams the other way round rank the obstacle first.
  const Predictions q = test::smallPredictions(1, {1, 0, 1, 2}, {-inf, inf, std::nanf(""), 0.0f}, "b");
  auto w = Evaluator::evaluate(q, "pred.tbt", t);
  ASSERT_TRUE(w && w->roc.has_value());
  EXPECT_DOUBLE_EQ(w->roc->auc(), 0.0);
}

TEST(Evaluator, UnknownPredictionsAreCoverage) {
  const TruthSet t = test::smallTruth(2);
  const Predictions p = test::smallPredictions(2, {2, 1, 2, 2}, {NAN, NAN, NAN, NAN}, "svdd");
  auto r = Evaluator::evaluate(p, "pred.tbt", t);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->pooled.scored(), 6);
  EXPECT_NEAR(r->pooled.coverage(), 2.0 / 6.0, 1e-12);
  EXPECT_EQ(r->pooled.unknown_traversable, 2);
  EXPECT_EQ(r->pooled.unknown_obstacle, 2);
  EXPECT_FALSE(r->roc.has_value()) << "no scores, no ROC";
}

TEST(Evaluator, MismatchesNameBothFiles) {
  const TruthSet t = test::smallTruth(3);
  auto beams = Evaluator::evaluate(test::smallPredictions(3, {0, 0, 0}, {1, 1, 1}, "b"), "pred.tbt", t);
  ASSERT_FALSE(beams);
  EXPECT_EQ(beams.status().code(), StatusCode::BadInput);
  EXPECT_NE(beams.status().message().find("pred.tbt"), std::string::npos);
  EXPECT_NE(beams.status().message().find("truth-dir"), std::string::npos);
  EXPECT_NE(beams.status().message().find("beam count"), std::string::npos);
  auto scans = Evaluator::evaluate(test::smallPredictions(2, {0, 0, 0, 0}, {1, 1, 1, 1}, "b"), "pred.tbt", t);
  ASSERT_FALSE(scans);
  EXPECT_NE(scans.status().message().find("scan count"), std::string::npos);
  Predictions shifted = test::smallPredictions(3, {0, 0, 0, 0}, {1, 1, 1, 1}, "b");
  shifted.scans[1].stamp_ns += 7;
  shifted.by_stamp.clear();
  for (size_t k = 0; k < shifted.scans.size(); ++k)
    shifted.by_stamp[shifted.scans[k].stamp_ns] = static_cast<int>(k);
  auto stamps = Evaluator::evaluate(shifted, "pred.tbt", t);
  ASSERT_FALSE(stamps);
  EXPECT_NE(stamps.status().message().find("stamp 1100"), std::string::npos);
}

TEST(Evaluator, DatasetTruthMayBeASubsetOfThePredictions) {
  TruthSet t = test::smallTruth(2);
  t.dataset = true;
  auto r = Evaluator::evaluate(test::smallPredictions(5, {0, 1, 1, 0}, {1, -1, -1, 1}, "b"), "pred.tbt", t);
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_EQ(r->scans, 2);
  EXPECT_EQ(r->unlabelled_scans, 3);
}

TEST(Evaluator, ADatasetFrameWithoutPredictionsIsNamedByItsFile) {
  // Two scan lines of one frame file and one of another: frames are counted apart from scan lines.
  TruthSet t = test::smallTruth(3);
  t.dataset = true;
  t.frame_files = {"frames/100.bin", "frames/200.bin"};
  t.scans[0].frame = t.scans[1].frame = 0;
  t.scans[2].frame = 1;
  auto r = Evaluator::evaluate(test::smallPredictions(3, {0, 1, 1, 0}, {1, -1, -1, 1}, "b"), "pred.tbt", t);
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_EQ(r->scans, 3);
  EXPECT_EQ(r->frames, 2);
  // Predictions made from another folder: the frame that has none is named, not only its stamp.
  r = Evaluator::evaluate(test::smallPredictions(2, {0, 1, 1, 0}, {1, -1, -1, 1}, "b"), "pred.tbt", t);
  ASSERT_FALSE(r);
  EXPECT_NE(r.status().message().find("frames/200.bin"), std::string::npos) << r.status().message();
  EXPECT_NE(r.status().message().find("this folder"), std::string::npos) << r.status().message();
}

}  // namespace
}  // namespace tread
