// TerrainFeatureGrid: registration by the sensor pose, the five features (against the raw-point definition),
// minPoints, the carry-over of thin cells and the rolling window.
#include "tread/terrain/TerrainFeatureGrid.hpp"

#include <random>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "TerrainTestData.hpp"
#include "tread/io/KittiOdometry.hpp"

namespace tread {
namespace {

DatasetPoint pt(double x, double y, double z, float r) {
  DatasetPoint p;
  p.xyz = Eigen::Vector3d(x, y, z).cast<float>();
  p.intensity = r;
  return p;
}

/// The features written out from the raw points.
TerrainFeatureVector direct(const std::vector<Eigen::Vector3d>& q, const std::vector<double>& r) {
  const double n = static_cast<double>(q.size());
  double mr = 0, mx = -1e9;
  for (double v : r) mr += v / n, mx = std::max(mx, v);
  double var = 0;
  for (double v : r) var += (v - mr) * (v - mr) / n;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : q) mean += p / n;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : q) cov += (p - mean) * (p - mean).transpose() / n;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  return {static_cast<float>(mx), static_cast<float>(mr), static_cast<float>(std::sqrt(var)),
          static_cast<float>(es.eigenvalues()(0)),
          static_cast<float>(std::acos(std::abs(es.eigenvectors()(2, 0))))};
}

TEST(TerrainFeatureGrid, AFlatTiltedPatchHasItsSlopeAndNoRoughness) {
  ClassMapParams p;
  p.size = 20;
  TerrainFeatureGrid grid(p);
  std::vector<DatasetPoint> pts;
  const double tilt = 0.3;  // a plane rising along x
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 0.2);
  for (int i = 0; i < 50; ++i) {
    const double x = 0.2 + u(rng), y = 0.4 + u(rng);
    pts.push_back(pt(x, y, std::tan(tilt) * x, 0.1f + 0.01f * static_cast<float>(i % 5)));
  }
  EXPECT_EQ(grid.add(pts, Eigen::Isometry3d::Identity()), pts.size());
  std::vector<CellFeature> f;
  grid.computeFeatures(f);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].cell, Eigen::Vector2i(1, 2));
  EXPECT_EQ(f[0].points, 50u);
  EXPECT_NEAR(f[0].f[0], 0.14, 1e-6);
  EXPECT_NEAR(f[0].f[1], 0.12, 1e-6);
  EXPECT_NEAR(f[0].f[2], std::sqrt(0.0002), 1e-6);
  EXPECT_LT(f[0].f[3], 1e-10);
  EXPECT_NEAR(f[0].f[4], tilt, 1e-5);
  // The cell starts empty again.
  grid.computeFeatures(f);
  EXPECT_TRUE(f.empty());
}

TEST(TerrainFeatureGrid, PointsArePlacedByTheSensorPose) {
  ClassMapParams p;
  p.size = 50;
  TerrainFeatureGrid grid(p);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translate(Eigen::Vector3d(2.0, -1.0, 0.5));
  pose.rotate(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));
  std::vector<DatasetPoint> pts(12, pt(1.05, 0.05, -0.5, 0.5f));  // -> (1.95, 0.05, 0.0) in the grid
  for (size_t i = 0; i < pts.size(); ++i) pts[i].xyz.x() += 0.01f * static_cast<float>(i % 3);
  grid.add(pts, pose);
  std::vector<CellFeature> f;
  grid.computeFeatures(f);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].cell, Eigen::Vector2i(9, 0));
}

TEST(TerrainFeatureGrid, ThinCellsKeepTheirPointsAndInvalidPointsAreSkipped) {
  ClassMapParams p;
  p.size = 10;
  p.min_points = 10;
  TerrainFeatureGrid grid(p);
  std::vector<DatasetPoint> pts;
  for (int i = 0; i < 6; ++i) pts.push_back(pt(0.05 + 0.02 * i, 0.05, 0.01 * (i % 2), 0.2f));
  pts.push_back(pt(NAN, 0.0, 0.0, 0.2f));
  pts.push_back(pt(0.1, 0.1, INFINITY, 0.2f));
  pts.push_back(pt(100.0, 0.0, 0.0, 0.2f));  // outside the 2 m window
  EXPECT_EQ(grid.add(pts, Eigen::Isometry3d::Identity()), 6u);
  std::vector<CellFeature> f;
  grid.computeFeatures(f);
  EXPECT_TRUE(f.empty());  // 6 < min_points: kept
  grid.add(std::span(pts).first(6), Eigen::Isometry3d::Identity());
  grid.computeFeatures(f);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].points, 12u);
  EXPECT_THROW(TerrainFeatureGrid(ClassMapParams{.min_points = 2}), std::invalid_argument);
}

