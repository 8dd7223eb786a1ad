#include "tread/eval/EvalReport.hpp"

#include <gtest/gtest.h>

#include "EvalFixtures.hpp"

namespace tread {
namespace {

TEST(EvalReport, SideBySideColumnsAndJson) {
  const TruthSet t = test::smallTruth(2);
  auto a =
      Evaluator::evaluate(test::smallPredictions(2, {0, 1, 0, 2}, {1, -1, 1, NAN}, "baseline"), "a.tbt", t);
  auto b = Evaluator::evaluate(test::smallPredictions(2, {0, 1, 1, 2}, {1, -1, -1, NAN}, "svdd"), "b.tbt", t);
  ASSERT_TRUE(a && b);
  const EvalReport rep(t, {*a, *b});
  const std::string text = rep.text();
  // One line holds both names, and the specificity line both figures.
  EXPECT_NE(text.find("baseline"), std::string::npos);
  const auto names = text.substr(text.find("baseline"));
  EXPECT_LT(names.find("svdd"), names.find('\n'));
  const auto spec = text.substr(text.find("specificity TN/(TN+FP)"));
  const auto line = spec.substr(0, spec.find('\n'));
  EXPECT_NE(line.find("0.5000 (2/4)"), std::string::npos) << line;
  EXPECT_NE(line.find("1.0000 (4/4)"), std::string::npos) << line;
  EXPECT_NE(text.find("stairs_down"), std::string::npos);
  EXPECT_NE(text.find("height 2-4 cm"), std::string::npos);
  const std::string json = rep.json();
  EXPECT_NE(json.find("\"name\": \"svdd\""), std::string::npos);
  EXPECT_NE(json.find("\"specificity\": 0.5"), std::string::npos);
  EXPECT_NE(json.find("\"by_height\""), std::string::npos);
  EXPECT_NE(json.find("\"auc\": 1"), std::string::npos);
  // Only the open floor was hit by traversable beams: no surface table in the text, the open floor in JSON.
  EXPECT_EQ(text.find("recall by surface hit"), std::string::npos);
  EXPECT_NE(json.find("\"by_surface\": [\n       {\"type\": 0, \"name\": \"open floor\""), std::string::npos)
      << json;
}

TEST(EvalReport, TraversableTopsGetTheirOwnRecallRows) {
  TruthSet t = test::smallTruth(2);
  for (TruthScan& s : t.scans) s.cls = {0, 0, 1, 2};  // beam 1: the traversable top of a box
  auto a = Evaluator::evaluate(test::smallPredictions(2, {0, 1, 1, 2}, {1, -1, -1, NAN}, "svdd"), "a.tbt", t);
  ASSERT_TRUE(a);
  const std::string text = EvalReport(t, {*a}).text();
  const auto at = text.find("recall by surface hit");
  ASSERT_NE(at, std::string::npos) << text;
  const std::string rows = text.substr(at);
  EXPECT_NE(rows.find("open floor"), std::string::npos);
  const auto box = rows.substr(rows.find("top of box"));
  EXPECT_NE(box.substr(0, box.find('\n')).find("0.0000 (0/2)"), std::string::npos) << box;
}

}  // namespace
}  // namespace tread
