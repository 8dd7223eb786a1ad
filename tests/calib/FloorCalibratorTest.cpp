#include "tread/calib/FloorCalibrator.hpp"

#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <numbers>
#include <sstream>

#include <gtest/gtest.h>

#include "Angles.hpp"
#include "FlatFloorWorld.hpp"
#include "tread/core/ScanProjector.hpp"

namespace tread {
namespace {

using test::FlatFloorWorld;
using test::HitKind;
using test::TestBox;

using test::kDeg;
constexpr double kHeight = 0.40;
constexpr double kPitch = 0.45;
constexpr double kRoll = 0.012;
#ifdef TREAD_SANITIZE_BUILD
constexpr double kSeconds = 6.0;  // sanitizers are slow; every tolerance below uses the actual N
#else
constexpr double kSeconds = 30.0;
#endif

SensorModel withMount(const std::string& preset, double z, double pitch, double roll) {
  SensorModel s = SensorModel::fromPreset(*findSensorPreset(preset), "front");
  MountPose m;
  m.x = 0.2;
  m.z = z;
  m.pitch = pitch;
  m.roll = roll;
  s.setMount(m);
  return s;
}

int scanCount(const SensorModel& s) {
  return static_cast<int>(std::lround(kSeconds * s.rateHz()));
}

double rms(const std::vector<double>& v) {
  double ss = 0.0;
  for (double x : v) ss += x * x;
  return v.empty() ? 0.0 : std::sqrt(ss / static_cast<double>(v.size()));
}

// The gauge-equivalent truth: the least-squares mount over the calibrated floor beams for the noise-free
// biased floor ranges, i.e. the true mount plus the projection of the true bias onto the mount's range
// sensitivities, and the true bias with that projection removed (relative to the gauge mount).
struct Gauge {
  MountPose mount;
  std::vector<double> bias;      ///< per floor beam, relative to the gauge mount
  double projection_norm = 0.0;  ///< RMS over floor beams of the bias part the mount explains [m]
};

Gauge gaugeTruth(const SensorModel& truth, const std::vector<double>& bias, const std::vector<uint8_t>& floor,
                 const MountPose& start) {
  const MountFitter f(truth);
  const int n = truth.beamCount();
  std::vector<double> r(static_cast<size_t>(n), std::numeric_limits<double>::quiet_NaN());
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<size_t>(i);
    if (floor[ii]) r[ii] = -truth.mount().z / f.directionZ(i, truth.mount()) + bias[ii];
  }
  auto fit = f.fit(r, floor, start, {});
  EXPECT_TRUE(fit);
  Gauge g;
  g.mount = fit->mount;
  g.bias.assign(static_cast<size_t>(n), 0.0);
  std::vector<double> proj;
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<size_t>(i);
    if (!floor[ii]) continue;
    g.bias[ii] = r[ii] + g.mount.z / f.directionZ(i, g.mount);
    proj.push_back(bias[ii] - g.bias[ii]);
  }
  g.projection_norm = rms(proj);
  return g;
}

// Heights of every hit of a scan with a calibration applied (ScanProjector: corrected range = L -
// range_bias).
void calibratedHeights(const SensorModel& sensor, const SensorCalibration& c, const BinnedScan& s,
                       BeamPoints& out) {
  ScanProjector p(sensor);
  p.setMount(c.mount);
  p.setRangeBias(c.range_bias);
  p.project(s, std::nullopt, out);
}

class FloorCalibratorPreset : public ::testing::TestWithParam<std::string> {};

