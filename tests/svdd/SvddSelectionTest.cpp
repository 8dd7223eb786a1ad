#include "tread/svdd/SvddSelection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include <gtest/gtest.h>

namespace tread {
namespace {

/// Time-ordered scaled samples like (sqrt d, r) of a robot driving on one floor: half-normal and normal, with
/// neighbouring rows correlated (an AR(1) walk per scan line).
Eigen::MatrixXd timeOrdered(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd x(n, 2);
  double a = 0.0, b = 0.0;
  const double keep = 0.6, fresh = std::sqrt(1.0 - keep * keep);
  for (int i = 0; i < n; ++i) {
    a = keep * a + fresh * normal(rng);
    b = keep * b + fresh * normal(rng);
    x.row(i) << std::abs(a), b;
  }
  return x;
}

const std::vector<uint8_t> kFlags = {1, 0};

SvddSelectionConfig smallConfig() {
  SvddSelectionConfig c;
  c.gammas = {0.1, 0.5, 2.0};
  c.nus = {0.001, 0.003, 0.02};
  c.volume_points = 20000;
  c.min_heldout = 1000;
  return c;
}

TEST(SvddSelection, DefaultGridChoosesAnEligibleBoundedCell) {
  const Eigen::MatrixXd x = timeOrdered(5000, 1);
  const SvddSelectionConfig config;
  ASSERT_GE(config.gammas.size(), 5u);
  ASSERT_GE(config.nus.size(), 5u);
  auto sel = selectSvdd(x, kFlags, config);
  ASSERT_TRUE(sel) << sel.status().message();
  EXPECT_TRUE(sel->criterion_met) << formatCvTable(*sel);
  EXPECT_TRUE(sel->chosen.eligible);
  EXPECT_GE(sel->chosen.acceptance, 0.997);
  EXPECT_EQ(sel->chosen.heldout, 5000);
  EXPECT_FALSE(sel->chosen.accepts_face);
  EXPECT_TRUE(std::isfinite(sel->chosen.volume));
  ASSERT_TRUE(sel->model);
  EXPECT_EQ(sel->model->params().gamma, sel->chosen.gamma);
  EXPECT_EQ(sel->model->params().nu, sel->chosen.nu);
  EXPECT_EQ(sel->table.size(), config.gammas.size() * config.nus.size());
  // No eligible cell is smaller than the chosen one by more than the tie tolerance.
  for (const auto& c : sel->table) {
    if (c.eligible) {
      EXPECT_GE(c.volume, sel->chosen.volume - 2.0 * std::hypot(c.volume_se, sel->chosen.volume_se) - 1e-12);
    }
  }
  const std::string text = formatCvTable(*sel);
  EXPECT_NE(text.find("<- chosen"), std::string::npos);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), static_cast<long>(sel->table.size()) + 1);
  // Cells never trained on all samples show "-", not a NaN volume and 0 support vectors.
  EXPECT_EQ(text.find("nan"), std::string::npos) << text;
}

TEST(SvddSelection, OnlyLargeNuMissesTheCriterionAndSaysSo) {
  SvddSelectionConfig c = smallConfig();
  c.nus = {0.05, 0.1};
  auto sel = selectSvdd(timeOrdered(3000, 2), kFlags, c);
  ASSERT_TRUE(sel) << sel.status().message();
  EXPECT_FALSE(sel->criterion_met);
  ASSERT_FALSE(sel->warnings.empty());
  EXPECT_NE(sel->warnings.back().find("no (gamma, nu) cell met the criterion"), std::string::npos);
  ASSERT_TRUE(sel->model);
  EXPECT_FALSE(sel->chosen.accepts_face);
  // The highest acceptance among the bounded cells; every cell of higher acceptance reached a face.
  double best = 0.0;
  for (const auto& cell : sel->table) {
    EXPECT_FALSE(cell.eligible);
    best = std::max(best, cell.acceptance);
    if (cell.acceptance > sel->chosen.acceptance) {
      EXPECT_TRUE(cell.accepts_face) << formatCvTable(*sel);
    }
  }
  EXPECT_LT(best, 0.997);
}

