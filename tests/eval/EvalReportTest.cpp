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
}

}  // namespace
}  // namespace tread