TEST_P(FloorCalibratorPreset, MeetsTheAccuracyFigures) {
  const SensorModel truth = withMount(GetParam(), kHeight, kPitch, kRoll);
  const int n = truth.beamCount();
  const double sigma = truth.rangeNoiseSigma();
  const auto bias = FlatFloorWorld::biasTable(n, 0.03, 11);
  FlatFloorWorld world(truth, bias, sigma, 1);
  const int scans_n = scanCount(truth);
  const auto scans = world.staticScans(scans_n);

  SensorModel nominal = withMount(GetParam(), kHeight, kPitch + 1.0 * kDeg, 0.0);
  auto rep = FloorCalibrator(nominal).calibrate(scans);
  ASSERT_TRUE(rep) << rep.status().message();
  const SensorCalibration& c = rep->calibration;
  EXPECT_EQ(c.scans_used, scans_n);
  EXPECT_TRUE(rep->rejected.empty()) << rep->rejected.size() << " beams rejected on a clean floor";
  EXPECT_EQ(std::count(c.held.begin(), c.held.end(), "z"), 1);
  EXPECT_NEAR(c.noise_sigma, sigma, 0.1 * sigma);  // the estimate from the data

  // Tilt and roll against the gauge-equivalent truth.
  const Gauge g = gaugeTruth(truth, bias, rep->floor, nominal.mount());
  const double N = scans_n;
  std::cout << "[ calib    ] " << GetParam() << ": N " << scans_n << ", floor beams "
            << std::count(rep->floor.begin(), rep->floor.end(), 1) << ", gauge projection norm "
            << g.projection_norm * 1e3 << " mm, pitch err " << (c.mount.pitch - g.mount.pitch) / kDeg
            << " deg +- " << c.pitch_sigma / kDeg << ", roll err " << (c.mount.roll - g.mount.roll) / kDeg
            << " deg\n";
  EXPECT_LE(std::abs(c.mount.pitch - g.mount.pitch), 0.1 * kDeg);
  EXPECT_LE(std::abs(c.mount.roll - g.mount.roll), 0.1 * kDeg);
  // The reported sigma is the noise-only uncertainty: the errors are within a few of it.
  EXPECT_LE(std::abs(c.mount.pitch - g.mount.pitch), 5.0 * c.pitch_sigma + 1e-6);

  // Per-beam bias with the gauge part removed from both.
  std::vector<double> err;
  double sh2 = 0.0;
  const MountFitter f(truth);
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<size_t>(i);
    if (!rep->floor[ii]) continue;
    err.push_back(c.range_bias[ii] - g.bias[ii]);
    const double dz = f.directionZ(i, truth.mount());
    sh2 += sigma * sigma * dz * dz;
  }
  const double sigma_h = std::sqrt(sh2 / static_cast<double>(err.size()));
  const double bias_tol = 1.5 * sigma / std::sqrt(N) + 0.5e-3;
  std::cout << "[ calib    ] " << GetParam() << ": bias RMS err " << rms(err) * 1e3 << " mm (limit "
            << bias_tol * 1e3 << "), residual " << c.residual_rms_before * 1e3 << " -> "
            << c.residual_rms_after * 1e3 << " mm\n";
  EXPECT_LE(rms(err), bias_tol);
  EXPECT_LT(c.residual_rms_after, 1.2 * sigma_h);
  EXPECT_GT(c.residual_rms_before, 2.0 * c.residual_rms_after);

  // Held-out static bag of the same floor: per-beam mean calibrated height.
  FlatFloorWorld second(truth, bias, sigma, 2);
  const auto held = second.staticScans(scans_n);
  std::vector<double> sum(static_cast<size_t>(n), 0.0);
  std::vector<int> cnt(static_cast<size_t>(n), 0);
  BeamPoints pts;
  for (const auto& s : held) {
    calibratedHeights(nominal, c, s, pts);
    for (int i = 0; i < n; ++i)
      if (rep->floor[static_cast<size_t>(i)] && pts.valid[static_cast<size_t>(i)]) {
        sum[static_cast<size_t>(i)] += pts.height[static_cast<size_t>(i)];
        ++cnt[static_cast<size_t>(i)];
      }
  }
  std::vector<double> means;
  for (int i = 0; i < n; ++i)
    if (cnt[static_cast<size_t>(i)] > 0)
      means.push_back(sum[static_cast<size_t>(i)] / cnt[static_cast<size_t>(i)]);
  const double held_tol = 1.3 * sigma_h / std::sqrt(N) + 0.5e-3;
  std::cout << "[ calib    ] " << GetParam() << ": held-out mean height RMS " << rms(means) * 1e3
            << " mm (limit " << held_tol * 1e3 << ")\n";
  EXPECT_LE(rms(means), held_tol);

  // A 10 mm box of the floor's material in front of the robot: the mean height of its top hits.
  FlatFloorWorld boxed(truth, bias, sigma, 3);
  boxed.addBox({0.85, 1.25, -0.2, 0.2, 0.010});
  double box_sum = 0.0;
  int box_hits = 0;
  for (int k = 0; k < scans_n; ++k) {
    const auto ts = boxed.scan(0.0, k * 100'000'000LL);
    calibratedHeights(nominal, c, ts.scan, pts);
    for (int i = 0; i < n; ++i)
      if (ts.kind[static_cast<size_t>(i)] == HitKind::BoxTop && pts.valid[static_cast<size_t>(i)]) {
        box_sum += pts.height[static_cast<size_t>(i)];
        ++box_hits;
      }
  }
  ASSERT_GT(box_hits, 0);
  std::cout << "[ calib    ] " << GetParam() << ": 10 mm box measured " << box_sum / box_hits * 1e3
            << " mm over " << box_hits << " hits\n";
  EXPECT_NEAR(box_sum / box_hits, 0.010, 0.001);
}

