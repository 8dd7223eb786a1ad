#include "tread/baseline/CascadeClassifier.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "tread/core/ScanBinner.hpp"
#include "tread/core/ScanProjector.hpp"
#include "tread/sim/Scene.hpp"
#include "tread/sim/Simulator.hpp"

namespace tread {
namespace {

RobotModel indoorRobot() {
  RobotModel r;
  r.name = "tetra";
  r.wheel_radius = 0.075;
  r.max_step_up = 0.01;
  r.max_step_down = 0.01;
  r.max_slope = 0.10;
  return r;
}

// A lateral scan line across the floor 0.5 m ahead, 2 mm between points, with Gaussian height noise.
BeamPoints floorLine(int n, double noise, uint32_t seed, std::vector<float>& sigma) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, noise);
  BeamPoints p;
  p.reset(n);
  sigma.assign(static_cast<size_t>(n), static_cast<float>(noise));
  for (int i = 0; i < n; ++i) {
    const auto b = static_cast<size_t>(i);
    const float y = 0.002f * static_cast<float>(i - n / 2);
    const float z = static_cast<float>(g(rng));
    p.point[b] = {0.5f, y, z};
    p.height[b] = z;
    p.range[b] = 1.0f;
    p.valid[b] = 1;
  }
  return p;
}

TEST(CascadeClassifier, FlatNoisyFloorIsTraversable) {
  std::vector<float> sigma;
  const BeamPoints p = floorLine(2000, 0.003, 1, sigma);
  CascadeClassifier c(indoorRobot(), CascadeParams{});
  std::vector<uint8_t> label;
  std::vector<float> score;
  c.classify(p, sigma, label, score);
  int obstacles = 0;
  for (uint8_t l : label) obstacles += l == 1;
  EXPECT_LE(obstacles, 4) << "false obstacles on a flat floor with 3 mm noise";
}

TEST(CascadeClassifier, DetectsFourCentimetreBoxAndKeepsFloorAway) {
  std::vector<float> sigma;
  BeamPoints p = floorLine(1000, 0.002, 2, sigma);
  // A 4 cm box 6 cm wide in the middle of the line.
  for (int i = 485; i < 515; ++i) {
    p.height[static_cast<size_t>(i)] += 0.04f;
    p.point[static_cast<size_t>(i)].z() += 0.04f;
  }
  CascadeClassifier c(indoorRobot(), CascadeParams{});
  std::vector<uint8_t> label;
  std::vector<float> score;
  c.classify(p, sigma, label, score);
  for (int i = 485; i < 515; ++i) EXPECT_EQ(label[static_cast<size_t>(i)], 1) << "box beam " << i;
  // Beyond a wheel radius (75 mm = 38 bins) plus the smoothing window from the box, the floor stays
  // traversable.
  int far_obstacles = 0;
  for (int i = 0; i < 1000; ++i)
    if (i < 485 - 45 || i >= 515 + 45) far_obstacles += label[static_cast<size_t>(i)] == 1;
  EXPECT_LE(far_obstacles, 2);
  // The label is exactly the sign of the score.
  for (size_t i = 0; i < label.size(); ++i) EXPECT_EQ(label[i] == 1, score[i] < 0.0f) << i;
}

TEST(CascadeClassifier, InvalidBeamsAreUnknownWithoutScore) {
  std::vector<float> sigma;
  BeamPoints p = floorLine(100, 0.001, 3, sigma);
  p.valid[10] = 0;
  p.height[10] = std::nanf("");
  CascadeClassifier c(indoorRobot(), CascadeParams{});
  std::vector<uint8_t> label;
  std::vector<float> score;
  c.classify(p, sigma, label, score);
  EXPECT_EQ(label[10], 2);
  EXPECT_TRUE(std::isnan(score[10]));
  EXPECT_EQ(label[11], 0);
}

TEST(CascadeClassifier, DropBelowTheStepLimitIsAnObstacle) {
  std::vector<float> sigma;
  BeamPoints p = floorLine(400, 0.001, 4, sigma);
  for (int i = 200; i < 400; ++i) {
    p.height[static_cast<size_t>(i)] -= 0.15f;
    p.point[static_cast<size_t>(i)].z() -= 0.15f;
  }
  CascadeClassifier c(indoorRobot(), CascadeParams{});
  std::vector<uint8_t> label;
  std::vector<float> score;
  c.classify(p, sigma, label, score);
  EXPECT_EQ(label[300], 1);
  EXPECT_EQ(label[199], 1) << "the edge, seen from above";
  EXPECT_EQ(label[50], 0);
}

