#include "tread/io/PointDatasets.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>

#include <gtest/gtest.h>

#include "TestData.hpp"
#include "tread/core/Limits.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

/// The file as float32 values, read here independently of the reader under test.
std::vector<float> rawFloats(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  const std::string b((std::istreambuf_iterator<char>(in)), {});
  std::vector<float> v(b.size() / 4);
  std::memcpy(v.data(), b.data(), v.size() * 4);
  return v;
}

std::string floatBytes(const std::vector<float>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * 4);
}

double elevationDeg(const Eigen::Vector3f& p) {
  return std::atan2(p.z(), std::hypot(p.x(), p.y())) * kRadToDeg;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

fs::path sharedKittiDir() {
  return test::sharedDataDir() / "semantickitti-00";
}
fs::path casiaDir() {
  return test::sharedDataDir() / "casia-curb-vlp16";
}

TEST(PointDatasets, KittiScansHoldFileSizeOver16PointsBitForBit) {
  TREAD_REQUIRE_SHARED_DATA("semantickitti-00");
  // Point counts of scans 000000-000005 (file size / 16).
  const std::map<std::string, size_t> counts = {{"000000", 124668}, {"000001", 124605}, {"000002", 124478},
                                                {"000003", 124167}, {"000004", 123969}, {"000005", 123924}};
  for (const auto& [stem, count] : counts) {
    const fs::path bin = sharedKittiDir() / "velodyne" / (stem + ".bin");
    auto f = readKittiScan(bin.string());
    ASSERT_TRUE(f) << f.status().message();
    EXPECT_EQ(f->path, bin.string());
    EXPECT_EQ(f->points.size(), fs::file_size(bin) / 16);
    EXPECT_EQ(f->points.size(), count) << stem;
    EXPECT_TRUE(f->labels.empty());
    const std::vector<float> raw = rawFloats(bin);
    ASSERT_EQ(raw.size(), 4 * f->points.size());
    double min_range = 1e9, max_range = 0.0;
    float min_rem = 1e9f, max_rem = -1e9f;
    for (size_t i = 0; i < f->points.size(); ++i) {
      const DatasetPoint& p = f->points[i];
      ASSERT_TRUE(p.xyz.allFinite() && std::isfinite(p.intensity)) << stem << " point " << i;
      ASSERT_EQ(p.xyz.x(), raw[4 * i]);
      ASSERT_EQ(p.xyz.y(), raw[4 * i + 1]);
      ASSERT_EQ(p.xyz.z(), raw[4 * i + 2]);
      ASSERT_EQ(p.intensity, raw[4 * i + 3]);
      ASSERT_EQ(p.ring, -1);  // KITTI files carry no ring
      min_range = std::min(min_range, static_cast<double>(p.xyz.norm()));
      max_range = std::max(max_range, static_cast<double>(p.xyz.norm()));
      min_rem = std::min(min_rem, p.intensity);
      max_rem = std::max(max_rem, p.intensity);
    }
    // Measured: remission 0..0.99, ranges 1.35..79.7 m in scan 0 (HDL-64E: 0.9..120 m).
    EXPECT_GE(min_rem, 0.0f);
    EXPECT_LE(max_rem, 1.0f);
    EXPECT_GT(max_rem, 0.9f);
    EXPECT_GT(min_range, 0.9);
    EXPECT_LT(max_range, 120.0);
    EXPECT_GT(max_range, 50.0);
  }
}

TEST(PointDatasets, SemanticKittiLabelsAreTheLower16Bits) {
  TREAD_REQUIRE_SHARED_DATA("semantickitti-00");
  auto f = readKittiScan((sharedKittiDir() / "velodyne/000000.bin").string());
  ASSERT_TRUE(f) << f.status().message();
  const fs::path label = sharedKittiDir() / "labels/000000.label";
  ASSERT_TRUE(readSemanticKittiLabels(label.string(), *f).isOk());
  ASSERT_EQ(f->labels.size(), f->points.size());
  std::map<int32_t, int> count;
  for (int32_t l : f->labels) ++count[l];
  // The class counts of scan 0 (data README); car points carry instance ids in the upper 16 bits.
  EXPECT_EQ(count[40], 34228);  // road
  EXPECT_EQ(count[70], 27123);  // vegetation
  EXPECT_EQ(count[48], 26360);  // sidewalk
  EXPECT_EQ(count[50], 18268);  // building
  EXPECT_EQ(count[10], 4234);   // car
  EXPECT_EQ(count[44], 3268);   // parking
  EXPECT_EQ(count[72], 2964);   // terrain
  for (const auto& [l, n] : count) EXPECT_TRUE(l >= 0 && l < 260) << "class " << l << " x " << n;
  // Road median z -1.82 m, sidewalk -1.65 m (README): labels line up with their points.
  std::vector<double> road, sidewalk;
  for (size_t i = 0; i < f->points.size(); ++i) {
    if (f->labels[i] == 40) road.push_back(f->points[i].xyz.z());
    if (f->labels[i] == 48) sidewalk.push_back(f->points[i].xyz.z());
  }
  EXPECT_NEAR(median(road), -1.815, 0.01);
  EXPECT_NEAR(median(sidewalk), -1.653, 0.01);

  // Scan 0's labels on scan 1: a count mismatch naming the label file.
  auto other = readKittiScan((sharedKittiDir() / "velodyne/000001.bin").string());
  ASSERT_TRUE(other);
  const Status s = readSemanticKittiLabels(label.string(), *other);
  EXPECT_EQ(s.code(), StatusCode::BadInput);
  EXPECT_NE(s.message().find(label.string()), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("124668 labels for 124605 points"), std::string::npos) << s.message();
}

TEST(PointDatasets, MalformedKittiFilesAreRefusedNamingTheFile) {
  test::TempDir tmp;
  const auto bin = tmp / "000000.bin";
  test::writeBytes(bin, floatBytes({1, 2, 3, 0.5f, 4, 5, 6, 0.25f}) + "x");  // two points and a stray byte
  auto f = readKittiScan(bin.string());
  ASSERT_FALSE(f);
  EXPECT_EQ(f.status().code(), StatusCode::BadInput);
  EXPECT_NE(f.status().message().find(bin.string()), std::string::npos);
  EXPECT_NE(f.status().message().find("33"), std::string::npos) << f.status().message();

  test::writeBytes(bin, floatBytes({1, 2, 3, 0.5f, 4, 5, 6, 0.25f}));
  f = readKittiScan(bin.string());
  ASSERT_TRUE(f) << f.status().message();
  ASSERT_EQ(f->points.size(), 2u);
  EXPECT_EQ(f->points[1].xyz, Eigen::Vector3f(4, 5, 6));
  EXPECT_EQ(f->points[1].intensity, 0.25f);
  const auto label = tmp / "000000.label";
  const uint32_t raw[2] = {(7u << 16) | 40u, 0xFFFF0000u | 252u};
  test::writeBytes(label, std::string(reinterpret_cast<const char*>(raw), 8));
  ASSERT_TRUE(readSemanticKittiLabels(label.string(), *f).isOk());
  EXPECT_EQ(f->labels, (std::vector<int32_t>{40, 252}));
  test::writeBytes(label, std::string(reinterpret_cast<const char*>(raw), 7));
  const Status s = readSemanticKittiLabels(label.string(), *f);
  EXPECT_EQ(s.code(), StatusCode::BadInput);
  EXPECT_NE(s.message().find(label.string()), std::string::npos);

  auto missing = readKittiScan((tmp / "nope.bin").string());
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.status().code(), StatusCode::NotFound);
  EXPECT_NE(missing.status().message().find("nope.bin"), std::string::npos);
}