TEST(SvddSelection, TooFewHeldOutSamplesWarnsOnceAndNothingIsEligible) {
  SvddSelectionConfig c = smallConfig();
  c.min_heldout = 5000;
  auto sel = selectSvdd(timeOrdered(2000, 3), kFlags, c);
  ASSERT_TRUE(sel);
  EXPECT_FALSE(sel->criterion_met);
  const auto n = std::count_if(sel->warnings.begin(), sel->warnings.end(), [](const std::string& w) {
    return w.find("below min_heldout") != std::string::npos;
  });
  EXPECT_EQ(n, 1);
}

TEST(SvddSelection, SameSeedGivesTheSameTableForAnyThreadCount) {
  const Eigen::MatrixXd x = timeOrdered(2500, 4);
  SvddSelectionConfig c = smallConfig();
  c.min_acceptance = 0.99;  // so several cells get a volume
  c.threads = 1;
  auto one = selectSvdd(x, kFlags, c);
  c.threads = 2;
  auto two = selectSvdd(x, kFlags, c);
  c.threads = 3;
  auto three = selectSvdd(x, kFlags, c);
  ASSERT_TRUE(one && two && three);
  ASSERT_EQ(one->table.size(), two->table.size());
  int with_volume = 0;
  for (size_t i = 0; i < one->table.size(); ++i)
    for (const auto* other : {&two->table[i], &three->table[i]}) {
      const auto& a = one->table[i];
      EXPECT_EQ(a.accepted, other->accepted);
      EXPECT_EQ(a.support_vectors, other->support_vectors);
      EXPECT_EQ(a.accepts_face, other->accepts_face);
      EXPECT_EQ(a.eligible, other->eligible);
      if (std::isnan(a.volume)) {
        EXPECT_TRUE(std::isnan(other->volume));
      } else {
        EXPECT_EQ(a.volume, other->volume);
        ++with_volume;
      }
    }
  EXPECT_GT(with_volume, 2);
  EXPECT_EQ(one->chosen.gamma, two->chosen.gamma);
  EXPECT_EQ(one->chosen.nu, two->chosen.nu);
  // Another seed moves the Monte-Carlo points, hence the volumes.
  c.seed = 99;
  auto other_seed = selectSvdd(x, kFlags, c);
  ASSERT_TRUE(other_seed);
  bool differs = false;
  for (size_t i = 0; i < one->table.size(); ++i)
    if (!std::isnan(one->table[i].volume) && one->table[i].volume != other_seed->table[i].volume)
      differs = true;
  EXPECT_TRUE(differs);
}

/// x uniform in [0, 1], y normal with sigma 3: a tiny gamma's boundary, close to the smallest enclosing ball
/// (radius about 9), pokes far through the x face (at 1.5) of the box.
Eigen::MatrixXd narrowXWideY() {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 3.0);
  Eigen::MatrixXd x(3000, 2);
  for (int i = 0; i < 3000; ++i) x.row(i) << u(rng), normal(rng);
  return x;
}

TEST(SvddSelection, AWideKernelThatReachesTheBoxFacesIsRejected) {
  const Eigen::MatrixXd x = narrowXWideY();
  SvddSelectionConfig c = smallConfig();
  c.gammas = {1e-4, 1.0};
  c.nus = {0.003};
  c.min_acceptance = 0.9;
  auto sel = selectSvdd(x, kFlags, c);
  ASSERT_TRUE(sel) << sel.status().message();
  ASSERT_EQ(sel->table.size(), 2u);
  const auto& wide = sel->table[0];
  EXPECT_GE(wide.acceptance, 0.9);
  EXPECT_TRUE(wide.accepts_face);
  EXPECT_FALSE(wide.eligible);
  EXPECT_FALSE(sel->table[1].accepts_face) << formatCvTable(*sel);
  EXPECT_EQ(sel->chosen.gamma, 1.0);
}