TEST(CascadeClassifier, LargerKDetectsLess) {
  std::vector<float> sigma;
  BeamPoints p = floorLine(1000, 0.004, 5, sigma);
  for (int i = 490; i < 510; ++i) p.height[static_cast<size_t>(i)] += 0.02f;
  std::vector<uint8_t> a, b;
  std::vector<float> sa, sb;
  CascadeParams lo;
  lo.k = 0.5;
  CascadeParams hi;
  hi.k = 6.0;
  CascadeClassifier(indoorRobot(), lo).classify(p, sigma, a, sa);
  CascadeClassifier(indoorRobot(), hi).classify(p, sigma, b, sb);
  int na = 0, nb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    na += a[i] == 1;
    nb += b[i] == 1;
  }
  EXPECT_GT(na, nb);
}

TEST(CascadeClassifier, RejectsBadParametersAndSizes) {
  CascadeParams bad;
  bad.k = -1.0;
  EXPECT_THROW(CascadeClassifier(indoorRobot(), bad), std::invalid_argument);
  std::vector<float> sigma;
  BeamPoints p = floorLine(10, 0.001, 6, sigma);
  sigma.pop_back();
  std::vector<uint8_t> label;
  std::vector<float> score;
  EXPECT_THROW(CascadeClassifier(indoorRobot(), CascadeParams{}).classify(p, sigma, label, score),
               std::invalid_argument);
}

TEST(CascadeClassifier, HeightSigmaFollowsTheBeamsVerticalComponent) {
  const SensorModel s = SensorModel::planar("t", -0.5, 0.5, 3);
  MountPose m;
  m.pitch = M_PI / 2;  // looking straight down: the centre beam is vertical
  const auto sig = CascadeClassifier::heightSigmas(s, m, 0.01);
  EXPECT_NEAR(sig[1], 0.01, 1e-6);
  EXPECT_NEAR(sig[0], 0.01 * std::cos(0.5), 1e-6);
}

// The simulated URG-04LX of the SVDD paper's indoor test, tilted 70 deg, static in front of a 4 cm box.
TEST(CascadeClassifier, SimulatedFourCentimetreBoxOnFlatFloor) {
  Scene scene = flatFloorScene("urg04lx", 0.6, 1.2217305, 1.0, 11);
  scene.robot.wheel_radius = 0.075;
  scene.robot.max_step_up = 0.01;
  scene.robot.max_step_down = 0.01;
  scene.robot.max_slope = 0.10;
  SceneObstacle box;
  box.type = "box";
  box.x = 0.42;  // the scan line meets the floor 0.6 / tan(70 deg) = 0.22 m ahead of the sensor at x = 0.2
  box.y = 0.0;
  box.length = 0.3;
  box.width = 0.1;
  box.height = 0.04;
  box.material = "floor";
  scene.obstacles.push_back(box);
  Simulator sim(scene, 3);
  const SensorModel& sensor = sim.sensor();
  ScanBinner binner(sensor);
  ScanProjector projector(sensor);
  projector.setRangeBias(sim.trueRangeBias());
  const auto sigma = CascadeClassifier::heightSigmas(sensor, sensor.mount(), sensor.rangeNoiseSigma());
  const CascadeClassifier classifier(scene.robot, CascadeParams{});
  SimulatedFrame f;
  BinnedScan binned;
  BeamPoints pts;
  std::vector<uint8_t> label;
  std::vector<float> score;
  int64_t box_beams = 0, box_detected = 0, floor_beams = 0, floor_false = 0;
  for (int frames = 0; frames < 8 && sim.next(f); ++frames) {
    ASSERT_TRUE(binner.bin(f.scan, binned).isOk());
    projector.project(binned, std::nullopt, pts);
    classifier.classify(pts, sigma, label, score);
    for (int i = 0; i < sensor.beamCount(); ++i) {
      const auto b = static_cast<size_t>(i);
      if (!pts.valid[b]) continue;
      if (f.truth.piece[b] >= 0 && f.truth.cls[b] == 1 && f.truth.height[b] > 0.03f) {
        ++box_beams;
        box_detected += label[b] == 1;
      } else if (f.truth.piece[b] == -1 && f.truth.cls[b] == 0 && std::abs(f.truth.hit[b].y()) > 0.25f) {
        ++floor_beams;
        floor_false += label[b] == 1;
      }
    }
  }
  ASSERT_GT(box_beams, 100) << "the scan line must cross the box";
  ASSERT_GT(floor_beams, 500);
  EXPECT_GT(static_cast<double>(box_detected) / box_beams, 0.9);
  EXPECT_LT(static_cast<double>(floor_false) / floor_beams, 0.01);
}

}  // namespace
}  // namespace tread
