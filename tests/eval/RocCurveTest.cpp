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
