#pragma once
/// @file TerrainTestData.hpp
/// The shared 3D scans for the terrain tests: the SemanticKITTI scans and the labelled CASIA frames, and
/// small helpers to build synthetic rings.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "TestData.hpp"
#include "tread/io/PointDatasets.hpp"
#include "tread/terrain/TerrainParams.hpp"

namespace tread::test {

inline std::filesystem::path kittiDir() {
  return sharedDataDir() / "semantickitti-00";
}
inline std::filesystem::path casiaDir() {
  return sharedDataDir() / "casia-curb-vlp16";
}

/// The KITTI scans of the shared folder, sorted.
inline std::vector<std::filesystem::path> kittiScans() {
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::directory_iterator(kittiDir() / "velodyne")) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

/// The CASIA frames that have a label file, sorted, as (frame, label) paths.
inline std::vector<std::pair<std::filesystem::path, std::filesystem::path>> labelledCasiaFrames() {
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>> out;
  for (const auto& e : std::filesystem::directory_iterator(casiaDir() / "frames")) {
    const auto label = casiaDir() / "labels" / (e.path().stem().string() + ".label");
    if (std::filesystem::exists(label)) out.emplace_back(e.path(), label);
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// Elevation of a point seen from the origin [deg].
inline double elevationDeg(const Eigen::Vector3f& p) {
  return std::atan2(p.z(), std::hypot(p.x(), p.y())) * 180.0 / std::numbers::pi;
}

inline double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

/// A point at azimuth `az` [rad], elevation `el` [rad], range `r` [m], on ring `ring`.
inline DatasetPoint polarPoint(double az, double el, double r, int ring = -1) {
  DatasetPoint p;
  p.xyz = Eigen::Vector3d(r * std::cos(el) * std::cos(az), r * std::cos(el) * std::sin(az), r * std::sin(el))
              .cast<float>();
  p.ring = ring;
  return p;
}

/// The detector parameters of syntheticTurn(): a VLP-16-like organizer (16 rings from the point's ring field,
/// 1800 columns), the rest at their defaults.
inline TerrainParams syntheticTurnParams() {
  TerrainParams params;
  params.organizer.rings = 16;
  params.organizer.columns = 1800;
  params.organizer.ring_source = RingSource::Field;
  params.ground.sensor_height = 0.7;  // syntheticTurn's floor
  return params;
}

/// Where syntheticTurn() puts a box.
enum class SyntheticBoxes {
  Ahead,          ///< one box at x in [3, 3.5]
  AheadAndBehind  ///< and its mirror image at x in [-3.5, -3]
};

/// One synthetic VLP-16-like turn: rings 0-7 (elevations -15 to -1 deg in 2 deg steps), 1800 columns each,
/// over a flat floor 0.7 m below the sensor, with 0.3 m boxes (|y| < 1, top 0.3 m above the floor) whose
/// faces towards the sensor lie at |x| = 3 m: the rays that reach such a face before the floor hit it.
inline std::vector<DatasetPoint> syntheticTurn(SyntheticBoxes boxes) {
  std::vector<DatasetPoint> pts;
  for (int r = 0; r < 8; ++r)
    for (int i = 0; i < 1800; ++i) {
      const double az = -std::numbers::pi + (i + 0.5) * std::numbers::pi / 900;
      const double el = (-15.0 + 2 * r) * std::numbers::pi / 180;
      const Eigen::Vector3d ray(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      double range = -0.7 / ray.z();
      const bool towards_box = ray.x() > 0 || boxes == SyntheticBoxes::AheadAndBehind;
      const double t_face = 3.0 / std::abs(ray.x());
      if (towards_box && t_face < range && std::abs(t_face * ray.y()) < 1.0 && t_face * ray.z() < -0.4)
        range = t_face;
      pts.push_back(polarPoint(az, el, range, r));
    }
  return pts;
}

}  // namespace tread::test
