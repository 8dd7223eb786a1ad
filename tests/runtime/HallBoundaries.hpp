// The indoor hall's boundaries as a user makes them, for the tests that score simulated drives with them.
#pragma once

#include <filesystem>
#include <string>

#include "TestData.hpp"

namespace tread::test {

/// Calibrates the URG-04LX on its flat floor (data/scenes/flat_urg04lx.yaml at `flat_seed`), collects the
/// hall's training drive (data/drives/indoor_hall_train.yaml, seed 101) with the hall's material map and
/// trains the PVC and granite boundaries into `dir`/store. Returns whether every command succeeded (each
/// failure is reported). Writes dir/flat, dir/calib.yaml, dir/train, dir/train.smp and dir/store.
inline bool trainHallBoundaries(const std::filesystem::path& dir, int flat_seed) {
  const std::filesystem::path src = sourceDir();
  const std::string robot = q(src / "data/robots/tetra_ds.yaml");
  const std::string calib = " --calib " + q(dir / "calib.yaml");
  bool ok =
      runTreadOk("simulate --scene " + q(src / "data/scenes/flat_urg04lx.yaml") + " --seed " +
                 std::to_string(flat_seed) + " --out " + q(dir / "flat")) &&
      runTreadOk("calibrate --bag " + q(dir / "flat") + " --robot " + robot + " --out " +
                 q(dir / "calib.yaml")) &&
      runTreadOk("simulate --scene " + q(src / "data/scenes/indoor_hall.yaml") + " --path " +
                 q(src / "data/drives/indoor_hall_train.yaml") + " --seed 101 --out " + q(dir / "train")) &&
      runTreadOk("collect --bag " + q(dir / "train") + " --robot " + robot + calib + " --material-map " +
                 q(src / "data/material_maps/indoor_hall.yaml") + " --out " + q(dir / "train.smp"));
  for (const std::string material : {"pvc", "granite"})
    ok = ok && runTreadOk("train --samples " + q(dir / "train.smp") + " --robot " + robot + " --terrain " +
                          material + " --store " + q(dir / "store"));
  return ok;
}

}  // namespace tread::test