// The fallback (no cell eligible) rejects unbounded cells too: the widest kernel has the highest acceptance
// on a drive whose folds differ, and one that reaches past the box's faces would accept every large value.
TEST(SvddSelection, WhenNoCellPassesTheFallbackTakesTheBestBoundedCell) {
  const Eigen::MatrixXd x = narrowXWideY();
  SvddSelectionConfig c = smallConfig();
  c.gammas = {1e-4, 1.0};
  c.nus = {0.003};
  c.min_acceptance = 1.0;  // no cell can pass
  auto sel = selectSvdd(x, kFlags, c);
  ASSERT_TRUE(sel) << sel.status().message();
  EXPECT_FALSE(sel->criterion_met);
  const auto& wide = sel->table[0];
  const auto& bounded = sel->table[1];
  ASSERT_GT(wide.acceptance, bounded.acceptance) << formatCvTable(*sel);  // else the test shows nothing
  EXPECT_TRUE(wide.accepts_face);
  EXPECT_FALSE(bounded.accepts_face);
  EXPECT_EQ(sel->chosen.gamma, 1.0);
  EXPECT_TRUE(std::isfinite(sel->chosen.volume));
  ASSERT_TRUE(sel->model);
  EXPECT_EQ(sel->model->params().gamma, 1.0);
  ASSERT_FALSE(sel->warnings.empty());
  EXPECT_NE(sel->warnings.back().find("highest acceptance of a bounded boundary"), std::string::npos)
      << sel->warnings.back();
  EXPECT_NE(sel->warnings.back().find("1 cell(s) of higher acceptance accept points on the box's faces"),
            std::string::npos)
      << sel->warnings.back();
  // The table does not depend on how many cells the fallback trained at once.
  c.gammas = {1e-4, 0.5, 1.0, 2.0};
  std::vector<SvddCvCell> first;
  for (int threads : {1, 2, 3}) {
    c.threads = threads;
    auto run = selectSvdd(x, kFlags, c);
    ASSERT_TRUE(run) << run.status().message();
    if (first.empty()) {
      first = run->table;
      continue;
    }
    for (size_t i = 0; i < first.size(); ++i) {
      EXPECT_EQ(run->table[i].support_vectors, first[i].support_vectors) << threads << " threads, cell " << i;
      EXPECT_EQ(run->table[i].accepts_face, first[i].accepts_face) << threads << " threads, cell " << i;
      EXPECT_EQ(std::isnan(run->table[i].volume), std::isnan(first[i].volume)) << threads << ", cell " << i;
    }
  }
  c.threads = 2;
  // With only the unbounded cell there is nothing bounded to take: the highest acceptance, and it says so.
  c.gammas = {1e-4};
  sel = selectSvdd(x, kFlags, c);
  ASSERT_TRUE(sel) << sel.status().message();
  EXPECT_TRUE(sel->chosen.accepts_face);
  EXPECT_NE(sel->warnings.back().find("every cell accepts points on the box's faces"), std::string::npos)
      << sel->warnings.back();
}

TEST(SvddSelection, FoldsAreContiguousInTime) {
  // A drift over time: held-out blocks at the ends lie beyond what the other folds saw, so contiguous folds
  // accept fewer held-out samples than the same rows shuffled (where every fold sees the whole range).
  std::mt19937_64 rng(12);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = 4000;
  Eigen::MatrixXd drift(n, 2);
  for (int i = 0; i < n; ++i) drift.row(i) << std::abs(normal(rng)), normal(rng) * 0.5 + 6.0 * i / n;
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  Eigen::MatrixXd shuffled(n, 2);
  for (int i = 0; i < n; ++i) shuffled.row(i) = drift.row(order[static_cast<size_t>(i)]);
  SvddSelectionConfig c = smallConfig();
  c.gammas = {0.5};
  c.nus = {0.003};
  auto in_time = selectSvdd(drift, kFlags, c);
  auto random = selectSvdd(shuffled, kFlags, c);
  ASSERT_TRUE(in_time && random);
  EXPECT_LT(in_time->table[0].acceptance, 0.95);
  EXPECT_LT(in_time->table[0].acceptance, random->table[0].acceptance - 0.03);
  EXPECT_GT(random->table[0].acceptance, 0.98);
}

/// Like the campus's [sqrt d, score, residual]: two folded deviations (half-normal, the second with a long
/// tail, as persistent obstacles beside the path give the score) and one signed residual.
Eigen::MatrixXd foldedWithATail(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::MatrixXd x(n, 3);
  for (int i = 0; i < n; ++i) {
    // One row in ten is a beam beside a persistent obstacle: larger in all three at once.
    const double tail = u(rng) < 0.1 ? 4.0 : 1.0;
    x.row(i) << tail * std::abs(normal(rng)), tail * std::abs(normal(rng)), tail * normal(rng);
  }
  return x;
}