INSTANTIATE_TEST_SUITE_P(Presets, FloorCalibratorPreset,
                         ::testing::Values("urg04lx", "xv11", "lms111", "rplidar_c1"));

TEST(FloorCalibrator, AWrongNominalHeightCostsTheTiltTheGeometryPredicts) {
  const SensorModel truth = withMount("lms111", kHeight, kPitch, kRoll);
  const int n = truth.beamCount();
  const double sigma = truth.rangeNoiseSigma();
  const auto bias = FlatFloorWorld::biasTable(n, 0.03, 11);
  FlatFloorWorld world(truth, bias, sigma, 1);
  const auto scans = world.staticScans(scanCount(truth));
  for (double dh : {-0.005, 0.005}) {
    SensorModel nominal = withMount("lms111", kHeight + dh, kPitch + 1.0 * kDeg, 0.0);
    auto rep = FloorCalibrator(nominal).calibrate(scans);
    ASSERT_TRUE(rep) << rep.status().message();
    const Gauge g = gaugeTruth(truth, bias, rep->floor, withMount("lms111", kHeight, kPitch, 0.0).mount());
    const double predicted = std::tan(g.mount.pitch) / kHeight * dh;  // d tilt = tan(tilt) dh / h
    const double err = rep->calibration.mount.pitch - g.mount.pitch;
    std::cout << "[ calib    ] dh " << dh * 1e3 << " mm: tilt error " << err / kDeg << " deg, predicted "
              << predicted / kDeg << " deg\n";
    EXPECT_NEAR(err, predicted, 0.02 * kDeg);
    EXPECT_NEAR(rep->calibration.dtilt_dh, std::tan(rep->calibration.mount.pitch) / (kHeight + dh), 1e-9);
    // The floor itself is still fitted: a held height costs tilt, not floor residual.
    EXPECT_LT(rep->calibration.residual_rms_after, 1.2 * rep->calibration.height_noise_sigma);
  }
}

