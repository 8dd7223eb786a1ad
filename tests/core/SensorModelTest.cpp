#include "tread/core/SensorModel.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace tread {
namespace {

TEST(SensorModel, PresetsCarryDatasheetFigures) {
  auto lms = findSensorPreset("lms111");
  ASSERT_TRUE(lms);
  EXPECT_EQ(lms->beam_count, 541);
  EXPECT_NEAR(lms->angle_increment, 0.5 * std::numbers::pi / 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(lms->rate_hz, 50.0);
  EXPECT_DOUBLE_EQ(lms->range_noise_sigma, 0.012);
  for (const char* name : {"urg04lx", "xv11", "rplidar_c1", "vlp16_ring", "hdl64e_ring"}) {
    auto p = findSensorPreset(name);
    ASSERT_TRUE(p) << name;
    EXPECT_GT(p->beam_count, 0) << name;
    EXPECT_GT(p->range_max, p->range_min) << name;
    EXPECT_GT(p->range_noise_sigma, 0.0) << name;
  }
  EXPECT_FALSE(findSensorPreset("nope"));
  EXPECT_NE(findSensorPreset("nope").status().message().find("lms111"), std::string::npos);
}

TEST(SensorModel, PlanarDirectionsAreUnitAndInPlane) {
  auto s = SensorModel::fromPreset(*findSensorPreset("urg04lx"), "u");
  for (int i = 0; i < s.beamCount(); ++i) {
    EXPECT_NEAR(s.direction(i).norm(), 1.0, 1e-12);
    EXPECT_DOUBLE_EQ(s.direction(i).z(), 0.0);
  }
}

TEST(SensorModel, RingIsAConeOfFixedElevation) {
  auto s = SensorModel::fromPreset(*findSensorPreset("vlp16_ring"), "v", 0);
  const double e = -15.0 * std::numbers::pi / 180.0;
  for (int i = 0; i < s.beamCount(); i += 97) EXPECT_NEAR(s.direction(i).z(), std::sin(e), 1e-12);
  EXPECT_THROW(SensorModel::fromPreset(*findSensorPreset("vlp16_ring"), "v", 16), std::invalid_argument);
}

TEST(SensorModel, BinOfTakesNearestWithinHalfAStep) {
  auto s = SensorModel::planar("p", -1.0, 0.01, 201);
  EXPECT_EQ(s.binOf(-1.0), 0);
  EXPECT_EQ(s.binOf(-1.0 + 0.0049), 0);
  EXPECT_EQ(s.binOf(-1.0 + 0.0051), 1);
  EXPECT_EQ(s.binOf(1.0), 200);
  EXPECT_EQ(s.binOf(1.0 + 0.0049), 200);
  EXPECT_EQ(s.binOf(1.0 + 0.0051), -1);
  EXPECT_EQ(s.binOf(-1.0 - 0.0051), -1);
  EXPECT_EQ(s.binOf(std::nan("")), -1);
}

TEST(SensorModel, FullTurnWraps) {
  auto s = SensorModel::planar("p", 0.0, 2.0 * std::numbers::pi / 360.0, 360);
  EXPECT_TRUE(s.fullTurn());
  EXPECT_EQ(s.binOf(2.0 * std::numbers::pi), 0);
  EXPECT_EQ(s.binOf(-2.0 * std::numbers::pi / 360.0), 359);
  EXPECT_EQ(s.binOf(4.0 * std::numbers::pi + 0.5 * 2.0 * std::numbers::pi / 360.0 * 0.9), 0);
}

TEST(SensorModel, ATableOneBinShortOfTheCircleStillWraps) {
  // The RPLIDAR C1's driver: 720 beams at 2 pi / 721 from -3.124 rad.
  const double inc = 2.0 * std::numbers::pi / 721.0;
  auto s = SensorModel::planar("c1", -3.12413907, inc, 720);
  EXPECT_TRUE(s.fullTurn());
  EXPECT_EQ(s.binOf(-3.12413907 + 2.0 * std::numbers::pi), 0);
  EXPECT_EQ(s.binOf(-3.12413907 + 2.0 * std::numbers::pi + 10 * inc), 10);
  EXPECT_EQ(s.binOf(-3.12413907 + 719 * inc), 719);
  EXPECT_EQ(s.binOf(-3.12413907 + 720 * inc), -1) << "the one angle the table has no bin for";
  // Two bins short is a sector, not a turn.
  EXPECT_FALSE(SensorModel::planar("sector", 0.0, inc, 719).fullTurn());
}

TEST(SensorModel, RejectsDegenerateTables) {
  EXPECT_THROW(SensorModel::planar("p", 0.0, 0.0, 10), std::invalid_argument);
  EXPECT_THROW(SensorModel::planar("p", 0.0, 0.01, 0), std::invalid_argument);
}

TEST(BinTable, TheSameBinsWithinWhatADecimalTextRoundsAway) {
  const BinTable t = SensorModel::planar("s", -2.0943951, 0.00613592315, 682).table();
  EXPECT_EQ(t.beam_count, 682);
  EXPECT_TRUE(t.sameAs(t));
  EXPECT_TRUE(t.sameAs({682, -2.09439510, 0.00613592315 + 5e-10}));  // a 9-digit first angle, a rounded step
  EXPECT_FALSE(t.sameAs({681, t.angle_min, t.angle_increment}));
  EXPECT_FALSE(t.sameAs({682, t.angle_min + 2e-6, t.angle_increment}));
  EXPECT_FALSE(t.sameAs({682, t.angle_min, t.angle_increment + 2e-9}));  // 1.4e-6 rad at the last beam
}

}  // namespace
}  // namespace tread