TEST(SvddSelection, MirroredDeviationsKeepTheOriginInsideAWideKernel) {
  // With a wide kernel the boundary is close to the smallest ball around the samples; on folded deviations
  // that ball is centred out in the positive quadrant and its surface runs through the pile of samples at 0,
  // the most floor-like values. Trained on their mirror images as well, 0 is the centre.
  const Eigen::MatrixXd x = foldedWithATail(5000, 21);
  const std::vector<uint8_t> nonnegative = {1, 1, 0}, mirrored = {1, 1, 0};
  SvddSelectionConfig c = smallConfig();
  c.gammas = {0.02};
  c.nus = {0.001};
  auto plain = selectSvdd(x, nonnegative, c);
  auto mirror = selectSvdd(x, nonnegative, c, mirrored);
  ASSERT_TRUE(plain && mirror);
  const double origin[3] = {0.0, 0.0, 0.0}, near[3] = {0.1, 0.05, 0.2};
  EXPECT_LT(plain->model->score(origin), 0.0);
  EXPECT_GT(mirror->model->score(origin), 0.0);
  EXPECT_GT(mirror->model->score(near), 0.0);
  // Held-out rows are scored as given: the acceptance is that of the samples, not of their images, and it
  // stays of the same order (half the tail rows are now on the mirror side, so it may be lower).
  EXPECT_GT(mirror->chosen.acceptance, 0.95) << formatCvTable(*mirror);
  // Far out it is still a boundary: a point beyond every sample in both folded features is rejected.
  const double far[3] = {8.0, 30.0, 0.0};
  EXPECT_LT(mirror->model->score(far), 0.0);
}

TEST(SvddSelection, RefusesBadInput) {
  const Eigen::MatrixXd x = timeOrdered(100, 5);
  SvddSelectionConfig c = smallConfig();
  EXPECT_EQ(selectSvdd(x.topRows(9), kFlags, c).status().code(), StatusCode::BadInput);
  Eigen::MatrixXd nan = x;
  nan(50, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(selectSvdd(nan, kFlags, c).status().code(), StatusCode::BadInput);
  EXPECT_EQ(selectSvdd(x, {1}, c).status().code(), StatusCode::BadInput);
  SvddSelectionConfig empty = c;
  empty.gammas.clear();
  EXPECT_EQ(selectSvdd(x, kFlags, empty).status().code(), StatusCode::BadInput);
  empty = c;
  empty.nus.clear();
  EXPECT_EQ(selectSvdd(x, kFlags, empty).status().code(), StatusCode::BadInput);
  SvddSelectionConfig bad = c;
  bad.nus = {1.5};
  EXPECT_EQ(selectSvdd(x, kFlags, bad).status().code(), StatusCode::BadInput);
  bad = c;
  bad.gammas = {0.0};
  EXPECT_EQ(selectSvdd(x, kFlags, bad).status().code(), StatusCode::BadInput);
  EXPECT_TRUE(selectSvdd(x.topRows(10), kFlags, c));
  // Mirrored flags: one per feature, and only on a nonnegative one (a signed feature has no fold).
  EXPECT_EQ(selectSvdd(x, kFlags, c, {1}).status().code(), StatusCode::BadInput);
  EXPECT_EQ(selectSvdd(x, kFlags, c, {0, 1}).status().code(), StatusCode::BadInput);
  EXPECT_TRUE(selectSvdd(x, kFlags, c, {1, 0}));
}

TEST(FeatureBox, SpansTheQuantilesWidenedOnTheFaces) {
  Eigen::MatrixXd x(1001, 2);
  for (int i = 0; i <= 1000; ++i) x.row(i) << i / 1000.0, (i - 500) / 100.0;  // [0, 1] and [-5, 5]
  const FeatureBox box = FeatureBox::fromSamples(x, {1, 0}, 0.999, 0.5);
  EXPECT_EQ(box.lower_is_face, (std::vector<uint8_t>{0, 1}));
  EXPECT_DOUBLE_EQ(box.lower(0), 0.0);
  EXPECT_NEAR(box.upper(0), 0.999 * 1.5, 1e-12);
  EXPECT_NEAR(box.lower(1), -4.99 - 0.5 * 9.98, 1e-12);
  EXPECT_NEAR(box.upper(1), 4.99 + 0.5 * 9.98, 1e-12);
  const double in[2] = {0.5, 0.0}, out[2] = {-0.01, 0.0};
  EXPECT_TRUE(box.contains(in));
  EXPECT_FALSE(box.contains(out));
}

}  // namespace
}  // namespace tread
