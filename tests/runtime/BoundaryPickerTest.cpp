// Picking a boundary without a map: boundaries of two floor materials trained at run time from one simulated
// drive each, then separate short drives over each material; the picker and `tread boundaries pick` must name
// the material the drive is on.
#include "tread/runtime/BoundaryPicker.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "TestData.hpp"
#include "tread/svdd/BoundaryStore.hpp"
#include "tread/svdd/BoundaryTightness.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

using test::q;

// Two floors the URG-04LX (10 mm noise) tells apart: smooth PVC, and gravel whose 2 cm grain and roughness
// put several centimetres into the step and residual features.
constexpr const char* kMaterials = R"(materials:
  - {name: pvc, bias_offset: 0.004, bias_incidence: 0.006, intensity: 0.6, roughness: 0.0003}
  - {name: gravel, bias_offset: 0.0, bias_incidence: 0.004, intensity: 0.3, roughness: 0.006, vegetation_height: 0.02, vegetation_cell: 0.03}
)";

/// A flat floor of one material, the robot driving straight ahead for `length` metres at 0.4 m/s.
fs::path floorScene(const fs::path& dir, const std::string& material, double length) {
  const fs::path p = dir / (material + "-" + std::to_string(static_cast<int>(length * 10)) + ".yaml");
  std::ofstream out(p);
  out << "name: pick_" << material
      << "\nrobot: " << (test::sourceDir() / "data/robots/tetra_ds.yaml").string() << "\n"
      << kMaterials << "floor: {material: " << material << "}\n"
      << "path:\n  waypoints:\n    - {x: 0.0, y: 0.0, wait: 0.5}\n    - {x: " << length
      << ", y: 0.0, speed: 0.4}\n"
      << "vibration: {pitch_sigma: 0.002, roll_sigma: 0.0015, frequency: 9.0, imu_noise: 0.0005}\n"
      << "odometry: {scale_error: 0.01, yaw_drift: 0.004, noise: 0.002}\n"
      << "sensor:\n  preset: urg04lx\n  noise_sigma: 0.010\n  serial: 4101\n"
      << "  mount: {x: 0.2, y: 0.0, z: 0.602, roll: 0.0052360, pitch: 1.2287118, yaw: 0.0}\n";
  return p;
}

/// The store (pvc and gravel, each trained on its own drive) and short drives over each floor, made once.
class BoundaryPickerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir;
    robot_ = q(test::sourceDir() / "data/robots/tetra_ds.yaml");
    const test::TempDir& d = *dir_;
    int seed = 30;
    for (const std::string material : {"pvc", "gravel"}) {
      // Training drive: 4 m; pick drive: 1.6 m on another seed (training and test never share a seed).
      for (const auto& [kind, length] : {std::pair{"train", 4.0}, {"pick", 1.6}}) {
        const fs::path bag = d / (material + "-" + kind);
        auto sim = test::runTread("simulate --scene " + q(floorScene(d.path(), material, length)) +
                                  " --seed " + std::to_string(seed++) + " --out " + q(bag));
        ASSERT_EQ(sim.exit_code, 0) << sim.err;
        // The footprint samples of the drive: what the picker scores (the pick bags' too).
        auto collect = test::runTread("collect --bag " + q(bag) + " --robot " + robot_ + " --terrain " +
                                      material + " --out " + q(d / (material + "-" + kind + ".smp")));
        ASSERT_EQ(collect.exit_code, 0) << collect.err;
      }
      auto train =
          test::runTread("train --samples " + q(d / (material + "-train.smp")) + " --robot " + robot_ +
                         " --terrain " + material + " --store " + q(d / "store") + " --subsample 2000");
      ASSERT_EQ(train.exit_code, 0) << train.err;
    }
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }

  /// The stored boundaries, loaded without run expectations.
  static std::vector<Boundary> boundaries() {
    auto store = BoundaryStore::open((*dir_ / "store").string(), false);
    EXPECT_TRUE(store) << store.status().message();
    std::vector<Boundary> out;
    for (const BoundaryKey& key : store->list()) {
      auto b = Boundary::load(*store->currentDir(key), key, {});
      EXPECT_TRUE(b) << b.status().message();
      out.push_back(std::move(*b));
    }
    return out;
  }
  static std::vector<Sample> pickSamples(const std::string& material) {
    auto set = readSamplesFile((*dir_ / (material + "-pick.smp")).string());
    EXPECT_TRUE(set) << set.status().message();
    return set->samples;
  }

  static test::TempDir* dir_;
  static std::string robot_;
};

