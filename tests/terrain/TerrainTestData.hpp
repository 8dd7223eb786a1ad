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

}  // namespace tread::test
