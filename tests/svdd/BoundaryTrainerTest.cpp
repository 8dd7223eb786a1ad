#include "tread/svdd/BoundaryTrainer.hpp"

#include <filesystem>
#include <fstream>
#include <regex>

#include <gtest/gtest.h>

#include "SyntheticSamples.hpp"
#include "TestData.hpp"
#include "tread/core/NumberText.hpp"
#include "tread/svdd/Boundary.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

const BoundaryKey kTrainedKey{"isr-m1", "test-sensor", "asphalt"};

SensorModel testSensor() {
  return SensorModel::planar("test-sensor", -1.0, 0.01, 201);
}

BoundaryTrainingConfig quickConfig() {
  BoundaryTrainingConfig c;
  c.subsample = 2000;
  c.min_samples = 300;
  c.selection.volume_points = 20000;
  c.selection.min_heldout = 1000;
  return c;
}

BoundaryExpectations expectationsOf(const SensorModel& s) {
  BoundaryExpectations e;
  e.beam_count = s.beamCount();
  e.angle_min = s.angleMin();
  e.angle_increment = s.angleIncrement();
  e.feature_config_hash = "0123456789abcdef";
  return e;
}

class TrainedBoundaryFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    sensor_ = testSensor();
    auto t = trainBoundary(test::syntheticSamples(sensor_, "isr-m1", 4000, 7), {"s.smp"}, kTrainedKey,
                           quickConfig());
    ASSERT_TRUE(t) << t.status().message();
    trained_ = std::move(*t);
    dir_ = tmp_ / "v";
    fs::create_directory(dir_);
    ASSERT_TRUE(writeTrainedBoundary(trained_, dir_.string()));
  }
  SensorModel sensor_ = testSensor();
  TrainedBoundary trained_;
  test::TempDir tmp_;
  fs::path dir_;
};

TEST_F(TrainedBoundaryFixture, BothModelsAreTrainedAndAcceptTheFloorTheyCameFrom) {
  EXPECT_TRUE(trained_.manifest.moving.present);
  EXPECT_TRUE(trained_.manifest.single_scan.present);
  EXPECT_EQ(trained_.manifest.moving.samples_used, 2000);
  EXPECT_EQ(trained_.manifest.samples_total, 4000);
  auto b = Boundary::load(dir_.string(), kTrainedKey, expectationsOf(sensor_));
  ASSERT_TRUE(b) << b.status().message();
  // The manifest says the folded deviations were mirrored in training, and says it after a round trip.
  EXPECT_TRUE(trained_.manifest.moving.mirror_deviations);
  EXPECT_TRUE(b->manifest().moving.mirror_deviations);
  // [residual, step] has no folded deviation, so nothing of it was mirrored and the manifest says so.
  EXPECT_FALSE(trained_.manifest.single_scan.mirror_deviations);
  // Fresh draws of the same floor: nearly all accepted; an obvious obstacle (10 cm residual and step) not.
  const SampleSet fresh = test::syntheticSamples(sensor_, "isr-m1", 2000, 99);
  int accepted = 0;
  for (const Sample& s : fresh.samples) accepted += b->score(BoundaryKind::Moving, s.features) >= 0.0;
  EXPECT_GT(accepted, 0.98 * 2000);
  const BeamFeatureRow obstacle = {40.0f, 400.0f, 0.1f, 0.1f, 0.1f};
  EXPECT_LT(b->score(BoundaryKind::Moving, obstacle), 0.0);
  EXPECT_LT(b->score(BoundaryKind::SingleScan, obstacle), 0.0);
}

TEST_F(TrainedBoundaryFixture, LoadingRefusesATruncatedOrCorruptModelNamingTheFile) {
  const fs::path model = dir_ / "moving.svm";
  const std::string bytes = test::readBytes(model);
  for (size_t cut : {size_t{0}, bytes.size() / 3, bytes.size() - 2}) {
    test::writeBytes(model, bytes.substr(0, cut));
    auto b = Boundary::load(dir_.string(), kTrainedKey, expectationsOf(sensor_));
    ASSERT_FALSE(b) << "cut at " << cut;
    EXPECT_EQ(b.status().code(), StatusCode::BadInput);
    EXPECT_NE(b.status().message().find(model.string()), std::string::npos) << b.status().message();
  }
  std::string flipped = bytes;
  flipped[flipped.size() / 2] = flipped[flipped.size() / 2] == '1' ? '2' : '1';
  test::writeBytes(model, flipped);
  auto b = Boundary::load(dir_.string(), kTrainedKey, expectationsOf(sensor_));
  ASSERT_FALSE(b);
  EXPECT_NE(b.status().message().find("corrupt"), std::string::npos);
}