TEST(FloorCalibrator, GatesAWallAndAPersonInsteadOfCalibratingThemIntoTheFloor) {
  const SensorModel truth = withMount("urg04lx", kHeight, kPitch, kRoll);
  const int n = truth.beamCount();
  const double sigma = truth.rangeNoiseSigma();
  const auto bias = FlatFloorWorld::biasTable(n, 0.03, 5);
  FlatFloorWorld world(truth, bias, sigma, 1);
  world.addBox({1.0, 1.2, -3.0, -0.6, 2.0});  // a wall on the right, in front of the floor hits there
  FlatFloorWorld person(truth, bias, sigma, 2);
  person.addBox({1.0, 1.2, -3.0, -0.6, 2.0});
  person.addBox({0.6, 0.9, 0.3, 0.6, 1.8});  // somebody on the left for half of the recording
  std::vector<BinnedScan> scans;
  const int count = scanCount(truth);
  for (int k = 0; k < count; ++k)
    scans.push_back(((k / 10) % 2 == 0 ? world : person).scan(0.0, k * 100'000'000LL).scan);
  SensorModel nominal = withMount("urg04lx", kHeight, kPitch + 1.0 * kDeg, 0.0);
  auto rep = FloorCalibrator(nominal).calibrate(scans);
  ASSERT_TRUE(rep) << rep.status().message();
  // Which beams truly saw something other than the floor.
  const auto ta = world.scan(0.0, 0), tb = person.scan(0.0, 0);
  const MountFitter f(truth);
  int wall = 0, moving = 0, wrongly = 0;
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<size_t>(i);
    const bool a_floor = ta.kind[ii] == HitKind::Floor, b_floor = tb.kind[ii] == HitKind::Floor;
    if (!a_floor && ta.kind[ii] != HitKind::None) ++wall;
    if (a_floor && !b_floor && tb.kind[ii] != HitKind::None) ++moving;
    // A wall hit just above the floor line is indistinguishable from a floor hit with a bias: only hits more
    // than max_range_bias * |d_z| above the floor can be told apart.
    const double zmax = std::max(ta.kind[ii] == HitKind::None ? 0.0 : ta.true_point[ii].z(),
                                 tb.kind[ii] == HitKind::None ? 0.0 : tb.true_point[ii].z());
    if (rep->floor[ii] && zmax > 0.05 * std::abs(f.directionZ(i, truth.mount())) + 0.003) ++wrongly;
  }
  ASSERT_GT(wall, 10);
  ASSERT_GT(moving, 10);
  EXPECT_EQ(wrongly, 0) << "beams calibrated into the floor that did not see it";
  EXPECT_GE(static_cast<int>(rep->rejected.size()), moving);
  EXPECT_GT(rep->rejected_by_spread, 0);
  // And the mount is not pulled off by them.
  const Gauge g = gaugeTruth(truth, bias, rep->floor, nominal.mount());
  EXPECT_LE(std::abs(rep->calibration.mount.pitch - g.mount.pitch), 0.1 * kDeg);
}

TEST(FloorCalibrator, ReportsAStepUnderPartOfTheFieldOfView) {
  const SensorModel truth = withMount("lms111", kHeight, kPitch, kRoll);
  const int n = truth.beamCount();
  const auto bias = FlatFloorWorld::biasTable(n, 0.03, 11);
  FlatFloorWorld world(truth, bias, truth.rangeNoiseSigma(), 1);
  // A 5 cm platform (a curb) under the left third of the scan line. A step of 2-3 cm under that much of the
  // field of view is partly absorbed by roll and pitch: its floor error is within what mount plus bias can
  // explain (doc/calibration.md, "What a flat floor can tell").
  world.addBox({-5.0, 5.0, 0.25, 5.0, 0.05});
  auto rep = FloorCalibrator(withMount("lms111", kHeight, kPitch, 0.0)).calibrate(world.staticScans(100));
  ASSERT_TRUE(rep) << rep.status().message();
  const auto ts = world.scan(0.0, 0);
  int on_step = 0, calibrated_on_step = 0;
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<size_t>(i);
    if (ts.kind[ii] != HitKind::BoxTop) continue;
    ++on_step;
    calibrated_on_step += rep->floor[ii];
  }
  ASSERT_GT(on_step, 50);
  // A few grazing beams at the far end stay: there a tiny roll change explains a 5 cm height error.
  EXPECT_LE(calibrated_on_step, on_step / 8);
  ASSERT_EQ(rep->warnings.size(), 1u);
  EXPECT_NE(rep->warnings[0].find("is the floor flat and clear?"), std::string::npos) << rep->warnings[0];
}