TEST(PointDatasets, CasiaFramesCarryRings0To15GroupedAtTheirElevation) {
  TREAD_REQUIRE_SHARED_DATA("casia-curb-vlp16");
  int frames = 0;
  int min_ring_points = 1 << 30, max_ring_points = 0;
  for (const auto& e : fs::directory_iterator(casiaDir() / "frames")) {
    const fs::path bin = e.path();
    auto f = readCasiaFrame(bin.string());
    ASSERT_TRUE(f) << f.status().message();
    ++frames;
    ASSERT_EQ(f->points.size(), fs::file_size(bin) / 20);
    const std::vector<float> raw = rawFloats(bin);
    std::vector<int> per_ring(16, 0);
    std::vector<double> max_elevation_error(16, 0.0);
    int ring_changes = 0;
    for (size_t i = 0; i < f->points.size(); ++i) {
      const DatasetPoint& p = f->points[i];
      ASSERT_EQ(p.xyz.x(), raw[5 * i]);
      ASSERT_EQ(p.xyz.y(), raw[5 * i + 1]);
      ASSERT_EQ(p.xyz.z(), raw[5 * i + 2]);
      ASSERT_EQ(p.intensity, raw[5 * i + 3]);
      ASSERT_EQ(static_cast<float>(p.ring), raw[5 * i + 4]) << bin << " point " << i;
      ASSERT_TRUE(p.ring >= 0 && p.ring <= 15);
      ASSERT_TRUE(p.xyz.allFinite());
      ASSERT_TRUE(p.intensity >= 0.0f && p.intensity <= 255.0f);
      // Grouped by ring, rings in increasing order.
      if (i > 0) {
        ASSERT_GE(p.ring, f->points[i - 1].ring) << bin << " point " << i;
        ring_changes += p.ring != f->points[i - 1].ring;
      }
      ++per_ring[static_cast<size_t>(p.ring)];
      auto& err = max_elevation_error[static_cast<size_t>(p.ring)];
      err = std::max(err, std::abs(elevationDeg(p.xyz) - (-15.0 + 2.0 * p.ring)));
    }
    EXPECT_EQ(ring_changes, 15) << bin;
    for (int r = 0; r < 16; ++r) {
      // Ring r at -15 + 2r degrees (measured: within 1e-4 deg).
      EXPECT_LT(max_elevation_error[static_cast<size_t>(r)], 0.01) << bin << " ring " << r;
      min_ring_points = std::min(min_ring_points, per_ring[static_cast<size_t>(r)]);
      max_ring_points = std::max(max_ring_points, per_ring[static_cast<size_t>(r)]);
    }
  }
  EXPECT_EQ(frames, 73);
  // One revolution at 0.2 deg is 1,800 firings; measured 1,524 (ring 14) to 1,821 (ring 0) over 73 frames.
  EXPECT_GE(min_ring_points, 1450);
  EXPECT_LE(max_ring_points, 1850);
}