TEST_F(TrainedBoundaryFixture, LoadingRefusesManifestValuesThatAreNotFiniteOrNotTheModelsNamingTheKey) {
  const fs::path manifest = dir_ / "boundary.yaml";
  const std::string original = test::readBytes(manifest);
  auto loadWith = [&](const std::regex& what, const std::string& by) {
    test::writeBytes(manifest,
                     std::regex_replace(original, what, by, std::regex_constants::format_first_only));
    return Boundary::load(dir_.string(), kTrainedKey, expectationsOf(sensor_));
  };
  const std::pair<std::regex, std::string> cases[] = {
      {std::regex("scale: [-0-9.e+]+"), "scale: .nan"},
      {std::regex("lower: \\[[-0-9.e+]+"), "lower: [.nan"},
      {std::regex("transform: sqrt"), "transform: cube"},
  };
  for (const auto& [what, by] : cases) {
    auto b = loadWith(what, by);
    ASSERT_FALSE(b) << by;
    EXPECT_EQ(b.status().code(), StatusCode::BadInput);
    const std::string key = by.substr(0, by.find(':'));
    EXPECT_NE(b.status().message().find(key), std::string::npos) << b.status().message();
    EXPECT_EQ(b.status().message().find(manifest.string()), b.status().message().rfind(manifest.string()))
        << "the file is named once: " << b.status().message();
  }
  // A model file whose kernel is not the manifest's (its size and checksum made to match) is refused.
  auto other = loadWith(std::regex("gamma: [-0-9.e+]+"), "gamma: 7");
  ASSERT_FALSE(other);
  EXPECT_NE(other.status().message().find("not the manifest's"), std::string::npos)
      << other.status().message();
  // So is a support-vector count that is not the model file's (the model's own entry, not a CV cell).
  auto count = loadWith(std::regex("\n    support_vectors: [0-9]+"), "\n    support_vectors: 9999");
  ASSERT_FALSE(count);
  EXPECT_NE(count.status().message().find("support vectors, the manifest says 9999"), std::string::npos)
      << count.status().message();
}

TEST_F(TrainedBoundaryFixture, LoadingValidatesKeysFormatBeamTableAndFeatureConfig) {
  BoundaryExpectations e = expectationsOf(sensor_);
  EXPECT_EQ(Boundary::load(dir_.string(), {"isr-m1", "test-sensor", "granite"}, e).status().code(),
            StatusCode::BadInput);
  BoundaryExpectations other_table = e;
  other_table.beam_count = 541;
  EXPECT_EQ(Boundary::load(dir_.string(), kTrainedKey, other_table).status().code(), StatusCode::BadInput);
  // An increment that differs in its 7th digit alone: the message shows both, different.
  BoundaryExpectations other_step = e;
  other_step.angle_increment = e.angle_increment * (1.0 + 3e-7);
  const Status step = Boundary::load(dir_.string(), kTrainedKey, other_step).status();
  ASSERT_EQ(step.code(), StatusCode::BadInput);
  EXPECT_NE(step.message().find("by " + messageText(e.angle_increment) + " rad, the sensor has"),
            std::string::npos)
      << step.message();
  EXPECT_NE(step.message().find("by " + messageText(other_step.angle_increment) + " rad"), std::string::npos)
      << step.message();
  EXPECT_NE(messageText(e.angle_increment), messageText(other_step.angle_increment));
  BoundaryExpectations other_config = e;
  other_config.feature_config_hash = "ffffffffffffffff";
  auto b = Boundary::load(dir_.string(), kTrainedKey, other_config);
  ASSERT_FALSE(b);
  EXPECT_NE(b.status().message().find("feature configuration"), std::string::npos);
  // Another calibration only warns.
  std::string warning;
  BoundaryExpectations other_calib = e;
  other_calib.calibration_hash = "abc";
  other_calib.warn = [&](const std::string& w) { warning = w; };
  EXPECT_TRUE(Boundary::load(dir_.string(), kTrainedKey, other_calib));
  EXPECT_NE(warning.find("calibration"), std::string::npos);
  // A manifest from a newer tread.
  const fs::path manifest = dir_ / "boundary.yaml";
  std::string text = test::readBytes(manifest);
  text.replace(text.find("format_version: 1"), 17, "format_version: 2");
  test::writeBytes(manifest, text);
  auto newer = Boundary::load(dir_.string(), kTrainedKey, e);
  ASSERT_FALSE(newer);
  EXPECT_NE(newer.status().message().find("newer"), std::string::npos);
}

TEST(BoundaryTrainer, AModelWithTooFewSamplesIsAbsentAndRecorded) {
  const SensorModel sensor = testSensor();
  // 3000 samples, but only about 5 % with d: the moving model cannot be trained, the single-scan one can.
  auto t = trainBoundary(test::syntheticSamples(sensor, "isr-m1", 3000, 3, 0.05), {"s"}, kTrainedKey,
                         quickConfig());
  ASSERT_TRUE(t) << t.status().message();
  EXPECT_FALSE(t->manifest.moving.present);
  EXPECT_NE(t->manifest.moving.absent_reason.find("minimum is 300"), std::string::npos);
  EXPECT_TRUE(t->manifest.single_scan.present);
}