TEST(FloorCalibrator, ATiltFarFromTheNominalIsSaidWithTheRangeOffsetItEquals) {
  // A URG-04LX at 70 deg that reads 1.5 cm long everywhere, mounted exactly at its nominal tilt: with the
  // height held the floor fits a shallower tilt (it fixes h / sin(tilt) only; at 70 deg a millimetre of range
  // is a quarter of a degree), and the warning names the offset that equals.
  constexpr double kSteep = 70.0 * std::numbers::pi / 180.0;
  const SensorModel truth = withMount("urg04lx", 0.6, kSteep, 0.0);
  const std::vector<double> offset(static_cast<size_t>(truth.beamCount()), 0.015);
  FlatFloorWorld world(truth, offset, truth.rangeNoiseSigma(), 3);
  auto rep = FloorCalibrator(truth).calibrate(world.staticScans(300));
  ASSERT_TRUE(rep) << rep.status().message();
  const double shift = kSteep - rep->calibration.mount.pitch;
  EXPECT_GT(shift, 2.0 * std::numbers::pi / 180.0);
  const double equivalent = 0.6 / std::sin(rep->calibration.mount.pitch) - 0.6 / std::sin(kSteep);
  EXPECT_GT(equivalent, 0.010);
  EXPECT_LE(equivalent, 0.0155);
  ASSERT_FALSE(rep->warnings.empty());
  const std::string& w = rep->warnings.back();
  std::ostringstream mm;
  mm << std::fixed << std::setprecision(1) << 1e3 * equivalent << " mm";
  EXPECT_NE(w.find("common range offset of " + mm.str()), std::string::npos) << w;
  EXPECT_NE(w.find("from the nominal 70.00 deg"), std::string::npos) << w;
  // No common offset: the tilt stays at the nominal one and nothing is said of it.
  FlatFloorWorld plain(truth, std::vector<double>(offset.size(), 0.0), truth.rangeNoiseSigma(), 3);
  rep = FloorCalibrator(truth).calibrate(plain.staticScans(300));
  ASSERT_TRUE(rep) << rep.status().message();
  for (const std::string& line : rep->warnings)
    EXPECT_EQ(line.find("fitted tilt"), std::string::npos) << line;
}

TEST(FloorCalibrator, OwnsItsSensorModel) {
  const SensorModel truth = withMount("lms111", kHeight, kPitch, kRoll);
  FlatFloorWorld world(truth, FlatFloorWorld::biasTable(truth.beamCount(), 0.03, 11), truth.rangeNoiseSigma(),
                       1);
  const auto scans = world.staticScans(50);
  // Built from a temporary: the calibrator must keep its own copy of the nominal sensor.
  const FloorCalibrator calibrator(withMount("lms111", kHeight, kPitch, 0.0));
  auto from_temporary = calibrator.calibrate(scans);
  const SensorModel nominal = withMount("lms111", kHeight, kPitch, 0.0);
  auto from_named = FloorCalibrator(nominal).calibrate(scans);
  ASSERT_TRUE(from_temporary) << from_temporary.status().message();
  ASSERT_TRUE(from_named) << from_named.status().message();
  EXPECT_EQ(from_temporary->calibration.sensor_id, "front");
  EXPECT_EQ(from_temporary->calibration.mount.pitch, from_named->calibration.mount.pitch);
  EXPECT_EQ(from_temporary->calibration.range_bias, from_named->calibration.range_bias);
}

TEST(FloorCalibrator, RefusesASensorThatDoesNotSeeTheFloor) {
  const SensorModel level = withMount("urg04lx", kHeight, 0.0, 0.0);
  FlatFloorWorld world(level, std::vector<double>(682, 0.0), 0.01, 1);
  world.addBox({2.0, 2.2, -5.0, 5.0, 2.0});
  auto rep = FloorCalibrator(level).calibrate(world.staticScans(20));
  ASSERT_FALSE(rep);
  EXPECT_EQ(rep.status().code(), StatusCode::BadInput);
  EXPECT_NE(rep.status().message().find("tilted toward a flat floor"), std::string::npos)
      << rep.status().message();
}