TEST(PointDatasets, CasiaLabelsSitOnRings0To6) {
  TREAD_REQUIRE_SHARED_DATA("casia-curb-vlp16");
  int road = 0, curb = 0, labelled_frames = 0;
  std::map<int32_t, int> first;
  for (const auto& e : fs::directory_iterator(casiaDir() / "labels")) {
    const fs::path label = e.path();
    const fs::path bin = casiaDir() / "frames" / (label.stem().string() + ".bin");
    auto f = readCasiaFrame(bin.string());
    ASSERT_TRUE(f) << f.status().message();
    ASSERT_TRUE(readCasiaLabels(label.string(), *f).isOk());
    ASSERT_EQ(f->labels.size(), f->points.size());
    ++labelled_frames;
    for (size_t i = 0; i < f->labels.size(); ++i) {
      const int32_t l = f->labels[i];
      ASSERT_TRUE(l >= -1 && l <= 2) << label << " point " << i << ": " << l;
      if (l >= 0) {
        EXPECT_LE(f->points[i].ring, 6) << label << " point " << i;
      }
      road += l == static_cast<int32_t>(CasiaLabel::Road);
      curb += l == static_cast<int32_t>(CasiaLabel::Curb);
      if (label.stem() == "1526096352654186") ++first[l];
    }
  }
  EXPECT_EQ(labelled_frames, 10);
  // Totals of the data README, and the first frame's counts.
  EXPECT_EQ(road, 2336);
  EXPECT_EQ(curb, 381);
  EXPECT_EQ(first[-1], 18397);
  EXPECT_EQ(first[0], 1740);
  EXPECT_EQ(first[1], 39);
  EXPECT_EQ(first[2], 7547);
}

