// `tread calibrate` when the driver's angle table sits off the sensor description's (urg_node publishes
// angle_min -2.0862 rad where the URG-04LX preset says -120 deg): the fit must use the beams' measured
// angles.
#include <cmath>
#include <fstream>
#include <numbers>

#include <gtest/gtest.h>

#include "Angles.hpp"
#include "TestData.hpp"
#include "tread/io/CalibrationFile.hpp"

namespace tread {
namespace {

using test::kDeg;

TEST(CalibrateAngleTable, AnOffsetTableIsCalibratedAtTheMeasuredAngles) {
  test::TempDir dir;
  const auto src = test::sourceDir();
  auto sim = test::runTread("simulate --scene " + test::shellQuote(src / "data/scenes/flat_urg04lx.yaml") +
                            " --seed 3 --out " + test::shellQuote(dir / "bag"));
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  // The bag's beams lie 0.47 deg (1.34 bins) off this description's table, as urg_node's do off the preset.
  std::ofstream(dir / "offset.yaml")
      << "preset: urg04lx\nid: urg04lx\nangle_min: " << -2.0862 - 0.0163902
      << "\nmount_height_sigma: 0.003\n"
         "mount: {x: 0.2, y: 0.0, z: 0.6, roll: 0.0, pitch: 1.2217305, yaw: 0.0}\n";
  auto calibrate = [&](const std::string& sensor, const std::string& out) {
    auto r = test::runTread("calibrate --bag " + test::shellQuote(dir / "bag") + " --sensor " + sensor +
                            " --out " + test::shellQuote(dir / out));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r;
  };
  const auto offset_run = calibrate(test::shellQuote(dir / "offset.yaml"), "offset.calib.yaml");
  EXPECT_NE(offset_run.err.find("angle_min: -2.09439"), std::string::npos) << offset_run.err;  // the fix
  calibrate(test::shellQuote(src / "data/sensors/urg04lx.yaml"), "plain.calib.yaml");
  auto offset = loadCalibration((dir / "offset.calib.yaml").string());
  auto plain = loadCalibration((dir / "plain.calib.yaml").string());
  ASSERT_TRUE(offset) << offset.status().message();
  ASSERT_TRUE(plain) << plain.status().message();
  // flat_urg04lx.yaml's true mount.
  const double roll = 0.0052360, pitch = 1.2287118;
  std::printf(
      "roll error %.4f deg (offset table) vs %.4f deg (matching table); pitch %.4f vs %.4f deg; floor "
      "RMS after %.2f vs %.2f mm\n",
      (offset->mount.roll - roll) / kDeg, (plain->mount.roll - roll) / kDeg,
      (offset->mount.pitch - pitch) / kDeg, (plain->mount.pitch - pitch) / kDeg,
      1e3 * offset->residual_rms_after, 1e3 * plain->residual_rms_after);
  // Projected at the bin centres the roll ends ~0.3 deg off (issue 9); at the measured angles it matches the
  // calibration made with the right table.
  EXPECT_NEAR(offset->mount.roll, plain->mount.roll, 0.01 * kDeg);
  EXPECT_NEAR(offset->mount.pitch, plain->mount.pitch, 0.01 * kDeg);
  EXPECT_LT(offset->residual_rms_after, plain->residual_rms_after + 0.0005);
}

}  // namespace
}  // namespace tread