test::TempDir* BoundaryPickerTest::dir_ = nullptr;
std::string BoundaryPickerTest::robot_;

TEST_F(BoundaryPickerTest, PicksTheMaterialTheShortDriveIsOn) {
  const auto stored = boundaries();
  ASSERT_EQ(stored.size(), 2u);
  for (const std::string material : {"pvc", "gravel"}) {
    BoundaryPicker picker(stored);
    const auto samples = pickSamples(material);
    picker.addSamples(samples);
    const BoundaryPick pick = picker.result();
    ASSERT_EQ(pick.footprint_beams, static_cast<int64_t>(samples.size()));
    EXPECT_FALSE(pick.too_short) << pick.footprint_beams;
    ASSERT_TRUE(pick.pick) << material;
    EXPECT_EQ(pick.fits[*pick.pick].terrain, material);
    for (const TerrainFit& f : pick.fits) {
      // Every footprint beam is decided (single_scan decides every beam with features), by one model.
      EXPECT_EQ(f.total.beams, pick.footprint_beams) << f.terrain;
      EXPECT_EQ(f.moving.beams + f.single_scan.beams, f.total.beams);
      EXPECT_EQ(f.moving.accepted + f.single_scan.accepted, f.total.accepted);
      EXPECT_GT(f.moving.beams, 0) << f.terrain;
      EXPECT_GT(f.single_scan.beams, 0) << "the window is cold at the start: beams without d";
      const double p = f.total.acceptance();
      EXPECT_NEAR(f.total.standardError(), std::sqrt(p * (1 - p) / f.total.beams), 1e-12);
      std::cout << material << " drive, " << f.terrain << " boundary: " << f.total.accepted << " / "
                << f.total.beams << " = " << p << " +- " << f.total.standardError() << " (moving "
                << f.moving.acceptance() << ", single_scan " << f.single_scan.acceptance() << ", volume "
                << f.volume << ")\n";
    }
  }
}

TEST_F(BoundaryPickerTest, WithinNoiseTheTighterBoundaryWinsAndNoNoiseTheHigherAcceptance) {
  const auto stored = boundaries();
  std::vector<BoundaryManifest> manifests;
  for (const Boundary& b : stored) manifests.push_back(b.manifest());
  const auto tightest = tightestBoundary(manifests);
  ASSERT_TRUE(tightest);
  const auto samples = pickSamples("gravel");
  // Any difference is noise: every boundary ties and the tightest is picked.
  BoundaryPicker all_tie(stored, {1000, 1e9});
  all_tie.addSamples(samples);
  const BoundaryPick tie = all_tie.result();
  EXPECT_EQ(tie.within_noise.size(), 2u);
  EXPECT_EQ(tie.volume_kind, "moving");
  ASSERT_TRUE(tie.pick);
  EXPECT_EQ(*tie.pick, *tightest);
  EXPECT_EQ(tie.fits[*tightest].volume, acceptedVolume(manifests[*tightest].moving));
  // No noise at all: the highest acceptance alone.
  BoundaryPicker exact(stored, {1000, 0.0});
  exact.addSamples(samples);
  const BoundaryPick e = exact.result();
  ASSERT_TRUE(e.pick);
  for (const TerrainFit& f : e.fits) EXPECT_LE(f.total.acceptance(), e.fits[*e.pick].total.acceptance());
}

TEST_F(BoundaryPickerTest, TooFewFootprintBeamsDecideNothing) {
  const auto samples = pickSamples("pvc");
  ASSERT_GT(samples.size(), 400u);
  BoundaryPicker picker(boundaries(), {static_cast<int64_t>(samples.size()) + 1, 2.0});
  picker.addSamples(samples);
  const BoundaryPick pick = picker.result();
  EXPECT_TRUE(pick.too_short);
  EXPECT_FALSE(pick.pick);
  EXPECT_EQ(pick.fits.front().total.beams, static_cast<int64_t>(samples.size())) << "still measured";
  EXPECT_THROW(BoundaryPicker({}, {}), std::invalid_argument);
  EXPECT_THROW(BoundaryPicker(boundaries(), {0, 2.0}), std::invalid_argument);
  EXPECT_THROW(BoundaryPicker(boundaries(), {1000, NAN}), std::invalid_argument);
}