TEST(PointDatasets, MalformedCasiaFilesAreRefusedNamingTheFileAndAFaultyRingIsCounted) {
  test::TempDir tmp;
  const auto bin = tmp / "1.bin";
  test::writeBytes(bin, floatBytes({1, 0, -0.5f, 10, 0, 2, 0, -0.5f, 20, 15}));
  auto f = readCasiaFrame(bin.string());
  ASSERT_TRUE(f) << f.status().message();
  ASSERT_EQ(f->points.size(), 2u);
  EXPECT_EQ(f->points[0].ring, 0);
  EXPECT_EQ(f->points[1].ring, 15);
  EXPECT_EQ(f->points[1].intensity, 20.0f);

  // A ring field that is no ring of a VLP-16 is a faulty point, not a refused frame: ring -1, counted.
  for (float ring : {16.0f, -1.0f, NAN, 1e20f, -INFINITY}) {
    test::writeBytes(bin, floatBytes({1, 0, -0.5f, 10, 3, 2, 0, -0.5f, 20, ring}));
    f = readCasiaFrame(bin.string());
    ASSERT_TRUE(f) << ring << ": " << f.status().message();
    ASSERT_EQ(f->points.size(), 2u);
    EXPECT_EQ(f->points[0].ring, 3);
    EXPECT_EQ(f->points[1].ring, -1) << ring;
    EXPECT_EQ(f->points[1].xyz.x(), 2.0f) << "the rest of the point is read";
    EXPECT_EQ(f->points_without_ring, 1) << ring;
  }
  test::writeBytes(bin, floatBytes({1, 0, -0.5f, 10, 3, 2, 0, -0.5f}));  // a partial point
  f = readCasiaFrame(bin.string());
  ASSERT_FALSE(f);
  EXPECT_EQ(f.status().code(), StatusCode::BadInput);
  EXPECT_NE(f.status().message().find(bin.string()), std::string::npos);

  test::writeBytes(bin, floatBytes({1, 0, -0.5f, 10, 3, 2, 0, -0.5f, 20, 4}));
  f = readCasiaFrame(bin.string());
  ASSERT_TRUE(f);
  const auto label = tmp / "1.label";
  test::writeBytes(label, std::string("\xff\x01", 2));
  ASSERT_TRUE(readCasiaLabels(label.string(), *f).isOk());
  EXPECT_EQ(f->labels, (std::vector<int32_t>{-1, 1}));
  test::writeBytes(label, std::string("\x00\x01\x02", 3));
  const Status s = readCasiaLabels(label.string(), *f);
  EXPECT_EQ(s.code(), StatusCode::BadInput);
  EXPECT_NE(s.message().find(label.string()), std::string::npos);
  EXPECT_NE(s.message().find("3 labels for 2 points"), std::string::npos) << s.message();
}

// More points than the documented bound (doc/formats.md, "Bounds") is refused on the file's size, before a
// byte is read: a sparse file holds the claim without using the disk.
TEST(PointDatasets, ACloudAboveThePointBoundIsRefusedBeforeReading) {
  test::TempDir tmp;
  const auto bin = tmp / "huge.bin";
  { std::ofstream(bin, std::ios::binary).put('\0'); }
  std::filesystem::resize_file(bin, static_cast<uintmax_t>(kMaxPointsPerCloud + 1) * 16);
  auto f = readKittiScan(bin.string());
  ASSERT_FALSE(f);
  EXPECT_EQ(f.status().code(), StatusCode::BadInput);
  EXPECT_NE(f.status().message().find(bin.string()), std::string::npos) << f.status().message();
  EXPECT_NE(f.status().message().find("accepted"), std::string::npos) << f.status().message();
}

}  // namespace
}  // namespace tread
