// TerrainForest: the paper's forest parameters on cv::ml::RTrees, votes, and the model file (round trip,
// truncated, another version, altered, not a model).
#include "tread/terrain/TerrainForest.hpp"

#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "TestData.hpp"

namespace tread {
namespace {

/// Three well separated classes (street dark and smooth, grass bright and rough, other steep).
std::vector<ForestSample> separableSamples(int per_class, unsigned seed = 5) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.0f, 0.01f);
  std::vector<ForestSample> s;
  for (int i = 0; i < per_class; ++i) {
    s.push_back({{0.3f + n(rng), 0.2f + n(rng), 0.05f + n(rng), 1e-4f + n(rng) * 1e-3f, 0.05f + n(rng)},
                 TerrainClass::Street});
    s.push_back({{0.6f + n(rng), 0.4f + n(rng), 0.15f + n(rng), 4e-3f + n(rng) * 1e-3f, 0.3f + n(rng)},
                 TerrainClass::Grass});
    s.push_back({{0.5f + n(rng), 0.3f + n(rng), 0.10f + n(rng), 1e-2f + n(rng) * 1e-3f, 1.4f + n(rng)},
                 TerrainClass::Other});
  }
  return s;
}

TEST(TerrainForest, TrainsThePapersForestAndVotesPerTree) {
  const auto samples = separableSamples(300);
  auto forest = TerrainForest::train(samples);
  ASSERT_TRUE(forest) << forest.status().message();
  EXPECT_EQ(forest->trees(), 6);
  // "No depth limit": OpenCV's default of 5 would stop these trees; they grow as deep as the data asks.
  EXPECT_GE(forest->depth(), 2);
  EXPECT_LT(forest->depth(), ForestParams{}.first_depth_limit);
  EXPECT_EQ(forest->classCount(), 3);
  EXPECT_FALSE(forest->classesInUse()[static_cast<size_t>(TerrainClass::Dirt)]);
  int right = 0;
  for (const auto& s : samples) {
    const ForestVotes v = forest->votes(s.f);
    EXPECT_EQ(v[0] + v[1] + v[2] + v[3], 6);
    EXPECT_EQ(v[static_cast<size_t>(TerrainClass::Dirt)], 0);
    right += std::max_element(v.begin(), v.end()) - v.begin() == static_cast<int>(s.label);
  }
  EXPECT_GT(right, static_cast<int>(samples.size()) * 99 / 100);
  // Deterministic, whatever ran before: the same samples give the same forest (the same model file).
  test::TempDir dir;
  ASSERT_TRUE(forest->save((dir / "a.trf").string()));
  ASSERT_TRUE(
      TerrainForest::train(separableSamples(50, 9)));  // moves OpenCV's generator on, were it not seeded
  auto again = TerrainForest::train(samples);
  ASSERT_TRUE(again);
  ASSERT_TRUE(again->save((dir / "b.trf").string()));
  EXPECT_EQ(test::readBytes(dir / "a.trf"), test::readBytes(dir / "b.trf"));
}

/// The votes of a forest for every sample.
std::vector<ForestVotes> allVotes(const TerrainForest& forest, const std::vector<ForestSample>& samples) {
  std::vector<TerrainFeatureVector> f;
  for (const auto& s : samples) f.push_back(s.f);
  std::vector<ForestVotes> v;
  forest.votes(f, v);
  return v;
}