TEST(FloorCalibrator, RefusesRangesFarNoisierThanTheSensor) {
  // Two still stretches of different places pooled, or a robot that moved: the floor beams spread far more
  // than the datasheet says. Calibrated, the spread would become bias and noise.
  const SensorModel truth = withMount("urg04lx", kHeight, kPitch, kRoll);
  FlatFloorWorld world(truth, std::vector<double>(static_cast<size_t>(truth.beamCount()), 0.0),
                       8.0 * truth.rangeNoiseSigma(), 1);
  auto rep = FloorCalibrator(truth).calibrate(world.staticScans(100));
  ASSERT_FALSE(rep);
  EXPECT_EQ(rep.status().code(), StatusCode::BadInput);
  EXPECT_NE(rep.status().message().find("times the sensor's 10.0 mm"), std::string::npos)
      << rep.status().message();
  // Three times the datasheet is a noisy sensor, not a refusal.
  FlatFloorWorld noisy(truth, std::vector<double>(static_cast<size_t>(truth.beamCount()), 0.0),
                       3.0 * truth.rangeNoiseSigma(), 1);
  EXPECT_TRUE(FloorCalibrator(truth).calibrate(noisy.staticScans(100)));
}

TEST(FloorCalibrator, RefusesAFloorAtAnotherHeightThanTheOneTheRobotStandsOn) {
  // Parked in front of stairs down: the scan line meets a floor 17 cm below the wheels. With the height held
  // that fits a tilt 20-odd degrees off the nominal, which no common range offset explains.
  constexpr double kSteep = 70.0 * std::numbers::pi / 180.0;
  const SensorModel truth = withMount("urg04lx", 0.6 + 0.17, kSteep, 0.0);
  FlatFloorWorld world(truth, std::vector<double>(static_cast<size_t>(truth.beamCount()), 0.0),
                       truth.rangeNoiseSigma(), 3);
  auto rep = FloorCalibrator(withMount("urg04lx", 0.6, kSteep, 0.0)).calibrate(world.staticScans(100));
  ASSERT_FALSE(rep);
  EXPECT_EQ(rep.status().code(), StatusCode::BadInput);
  EXPECT_NE(rep.status().message().find("sees another floor"), std::string::npos) << rep.status().message();
  // 2 cm higher (a thick mat, a mismeasured height) stays a calibration with a warning.
  const SensorModel mat = withMount("urg04lx", 0.6 + 0.02, kSteep, 0.0);
  FlatFloorWorld on_mat(mat, std::vector<double>(static_cast<size_t>(mat.beamCount()), 0.0),
                        mat.rangeNoiseSigma(), 3);
  EXPECT_TRUE(FloorCalibrator(withMount("urg04lx", 0.6, kSteep, 0.0)).calibrate(on_mat.staticScans(100)));
}

TEST(FloorCalibrator, SaysWhenTheFloorBeamsDropTheirReturns) {
  const SensorModel truth = withMount("urg04lx", kHeight, kPitch, kRoll);
  FlatFloorWorld world(truth, std::vector<double>(static_cast<size_t>(truth.beamCount()), 0.0),
                       truth.rangeNoiseSigma(), 1);
  auto scans = world.staticScans(100);
  // Every beam returns in only four scans of ten (a dark floor).
  for (size_t k = 0; k < scans.size(); ++k)
    for (int i = 0; i < scans[k].size(); ++i)
      if ((k + static_cast<size_t>(i)) % 10 >= 4) {
        scans[k].range[static_cast<size_t>(i)] = std::numeric_limits<float>::quiet_NaN();
        scans[k].fault[static_cast<size_t>(i)] = BeamFault::NotANumber;
      }
  auto rep = FloorCalibrator(truth).calibrate(scans);
  ASSERT_FALSE(rep);
  EXPECT_NE(rep.status().message().find("most floor returns are missing"), std::string::npos)
      << rep.status().message();
}

// The SVDD paper's Fig. 8: a 1 cm box on PVC, the robot driving toward it, every hit projected on the y-z
// plane: before calibration (nominal mount, raw ranges) the box does not stand out of the floor, after it
// does. Scored as an obstacle detector sees it: the best balanced accuracy of one height threshold between
// box-top and floor hits.
double quantile(std::vector<double> v, double q) {
  auto k = v.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), k, v.end());
  return *k;
}

