#include "tread/eval/RocCurve.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "TestData.hpp"

namespace tread {
namespace {

TEST(RocCurve, PerfectSeparationIsOne) {
  auto c = RocCurve::compute({{3.0f, true}, {2.0f, true}, {-1.0f, false}, {-2.0f, false}});
  EXPECT_DOUBLE_EQ(c.auc(), 1.0);
  EXPECT_EQ(c.positives(), 2);
  EXPECT_EQ(c.negatives(), 2);
  EXPECT_EQ(c.points().front(), std::make_pair(0.0, 0.0));
  EXPECT_EQ(c.points().back(), std::make_pair(1.0, 1.0));
}

TEST(RocCurve, ReversedIsZero) {
  auto c = RocCurve::compute({{-3.0f, true}, {-2.0f, true}, {1.0f, false}, {2.0f, false}});
  EXPECT_DOUBLE_EQ(c.auc(), 0.0);
}

TEST(RocCurve, AllTiedIsHalf) {
  auto c = RocCurve::compute({{1.0f, true}, {1.0f, false}, {1.0f, true}, {1.0f, false}, {1.0f, false}});
  EXPECT_DOUBLE_EQ(c.auc(), 0.5);
}

// Mann-Whitney by hand: positives {0.9, 0.4, 0.4}, negatives {0.4, 0.1}: pairs won 1+1 + 0.5+1 + 0.5+1 = 5
// of 6.
TEST(RocCurve, MixedEqualsMannWhitney) {
  auto c = RocCurve::compute({{0.9f, true}, {0.4f, true}, {0.4f, true}, {0.4f, false}, {0.1f, false}});
  EXPECT_NEAR(c.auc(), 5.0 / 6.0, 1e-12);
}

TEST(RocCurve, OneClassHasNoAuc) {
  auto c = RocCurve::compute({{1.0f, true}, {2.0f, true}});
  EXPECT_TRUE(std::isnan(c.auc()));
  EXPECT_TRUE(c.points().empty());
}

/// Every entry's swatch and text inside the legend box, and the box inside the image.
void expectLegendInside(const RocLegendLayout& l, int width, int height) {
  EXPECT_GE(l.left, 0);
  EXPECT_GE(l.top, 0);
  EXPECT_LE(l.left + l.width, width);
  EXPECT_LE(l.top + l.height, height);
  for (const RocLegendEntry& e : l.entries) {
    EXPECT_GE(e.swatch_x, l.left) << e.text;
    EXPECT_GT(e.text_x, e.swatch_x) << e.text;
    EXPECT_LE(e.text_x + e.text_width, l.left + l.width) << e.text;
    EXPECT_GE(e.baseline - e.text_ascent, l.top) << e.text;
    EXPECT_LE(e.baseline + e.text_descent, l.top + l.height) << e.text;
    EXPECT_GT(e.text_width, 0) << e.text;
  }
  for (size_t i = 1; i < l.entries.size(); ++i)
    EXPECT_GE(l.entries[i].baseline - l.entries[i].text_ascent,
              l.entries[i - 1].baseline + l.entries[i - 1].text_descent)
        << "entries must not overlap";
}

TEST(RocCurve, LegendOfShortLabelsSitsInTheLowerRightOfThePlotInTheDefaultFont) {
  const auto l = rocLegendLayout({"baseline  AUC 0.9000", "svdd  AUC 0.9500"}, 640, 640);
  ASSERT_EQ(l.entries.size(), 2u);
  EXPECT_EQ(l.font_scale, 0.45);
  EXPECT_EQ(l.entries[0].text, "baseline  AUC 0.9000") << "nothing shortened";
  expectLegendInside(l, 640, 640);
  // Inside the plot frame (60 px margins), at its lower right.
  EXPECT_LE(l.left + l.width, 580);
  EXPECT_LE(l.top + l.height, 580);
  EXPECT_GT(l.left, 320);
  EXPECT_GT(l.top, 480);
}

TEST(RocCurve, LegendOfLongLabelsStaysInsideTheImage) {
  // The demo's labels (scene, method, model), longer than the space right of x = 0.45 where the legend used
  // to start: they used to run off the right edge.
  const std::vector<std::string> long_labels = {
      "outdoor_campus tread svdd moving [d, score] seed 1  AUC 0.9123",
      "outdoor_campus conventional baseline (nominal mount)  AUC 0.8876",
      "indoor_hall tread svdd single_scan [residual, step]  AUC 0.9912"};
  const auto l = rocLegendLayout(long_labels, 640, 640);
  ASSERT_EQ(l.entries.size(), 3u);
  expectLegendInside(l, 640, 640);
  for (size_t i = 0; i < long_labels.size(); ++i) EXPECT_EQ(l.entries[i].text, long_labels[i]);
  // A label wider than the image at every font: shortened in the middle, its start and end kept.
  std::string huge(300, 'x');
  huge.append("  AUC 0.5000");
  const auto h = rocLegendLayout({"svdd  AUC 0.9", huge}, 640, 640);
  expectLegendInside(h, 640, 640);
  EXPECT_EQ(h.font_scale, 0.3);
  EXPECT_NE(h.entries[1].text.find("..."), std::string::npos);
  EXPECT_EQ(h.entries[1].text.substr(h.entries[1].text.size() - 10), "AUC 0.5000");
  EXPECT_EQ(h.entries[0].text, "svdd  AUC 0.9");
  // Many entries: a smaller font and still inside.
  const auto many = rocLegendLayout(std::vector<std::string>(30, "curve  AUC 0.9000"), 640, 640);
  expectLegendInside(many, 640, 640);
  // The PNG with those labels is written.
  test::TempDir tmp;
  auto a = RocCurve::compute({{0.9f, true}, {0.4f, true}, {0.4f, false}, {0.1f, false}});
  ASSERT_TRUE(writeRocPng((tmp / "roc.png").string(), {a, a, a},
                          {"outdoor_campus tread svdd moving [d, score] seed 1",
                           "outdoor_campus conventional baseline (nominal mount)", std::string(300, 'y')})
                  .isOk());
}

TEST(RocCurve, WritesPng) {
  test::TempDir tmp;
  const auto path = (tmp / "roc.png").string();
  auto a = RocCurve::compute({{0.9f, true}, {0.4f, true}, {0.4f, false}, {0.1f, false}});
  auto b = RocCurve::compute({{0.9f, true}, {0.1f, true}, {0.4f, false}, {0.2f, false}});
  ASSERT_TRUE(writeRocPng(path, {a, b}, {"baseline", "svdd"}).isOk());
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  EXPECT_FALSE(writeRocPng(path, {a}, {}).isOk());
  EXPECT_FALSE(writeRocPng((tmp / "missing" / "roc.png").string(), {a}, {"a"}).isOk());
}

}  // namespace
}  // namespace tread