TEST(TerrainForest, AFirstDepthLimitGrowsTheSameForestAsNoLimit) {
  // A denser, overlapping set than separableSamples(): deeper trees.
  std::vector<ForestSample> samples = separableSamples(400, 11);
  std::mt19937 rng(3);
  std::normal_distribution<float> wide(0.0f, 0.15f);
  for (auto& s : samples) s.f[0] += wide(rng);
  const std::vector<ForestSample> probe = separableSamples(100, 12);
  // Two trees and a real limit of 20 rather than OpenCV's cap of 25 (2^25 nodes reserved per tree cost
  // seconds under AddressSanitizer): the claim is the same for any real limit.
  ForestParams two;
  two.trees = 2;
  two.max_depth = 20;
  // One attempt at the real limit.
  ForestParams at_limit = two;
  at_limit.first_depth_limit = two.max_depth;
  auto reference = TerrainForest::train(samples, at_limit);
  ASSERT_TRUE(reference) << reference.status().message();
  ASSERT_GE(reference->depth(), 3);
  ASSERT_LT(reference->depth(), ForestParams{}.first_depth_limit);
  // The default first limit is not reached: the same trees.
  auto staged = TerrainForest::train(samples, two);
  ASSERT_TRUE(staged);
  EXPECT_EQ(staged->depth(), reference->depth());
  EXPECT_EQ(allVotes(*staged, samples), allVotes(*reference, samples));
  EXPECT_EQ(allVotes(*staged, probe), allVotes(*reference, probe));
  // A first limit the trees reach is retrained at the real limit: the same trees again.
  ForestParams shallow_first = two;
  shallow_first.first_depth_limit = 2;
  auto retrained = TerrainForest::train(samples, shallow_first);
  ASSERT_TRUE(retrained);
  EXPECT_EQ(retrained->depth(), reference->depth());
  EXPECT_EQ(allVotes(*retrained, probe), allVotes(*reference, probe));
  // A real limit binds.
  ForestParams limited = two;
  limited.max_depth = 2;
  auto stopped = TerrainForest::train(samples, limited);
  ASSERT_TRUE(stopped);
  EXPECT_EQ(stopped->depth(), 2);
  ForestParams bad;
  bad.first_depth_limit = 0;
  EXPECT_FALSE(TerrainForest::train(samples, bad));
}

TEST(TerrainForest, RefusesUnusableTrainingSets) {
  EXPECT_FALSE(TerrainForest::train({}));
  std::vector<ForestSample> one(10, ForestSample{{0.1f, 0.1f, 0.1f, 0.1f, 0.1f}, TerrainClass::Street});
  EXPECT_FALSE(TerrainForest::train(one));
  auto s = separableSamples(10);
  s[3].f[2] = NAN;
  auto r = TerrainForest::train(s);
  ASSERT_FALSE(r);
  EXPECT_NE(r.status().message().find("std_remission"), std::string::npos) << r.status().message();
  EXPECT_FALSE(TerrainForest::train(separableSamples(10), ForestParams{.trees = 0}));
  EXPECT_FALSE(TerrainForest::train(separableSamples(10), ForestParams{.active_vars = 6}));
}

TEST(TerrainForest, TheModelFileRoundTripsAndIsValidatedOnLoad) {
  const auto samples = separableSamples(200);
  auto forest = TerrainForest::train(samples);
  ASSERT_TRUE(forest);
  test::TempDir dir;
  const auto path = dir / "forest.trf";
  ASSERT_TRUE(forest->save(path.string()));
  auto back = TerrainForest::load(path.string());
  ASSERT_TRUE(back) << back.status().message();
  EXPECT_EQ(back->trees(), 6);
  EXPECT_EQ(back->classesInUse(), forest->classesInUse());
  for (size_t i = 0; i < samples.size(); i += 7)
    EXPECT_EQ(back->votes(samples[i].f), forest->votes(samples[i].f));
  EXPECT_TRUE(test::strayEntries(dir.path(), {"forest.trf"}).empty());

  const std::string bytes = test::readBytes(path);
  const auto expectRefused = [&](const std::string& content, const std::string& why) {
    const auto bad = dir / "bad.trf";
    test::writeBytes(bad, content);
    auto r = TerrainForest::load(bad.string());
    ASSERT_FALSE(r) << why;
    EXPECT_EQ(r.status().code(), StatusCode::BadInput) << why;
    EXPECT_NE(r.status().message().find(bad.string()), std::string::npos) << r.status().message();
    EXPECT_NE(r.status().message().find(why), std::string::npos) << r.status().message();
  };
  expectRefused(bytes.substr(0, bytes.size() - 100), "truncated");
  expectRefused(bytes.substr(0, bytes.size() / 2), "truncated");
  expectRefused(bytes.substr(0, 20), "not a terrain forest model");
  expectRefused("", "not a terrain forest model");
  std::string v2 = bytes;
  v2.replace(v2.find("format_version 1"), 16, "format_version 2");
  expectRefused(v2, "format version 2");
  std::string altered = bytes;
  altered[altered.size() - 50] ^= 1;
  expectRefused(altered, "hash mismatch");
  std::string other_features = bytes;
  other_features.replace(other_features.find("slope"), 5, "slant");
  expectRefused(other_features, "features");
  auto absent = TerrainForest::load((dir / "absent.trf").string());
  ASSERT_FALSE(absent);
  EXPECT_EQ(absent.status().code(), StatusCode::NotFound);
}

}  // namespace
}  // namespace tread