double bestBalancedAccuracy(std::vector<double> box, std::vector<double> floor) {
  std::vector<double> all = box;
  all.insert(all.end(), floor.begin(), floor.end());
  std::sort(all.begin(), all.end());
  double best = 0.0;
  for (size_t k = 0; k < all.size(); k += std::max<size_t>(1, all.size() / 400)) {
    const double t = all[k];
    const double tp =
        static_cast<double>(std::count_if(box.begin(), box.end(), [&](double z) { return z > t; }));
    const double tn =
        static_cast<double>(std::count_if(floor.begin(), floor.end(), [&](double z) { return z <= t; }));
    best = std::max(best, 0.5 * (tp / box.size() + tn / floor.size()));
  }
  return best;
}

TEST(FloorCalibrator, Fig8OneCentimetreBoxSeparableOnlyAfterCalibration) {
  const SensorModel truth = withMount("urg04lx", kHeight, kPitch, kRoll);
  const int n = truth.beamCount();
  const double sigma = truth.rangeNoiseSigma();
  const auto bias = FlatFloorWorld::biasTable(n, 0.03, 8);
  SensorModel nominal = withMount("urg04lx", kHeight, kPitch + 1.0 * kDeg, 0.0);
  FlatFloorWorld still(truth, bias, sigma, 1);
  auto rep = FloorCalibrator(nominal).calibrate(still.staticScans(scanCount(truth)));
  ASSERT_TRUE(rep) << rep.status().message();

  FlatFloorWorld drive(truth, bias, sigma, 4);
  drive.addBox({1.5, 1.6, -0.15, -0.05, 0.01});
  std::vector<double> box_before, floor_before, box_after, floor_after;
  BeamPoints raw, cal;
  ScanProjector uncalibrated(nominal);
  for (int k = 0; k < 100; ++k) {
    const double x = 0.01 * k;  // 1 m toward the box at 0.1 m/s
    const auto ts = drive.scan(x, k * 100'000'000LL);
    uncalibrated.project(ts.scan, std::nullopt, raw);
    calibratedHeights(nominal, rep->calibration, ts.scan, cal);
    for (int i = 0; i < n; ++i) {
      const auto ii = static_cast<size_t>(i);
      if (!raw.valid[ii]) continue;
      if (ts.kind[ii] == HitKind::BoxTop) {
        box_before.push_back(raw.height[ii]);
        box_after.push_back(cal.height[ii]);
      } else if (ts.kind[ii] == HitKind::Floor) {
        floor_before.push_back(raw.height[ii]);
        floor_after.push_back(cal.height[ii]);
      }
    }
  }
  ASSERT_GT(box_after.size(), 20u);
  ASSERT_GT(floor_after.size(), 100u);
  const double before = bestBalancedAccuracy(box_before, floor_before);
  const double after = bestBalancedAccuracy(box_after, floor_after);
  std::cout << "[ calib    ] Fig. 8: best balanced accuracy before " << before << ", after " << after << " ("
            << box_after.size() << " box, " << floor_after.size() << " floor hits)\n";
  // After: box and floor heights differ by 10 mm against a hit noise of sigma |d_z| (~4.4 mm), so a threshold
  // halfway classifies about Phi(5 / 4.4) = 87 % of each correctly; the floor sits at 0 and the box at 1 cm.
  EXPECT_GE(after, 0.85);
  EXPECT_NEAR(quantile(floor_after, 0.5), 0.0, 0.002);
  EXPECT_NEAR(quantile(box_after, 0.5), 0.010, 0.002);
  // Before: the box hides inside the floor's own spread of heights (its median lies within the floor's 5-95 %
  // band).
  const double box_median = quantile(box_before, 0.5);
  EXPECT_GT(box_median, quantile(floor_before, 0.05));
  EXPECT_LT(box_median, quantile(floor_before, 0.95));
  EXPECT_LT(before, after - 0.05);
}

}  // namespace
}  // namespace tread