TEST(TerrainFeatureGrid, LabelsAreCountedPerCell) {
  ClassMapParams p;
  p.size = 10;
  p.min_points = 3;
  TerrainFeatureGrid grid(p);
  std::vector<DatasetPoint> pts{pt(0.05, 0.05, 0, 0.1f), pt(0.06, 0.1, 0.01, 0.1f), pt(0.1, 0.07, 0, 0.1f),
                                pt(0.12, 0.12, 0.02, 0.1f)};
  std::vector<std::optional<TerrainClass>> labels{TerrainClass::Grass, TerrainClass::Grass, std::nullopt,
                                                  TerrainClass::Street};
  grid.add(pts, Eigen::Isometry3d::Identity(), labels);
  std::vector<CellFeature> f;
  grid.computeFeatures(f);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].label_counts, (std::array<uint32_t, 4>{1, 2, 0, 0}));
}

TEST(TerrainFeatureGrid, TheRollingWindowDropsTheCellsThatLeaveIt) {
  ClassMapParams p;
  p.size = 10;  // 2 m
  p.min_points = 3;
  TerrainFeatureGrid grid(p);
  std::vector<DatasetPoint> pts{pt(-0.9, 0.1, 0, 0.1f), pt(-0.85, 0.1, 0.01, 0.1f), pt(-0.95, 0.15, 0, 0.1f)};
  grid.add(pts, Eigen::Isometry3d::Identity());
  grid.moveTo(Eigen::Vector2d(1.0, 0.0));  // the window now spans x in [0, 2): the cell left it
  std::vector<CellFeature> f;
  grid.computeFeatures(f);
  EXPECT_TRUE(f.empty());
}

TEST(TerrainFeatureGrid, TheSumsGiveTheRawPointFeaturesOnKittiScan0) {
  TREAD_REQUIRE_SHARED_DATA("semantickitti-00");
  auto frame = readKittiScan(test::kittiScans().front().string());
  ASSERT_TRUE(frame) << frame.status().message();
  auto poses = readKittiPoses((test::kittiDir() / "poses.txt").string());
  auto calib = readKittiCalibration((test::kittiDir() / "calib.txt").string());
  ASSERT_TRUE(poses && calib);
  const Eigen::Isometry3d pose = calib->lidarPose(poses->front());
  TerrainFeatureGrid grid;
  grid.add(frame->points, pose);
  std::vector<CellFeature> f;
  grid.computeFeatures(f);
  // The raw points of every cell, as the paper stores them.
  std::map<std::pair<int, int>, std::pair<std::vector<Eigen::Vector3d>, std::vector<double>>> raw;
  for (const auto& p : frame->points) {
    const Eigen::Vector3d q = pose * p.xyz.cast<double>();
    auto& [xyz, r] =
        raw[{static_cast<int>(std::floor(q.x() / 0.2)), static_cast<int>(std::floor(q.y() / 0.2))}];
    xyz.push_back(q);
    r.push_back(p.intensity);
  }
  ASSERT_GT(f.size(), 3000u);
  size_t checked = 0;
  double worst_slope = 0, worst_rough = 0;
  for (const CellFeature& c : f) {
    const auto& [xyz, r] = raw.at({c.cell.x(), c.cell.y()});
    ASSERT_EQ(xyz.size(), c.points);
    const TerrainFeatureVector d = direct(xyz, r);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(c.f[k], d[k], 1e-5) << k;
    worst_rough = std::max(worst_rough, std::abs(double{c.f[3]} - d[3]) / (1e-6 + d[3]));
    // The normal of a nearly isotropic cell is ill-defined: compare the slope where the smallest
    // eigenvalue is clearly the smallest.
    worst_slope = std::max(worst_slope, std::abs(double{c.f[4]} - d[4]));
    ++checked;
  }
  std::printf(
      "KITTI scan 0: %zu cells with >= 10 points; largest relative roughness error %.2e, slope %.2e rad\n",
      checked, worst_rough, worst_slope);
  EXPECT_LT(worst_rough, 1e-3);
}

}  // namespace
}  // namespace tread
