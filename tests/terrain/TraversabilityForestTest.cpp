// TraversabilityForest: three levels learnt from separable features, ties to the more severe level
// (mostVotedLevel), points without features, and the model file (round trip, truncated, another version,
// altered, not a model).
#include "tread/terrain/TraversabilityForest.hpp"

#include <random>

#include <gtest/gtest.h>

#include "TestData.hpp"

namespace tread {
namespace {

/// Rows of the 10 columns: safe flat, risky with a small step, obstacle tall.
TraversabilityFeatures separable(int per_level, std::vector<TraversabilityLevel>& labels, unsigned seed = 3) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.0f, 0.005f);
  TraversabilityFeatures f;
  f.columns = 10;
  labels.clear();
  for (int i = 0; i < per_level; ++i)
    for (int l = 0; l < 3; ++l) {
      const float step = l == 0 ? 0.01f : l == 1 ? 0.12f : 0.8f;
      const float row[10] = {step + n(rng),
                             step + n(rng),
                             step + n(rng),
                             step + n(rng),
                             0.05f * static_cast<float>(l) + n(rng),
                             0.1f * static_cast<float>(l) + n(rng),
                             0.25f,
                             0.25f,
                             0.25f,
                             0.25f};
      f.rows.insert(f.rows.end(), row, row + 10);
      f.valid.push_back(1);
      labels.push_back(static_cast<TraversabilityLevel>(l));
    }
  return f;
}

TEST(TraversabilityForest, LearnsTheThreeLevels) {
  std::vector<TraversabilityLevel> labels;
  const auto f = separable(200, labels);
  auto forest = TraversabilityForest::train(f.rows, 0, labels);
  ASSERT_TRUE(forest) << forest.status().message();
  EXPECT_EQ(forest->trees(), 6);
  EXPECT_EQ(forest->columns(), 10);
  std::vector<TraversabilityLevel> out;
  std::vector<LevelVotes> votes;
  ASSERT_TRUE(forest->predict(f, out, &votes));
  int right = 0;
  for (size_t i = 0; i < out.size(); ++i) {
    right += out[i] == labels[i];
    EXPECT_EQ(votes[i][0] + votes[i][1] + votes[i][2], 6);
  }
  EXPECT_EQ(right, static_cast<int>(out.size()));
  // A point without features is unknown; features of another width are refused.
  TraversabilityFeatures g = f;
  g.valid[4] = 0;
  ASSERT_TRUE(forest->predict(g, out));
  EXPECT_EQ(out[4], TraversabilityLevel::Unknown);
  g.columns = 12;
  EXPECT_FALSE(forest->predict(g, out));
}

TEST(TraversabilityForest, TheMostVotedLevelWinsAndATieGoesToTheMoreSevere) {
  using L = TraversabilityLevel;
  EXPECT_EQ(mostVotedLevel({4, 1, 1}), L::Safe);
  EXPECT_EQ(mostVotedLevel({1, 4, 1}), L::Risky);
  EXPECT_EQ(mostVotedLevel({3, 3, 0}), L::Risky);
  EXPECT_EQ(mostVotedLevel({3, 0, 3}), L::Obstacle);
  EXPECT_EQ(mostVotedLevel({2, 2, 2}), L::Obstacle);
  EXPECT_EQ(mostVotedLevel({0, 3, 3}), L::Obstacle);
}

TEST(TraversabilityForest, RefusesUnusableTrainingSets) {
  std::vector<TraversabilityLevel> labels;
  const auto f = separable(50, labels);
  for (const auto& r : {TraversabilityForest::train({}, 0, {}),
                        TraversabilityForest::train(f.rows, 1, labels)})  // 11 columns expected
    EXPECT_EQ(r.status().code(), StatusCode::BadInput) << r.status().message();
  auto unknown = labels;
  unknown[7] = TraversabilityLevel::Unknown;
  EXPECT_FALSE(TraversabilityForest::train(f.rows, 0, unknown));
  auto one = labels;
  std::fill(one.begin(), one.end(), TraversabilityLevel::Safe);
  EXPECT_FALSE(TraversabilityForest::train(f.rows, 0, one));
  auto nan = f.rows;
  nan[3 * 10 + 5] = NAN;
  auto r = TraversabilityForest::train(nan, 0, labels);
  ASSERT_FALSE(r);
  EXPECT_NE(r.status().message().find("don"), std::string::npos) << r.status().message();
}

TEST(TraversabilityForest, TheModelFileRoundTripsAndIsValidatedOnLoad) {
  std::vector<TraversabilityLevel> labels;
  const auto f = separable(200, labels);
  auto forest = TraversabilityForest::train(f.rows, 0, labels);
  ASSERT_TRUE(forest);
  test::TempDir dir;
  const auto path = dir / "levels.trf";
  ASSERT_TRUE(forest->save(path.string()));
  auto back = TraversabilityForest::load(path.string());
  ASSERT_TRUE(back) << back.status().message();
  EXPECT_EQ(back->trees(), 6);
  EXPECT_EQ(back->semanticClasses(), 0);
  std::vector<LevelVotes> a, b;
  std::vector<TraversabilityLevel> out;
  ASSERT_TRUE(forest->predict(f, out, &a));
  ASSERT_TRUE(back->predict(f, out, &b));
  EXPECT_EQ(a, b);
  const std::string bytes = test::readBytes(path);
  const auto expectRefused = [&](const std::string& content, const std::string& why) {
    const auto bad = dir / "bad.trf";
    test::writeBytes(bad, content);
    auto r = TraversabilityForest::load(bad.string());
    ASSERT_FALSE(r) << why;
    EXPECT_EQ(r.status().code(), StatusCode::BadInput) << why;
    EXPECT_NE(r.status().message().find(bad.string()), std::string::npos) << r.status().message();
    EXPECT_NE(r.status().message().find(why), std::string::npos) << r.status().message();
  };
  expectRefused(bytes.substr(0, bytes.size() - 100), "truncated");
  expectRefused("", "not a safe / risky / obstacle forest model");
  std::string v2 = bytes;
  v2.replace(v2.find("format_version 1"), 16, "format_version 2");
  expectRefused(v2, "format version 2");
  std::string altered = bytes;
  altered[altered.size() - 50] ^= 1;
  expectRefused(altered, "hash mismatch");
  std::string renamed = bytes;
  renamed.replace(renamed.find("block_step"), 10, "block_stop");
  expectRefused(renamed, "features");
  std::string level = bytes;
  level.replace(level.find("risky"), 5, "rocky");
  expectRefused(level, "unknown class 'rocky'");
  // A terrain forest model is not a level model.
  std::string terrain = bytes;
  terrain.replace(0, 8, "TRDFRST1");
  expectRefused(terrain, "not a safe / risky / obstacle forest model");
}

}  // namespace
}  // namespace tread