TEST_F(BoundaryPickerTest, CommandPrintsTheTableAndThePick) {
  const test::TempDir& d = *dir_;
  for (const std::string material : {"pvc", "gravel"}) {
    auto r = test::runTread("boundaries pick --bag " + q(d / (material + "-pick")) + " --robot " + robot_ +
                            " --store " + q(d / "store"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("terrain"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("single_scan"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("\npick: " + material + " "), std::string::npos) << r.out;
    std::cout << r.out;
    // The command collects exactly what `tread collect` collects from the same bag.
    auto j = test::runTread("boundaries pick --bag " + q(d / (material + "-pick")) + " --robot " + robot_ +
                            " --store " + q(d / "store") + " --json");
    ASSERT_EQ(j.exit_code, 0) << j.err;
    EXPECT_NE(j.out.find("\"footprint_beams\":" + std::to_string(pickSamples(material).size()) + ","),
              std::string::npos)
        << j.out;
    EXPECT_NE(j.out.find("\"pick\":\"" + material + "\""), std::string::npos) << j.out;
  }
  // A drive of 0.3 m is too short: reported with its beam count, and nothing is picked.
  auto sim = test::runTread("simulate --scene " + q(floorScene(d.path(), "pvc", 0.3)) + " --seed 40 --out " +
                            q(d / "pvc-short"));
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  auto shortdrive = test::runTread("boundaries pick --bag " + q(d / "pvc-short") + " --robot " + robot_ +
                                   " --store " + q(d / "store"));
  ASSERT_EQ(shortdrive.exit_code, 0) << shortdrive.err;
  EXPECT_NE(shortdrive.out.find("too short to decide"), std::string::npos) << shortdrive.out;
  EXPECT_NE(shortdrive.out.find("fewer than 1000"), std::string::npos) << shortdrive.out;
  EXPECT_EQ(shortdrive.out.find("\npick: pvc"), std::string::npos) << shortdrive.out;
}

TEST_F(BoundaryPickerTest, BadInputExits2WithOneLine) {
  const test::TempDir& d = *dir_;
  // A robot the store holds no boundary for.
  const fs::path other = d / "other.yaml";
  {
    std::ifstream in(test::sourceDir() / "data/robots/tetra_ds.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    text.replace(text.find("name: tetra-ds"), 14, "name: other-robot");
    text.replace(text.find("../sensors/"), 11, (test::sourceDir() / "data/sensors").string() + "/");
    std::ofstream(other) << text;
  }
  auto r = test::runTread("boundaries pick --bag " + q(d / "pvc-pick") + " --robot " + q(other) +
                          " --store " + q(d / "store"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no boundary for robot 'other-robot'"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  // A store that is not there, a bag that is not there.
  EXPECT_EQ(test::runTread("boundaries pick --bag " + q(d / "pvc-pick") + " --robot " + robot_ + " --store " +
                           q(d / "nostore"))
                .exit_code,
            2);
  EXPECT_EQ(test::runTread("boundaries pick --bag " + q(d / "nobag") + " --robot " + robot_ + " --store " +
                           q(d / "store"))
                .exit_code,
            2);
  // A robot that never moves drove over nothing.
  auto still = test::runTread("simulate --scene " + q(floorScene(d.path(), "pvc", 0.0)) + " --seed 9 --out " +
                              q(d / "still"));
  ASSERT_EQ(still.exit_code, 0) << still.err;
  auto s = test::runTread("boundaries pick --bag " + q(d / "still") + " --robot " + robot_ + " --store " +
                          q(d / "store"));
  EXPECT_EQ(s.exit_code, 2);
  EXPECT_NE(s.err.find("never moves"), std::string::npos) << s.err;
}

}  // namespace
}  // namespace tread
