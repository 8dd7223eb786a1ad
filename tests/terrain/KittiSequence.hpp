#pragma once
/// @file KittiSequence.hpp
/// The shared SemanticKITTI sequence (../shared/data/semantickitti-00) for the terrain-map tests: every scan
/// with its lidar pose (poses.txt, calib.txt) and, where labelled, its labels and terrain classes; and the
/// per-point obstacle scores against data/label_maps/semantickitti.yaml's classes.

#include <gtest/gtest.h>

#include "TerrainTestData.hpp"
#include "tread/io/KittiOdometry.hpp"
#include "tread/terrain/TerrainLabelMap.hpp"

namespace tread::test {

struct KittiScanData {
  DatasetFrame frame;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< lidar pose in the lidar frame of scan 0
  double stamp_s = 0.0;
  std::vector<std::optional<TerrainClass>> terrain;  ///< per point, empty when unlabelled
};

inline std::vector<KittiScanData> readKittiSequence() {
  std::vector<KittiScanData> out;
  auto poses = readKittiPoses((kittiDir() / "poses.txt").string());
  auto calib = readKittiCalibration((kittiDir() / "calib.txt").string());
  EXPECT_TRUE(poses && calib);
  if (!poses || !calib) return out;
  const auto scans = kittiScans();
  for (size_t k = 0; k < scans.size(); ++k) {
    KittiScanData s;
    auto frame = readKittiScan(scans[k].string());
    EXPECT_TRUE(frame) << frame.status().message();
    if (!frame) return {};
    s.frame = std::move(*frame);
    const auto label = kittiDir() / "labels" / (scans[k].stem().string() + ".label");
    if (std::filesystem::exists(label)) {
      EXPECT_TRUE(readSemanticKittiLabels(label.string(), s.frame));
      auto t = TerrainLabelMap::semanticKitti().classesOf(s.frame.labels, label.string());
      EXPECT_TRUE(t);
      if (t) s.terrain = std::move(*t);
    }
    s.pose = calib->lidarPose((*poses)[k]);
    s.stamp_s = 0.1 * static_cast<double>(k);
    out.push_back(std::move(s));
  }
  return out;
}

/// Truth of data/label_maps/semantickitti.yaml: 0 ground (40, 44, 48, 60, 72), -1 ignored (0, 1, 49),
/// 1 obstacle (every other class).
inline int obstacleTruth(int32_t label) {
  const int32_t id = label & 0xFFFF;
  if (id == 0 || id == 1 || id == 49) return -1;
  return id == 40 || id == 44 || id == 48 || id == 60 || id == 72 ? 0 : 1;
}

/// Per-point obstacle scores (obstacle = positive), over the points with a known prediction.
struct ObstacleScore {
  int64_t tp = 0, fp = 0, fn = 0, tn = 0, unknown = 0;
  void add(int truth, int predicted) {  // predicted: 1 obstacle, 0 ground, -1 unknown
    if (truth < 0) return;
    if (predicted < 0) {
      ++unknown;
      return;
    }
    (truth ? (predicted ? tp : fn) : (predicted ? fp : tn)) += 1;
  }
  double precision() const { return static_cast<double>(tp) / static_cast<double>(tp + fp); }
  double recall() const { return static_cast<double>(tp) / static_cast<double>(tp + fn); }
  double f1() const { return 2 * precision() * recall() / (precision() + recall()); }
  double groundRecall() const { return static_cast<double>(tn) / static_cast<double>(tn + fp); }
  double coverage() const {
    return static_cast<double>(tp + fp + fn + tn) / static_cast<double>(tp + fp + fn + tn + unknown);
  }
};

}  // namespace tread::test
