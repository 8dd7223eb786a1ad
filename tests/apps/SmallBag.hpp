#pragma once
/// @file SmallBag.hpp
/// A tiny simulated bag for the command-line tests of tests/apps: 3 s (by default) of a still URG-04LX over a
/// flat floor, made with `tread simulate` at test time, with a robot and sensor description beside it.

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "TestData.hpp"

namespace tread::test {

/// Runs `tread <args>` under coreutils `timeout`, so that a hang fails the test instead of blocking it.
/// @return as runTread (exit 137 when the timeout struck).
inline RunResult runTreadWithin(int seconds, const std::string& args) {
  TempDir tmp;
  const std::string cmd = "timeout -s KILL " + std::to_string(seconds) + " " + shellQuote(treadExecutable()) +
                          " " + args + " >" + shellQuote(tmp / "out") + " 2>" + shellQuote(tmp / "err");
  const int rc = std::system(cmd.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.out = readBytes(tmp / "out");
  r.err = readBytes(tmp / "err");
  return r;
}

/// True if `err` is exactly one line.
inline bool oneLine(const std::string& err) {
  return !err.empty() && err.find('\n') == err.size() - 1;
}

struct SmallBag {
  TempDir tmp;
  std::filesystem::path scene = tmp / "scene.yaml";
  std::filesystem::path bag = tmp / "bag";
  std::filesystem::path db3 = tmp / "bag" / "bag_0.db3";
  std::filesystem::path metadata = tmp / "bag" / "metadata.yaml";
  std::filesystem::path robot = tmp / "robot.yaml";
  std::filesystem::path sensor = tmp / "sensor.yaml";

  /// @param seconds of the simulated bag; 0 writes the scene and descriptions without simulating.
  explicit SmallBag(double seconds = 3.0) {
    const std::string s = std::to_string(seconds);
    writeBytes(scene,
               "name: small\nduration: " + s +
                   "\nrobot: " + (sourceDir() / "data/robots/tetra_ds.yaml").string() +
                   "\nmaterials:\n  - {name: pvc, bias_offset: 0.004, bias_incidence: 0.006, intensity: "
                   "0.6, roughness: 0.0}\nfloor: {material: pvc}\npath:\n  waypoints:\n    - {x: 0, y: 0, "
                   "wait: " +
                   s +
                   "}\n    - {x: 0, y: 0}\nsensor:\n  preset: urg04lx\n  noise_sigma: 0.01\n  serial: 1\n  "
                   "mount: {x: 0.2, y: 0.0, z: 0.6, roll: 0.0, pitch: 1.2217305, yaw: 0.0}\n");
    writeBytes(sensor, readBytes(sourceDir() / "data/sensors/urg04lx.yaml"));
    writeBytes(
        robot,
        "name: small-robot\nwheel_radius: 0.05\nfootprint: [[-0.2, -0.2], [0.2, -0.2], [0.2, 0.2], [-0.2, "
        "0.2]]\nsensors:\n  - name: front\n    sensor: sensor.yaml\n");
    if (seconds <= 0.0) return;  // the descriptions and the scene text only
    const RunResult r = runTread("simulate --scene " + shellQuote(scene) + " --out " + shellQuote(bag));
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
  /// `--bag B --robot R --sensor S` for the per-scan commands.
  std::string inputs() const {
    return "--bag " + shellQuote(bag) + " --robot " + shellQuote(robot) + " --sensor " + shellQuote(sensor);
  }
};

}  // namespace tread::test