TEST(BoundaryTrainer, RefusesTooFewIdenticalOrNaNSamplesAndUnknownTerrainsOrFeatures) {
  const SensorModel sensor = testSensor();
  auto few =
      trainBoundary(test::syntheticSamples(sensor, "isr-m1", 100, 3), {"s"}, kTrainedKey, quickConfig());
  ASSERT_FALSE(few);
  EXPECT_NE(few.status().message().find("100 samples"), std::string::npos) << few.status().message();
  EXPECT_NE(few.status().message().find("minimum is 300"), std::string::npos);

  SampleSet same = test::syntheticSamples(sensor, "isr-m1", 1000, 3);
  for (Sample& s : same.samples) s.features = same.samples[0].features;
  auto identical = trainBoundary(same, {"s"}, kTrainedKey, quickConfig());
  ASSERT_FALSE(identical);
  EXPECT_EQ(identical.status().code(), StatusCode::BadInput);

  SampleSet nan = test::syntheticSamples(sensor, "isr-m1", 1000, 3);
  nan.samples[500].features[4] = NAN;
  auto with_nan = trainBoundary(nan, {"s"}, kTrainedKey, quickConfig());
  ASSERT_FALSE(with_nan);
  EXPECT_NE(with_nan.status().message().find("NaN"), std::string::npos) << with_nan.status().message();

  auto terrain = trainBoundary(test::syntheticSamples(sensor, "isr-m1", 1000, 3), {"s"},
                               {"isr-m1", "test-sensor", "grass"}, quickConfig());
  ASSERT_FALSE(terrain);
  EXPECT_NE(terrain.status().message().find("asphalt"), std::string::npos);

  BoundaryTrainingConfig bad = quickConfig();
  bad.moving_features = {"d", "colour"};
  auto feature = trainBoundary(test::syntheticSamples(sensor, "isr-m1", 1000, 3), {"s"}, kTrainedKey, bad);
  ASSERT_FALSE(feature);
  EXPECT_NE(feature.status().message().find("colour"), std::string::npos);

  // A subsample below min_samples would train from fewer samples than the minimum, however many there are.
  BoundaryTrainingConfig small = quickConfig();
  small.subsample = small.min_samples - 1;
  auto undercut = trainBoundary(test::syntheticSamples(sensor, "isr-m1", 1000, 3), {"s"}, kTrainedKey, small);
  ASSERT_FALSE(undercut);
  EXPECT_EQ(undercut.status().code(), StatusCode::BadInput);
  EXPECT_EQ(undercut.status().message(), "subsample 299: below min_samples (300)");
  small.subsample = small.min_samples;
  EXPECT_TRUE(checkSubsampleReachesMinimum(small));
}

TEST(BoundaryTrainer, TheShippedTrainingConfigHoldsTheDefaults) {
  auto c = loadBoundaryTrainingConfig((test::sourceDir() / "svdd/config/training.yaml").string());
  ASSERT_TRUE(c) << c.status().message();
  const BoundaryTrainingConfig d;
  EXPECT_EQ(c->moving_features, d.moving_features);
  EXPECT_EQ(c->single_scan_features, d.single_scan_features);
  EXPECT_EQ(c->subsample, d.subsample);
  EXPECT_EQ(c->min_samples, d.min_samples);
  EXPECT_EQ(c->selection.gammas, d.selection.gammas);
  EXPECT_EQ(c->selection.nus, d.selection.nus);
  EXPECT_EQ(c->selection.min_acceptance, d.selection.min_acceptance);
  EXPECT_EQ(c->selection.volume_points, d.selection.volume_points);
  EXPECT_EQ(c->mirror_deviations, d.mirror_deviations);
  EXPECT_TRUE(d.mirror_deviations);
}

TEST(BoundaryTrainer, MirroringTheDeviationsCanBeSwitchedOffAndTheManifestSaysSo) {
  test::TempDir tmp;
  const fs::path yaml = tmp / "training.yaml";
  std::ofstream(yaml) << "selection:\n  mirror_deviations: false\n";
  auto c = loadBoundaryTrainingConfig(yaml.string(), quickConfig());
  ASSERT_TRUE(c) << c.status().message();
  EXPECT_FALSE(c->mirror_deviations);
  auto t = trainBoundary(test::syntheticSamples(testSensor(), "isr-m1", 4000, 7), {"s.smp"}, kTrainedKey, *c);
  ASSERT_TRUE(t) << t.status().message();
  EXPECT_FALSE(t->manifest.moving.mirror_deviations);
  EXPECT_FALSE(t->manifest.single_scan.mirror_deviations);
}

TEST(BoundaryTrainer, AGridValueListedTwiceIsBadInputNamingTheFileAndKey) {
  test::TempDir tmp;
  const fs::path yaml = tmp / "training.yaml";
  for (const char* text : {"selection: {gammas: [0.1, 0.5, 0.1]}\n", "selection: {nus: [0.002, 0.002]}\n"}) {
    std::ofstream(yaml) << text;
    auto c = loadBoundaryTrainingConfig(yaml.string());
    ASSERT_FALSE(c) << text;
    EXPECT_EQ(c.status().code(), StatusCode::BadInput);
    EXPECT_NE(c.status().message().find(yaml.string() + ": selection."), std::string::npos)
        << c.status().message();
    EXPECT_NE(c.status().message().find(" twice"), std::string::npos) << c.status().message();
  }
}

}  // namespace
}  // namespace tread
