#include "tread/eval/DatasetScanLines.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <unordered_map>

#include <gtest/gtest.h>

#include "TestData.hpp"
#include "tread/io/PointDatasets.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

constexpr double kPi = std::numbers::pi;
constexpr double kRadToDeg = 180.0 / kPi;

fs::path kittiDir() {
  return test::sharedDataDir() / "semantickitti-00";
}
fs::path casiaDir() {
  return test::sharedDataDir() / "casia-curb-vlp16";
}

double elevationDeg(const Eigen::Vector3f& p) {
  return std::atan2(p.z(), std::hypot(p.x(), p.y())) * kRadToDeg;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

/// Exact bits of a point, to find a binned point among the frame's raw points.
std::string key(const Eigen::Vector3f& p) {
  return std::string(reinterpret_cast<const char*>(p.data()), 12);
}

int validCount(const DatasetScanLine& l) {
  return static_cast<int>(std::count(l.valid.begin(), l.valid.end(), 1));
}

/// Checks what every scan line of any dataset must hold: sizes equal to the grid, valid exactly where the
/// point is finite, each point in the bin of its azimuth.
void checkLineShapes(const DatasetScanLines& ds, const std::vector<DatasetScanLine>& lines) {
  const int n = ds.grid().beamCount();
  const double half_bin = 0.5 * std::abs(ds.grid().angles()[1] - ds.grid().angles()[0]) + 1e-6;
  ASSERT_EQ(static_cast<int>(lines.size()), ds.ringCount());
  for (int r = 0; r < ds.ringCount(); ++r) {
    const auto& l = lines[static_cast<size_t>(r)];
    EXPECT_EQ(l.ring, r);
    ASSERT_EQ(static_cast<int>(l.point.size()), n);
    ASSERT_EQ(static_cast<int>(l.valid.size()), n);
    ASSERT_EQ(static_cast<int>(l.label.size()), n);
    for (int i = 0; i < n; ++i) {
      const auto b = static_cast<size_t>(i);
      ASSERT_EQ(l.valid[b] == 1, l.point[b].allFinite()) << "ring " << r << " bin " << i;
      if (!l.valid[b]) {
        EXPECT_EQ(l.label[b], DatasetScanLine::kNoLabel);
        continue;
      }
      const double az = std::atan2(l.point[b].y(), l.point[b].x());
      ASSERT_LE(std::abs(std::remainder(az - ds.grid().angles()[b], 2 * kPi)), half_bin)
          << "ring " << r << " bin " << i;
    }
  }
}

TEST(DatasetScanLines, CasiaFolderGivesSevenLinesPerFrameWithUniqueStamps) {
  TREAD_REQUIRE_SHARED_DATA("casia-curb-vlp16");
  auto ds = DatasetScanLines::open(casiaDir().string(), "casia");
  ASSERT_TRUE(ds) << ds.status().message();
  EXPECT_EQ(ds->kind(), "casia");
  EXPECT_EQ(ds->ringCount(), 7);
  EXPECT_EQ(ds->grid().beamCount(), 3600);
  ASSERT_EQ(ds->frames().size(), 73u);
  int labelled = 0;
  for (size_t k = 0; k < ds->frames().size(); ++k) {
    const auto& f = ds->frames()[k];
    // The stamp is the file name in microseconds; frames in time order at about 10 Hz.
    EXPECT_EQ(f.stamp_ns, std::stoll(fs::path(f.bin).stem().string()) * 1000);
    if (k > 0) {
      const int64_t dt = f.stamp_ns - ds->frames()[k - 1].stamp_ns;
      EXPECT_TRUE(dt > 95'000'000 && dt < 105'000'000) << "frame " << k << ": " << dt << " ns";
    }
    labelled += !f.label.empty();
    if (!f.label.empty()) {
      EXPECT_EQ(fs::path(f.label).stem(), fs::path(f.bin).stem());
    }
  }
  EXPECT_EQ(labelled, 10);
  EXPECT_EQ(ds->frames().front().stamp_ns, 1526096352654186000LL);

  std::set<int64_t> stamps;
  size_t lines_read = 0;
  for (size_t k = 0; k < ds->frames().size(); ++k) {
    auto lines = ds->read(k, false);
    ASSERT_TRUE(lines) << lines.status().message();
    ASSERT_EQ(lines->size(), 7u);
    for (int r = 0; r < 7; ++r) {
      const auto& l = (*lines)[static_cast<size_t>(r)];
      EXPECT_EQ(l.stamp_ns, ds->frames()[k].stamp_ns + r);
      stamps.insert(l.stamp_ns);
      // ~1,750-1,820 points per ring on 3,600 bins of 0.1 deg: about every other bin holds a point.
      EXPECT_GT(validCount(l), 1200) << "frame " << k << " ring " << r;
      for (size_t i = 0; i < l.label.size(); ++i) ASSERT_EQ(l.label[i], DatasetScanLine::kNoLabel);
    }
    ++lines_read;
    if (k == 0) checkLineShapes(*ds, *lines);
  }
  EXPECT_EQ(stamps.size(), 73u * 7u);
  EXPECT_EQ(lines_read, 73u);
}

TEST(DatasetScanLines, CasiaLinesHoldTheirRingsPointsAndLabels) {
  TREAD_REQUIRE_SHARED_DATA("casia-curb-vlp16");
  auto ds = DatasetScanLines::open(casiaDir().string(), "casia");
  ASSERT_TRUE(ds) << ds.status().message();
  int road_bins = 0, curb_bins = 0, road_points = 0, curb_points = 0, road_lost = 0, curb_lost = 0;
  for (size_t k = 0; k < ds->frames().size(); ++k) {
    const auto& f = ds->frames()[k];
    if (f.label.empty()) continue;
    auto lines = ds->read(k, true);
    ASSERT_TRUE(lines) << lines.status().message();
    auto raw = readCasiaFrame(f.bin);
    ASSERT_TRUE(raw);
    ASSERT_TRUE(readCasiaLabels(f.label, *raw).isOk());
    // xyz -> (ring, label). A few points repeat exactly (5 pairs in frame 0, on the vehicle itself), one pair
    // with two labels: those are left out of the comparison.
    std::unordered_map<std::string, std::pair<int, int32_t>> by_xyz;
    std::set<std::string> ambiguous;
    for (size_t i = 0; i < raw->points.size(); ++i) {
      const std::pair<int, int32_t> v{raw->points[i].ring, raw->labels[i]};
      const auto [it, fresh] = by_xyz.emplace(key(raw->points[i].xyz), v);
      if (!fresh && it->second != v) ambiguous.insert(it->first);
      if (raw->points[i].ring < 7) {
        road_points += raw->labels[i] == 0;
        curb_points += raw->labels[i] == 1;
      }
    }
    for (int r = 0; r < 7; ++r) {
      const auto& l = (*lines)[static_cast<size_t>(r)];
      for (size_t b = 0; b < l.point.size(); ++b) {
        if (!l.valid[b] || ambiguous.count(key(l.point[b]))) continue;
        // Every binned point is a point of this ring, carrying that point's own label.
        auto it = by_xyz.find(key(l.point[b]));
        ASSERT_NE(it, by_xyz.end()) << "frame " << k << " ring " << r << " bin " << b;
        EXPECT_EQ(it->second.first, r);
        EXPECT_EQ(l.label[b], it->second.second) << "frame " << k << " ring " << r << " bin " << b;
        EXPECT_NEAR(elevationDeg(l.point[b]), -15.0 + 2.0 * r, 0.01);
        road_bins += l.label[b] == 0;
        curb_bins += l.label[b] == 1;
      }
      road_lost += static_cast<int>(std::count(l.lost_label.begin(), l.lost_label.end(), 0));
      curb_lost += static_cast<int>(std::count(l.lost_label.begin(), l.lost_label.end(), 1));
    }
  }
  // All 2,336 road and 381 curb points are on rings 0-6, and on the 0.1 deg bins each keeps a bin of its own
  // (on 0.2 deg bins 42 road and 8 curb points lost theirs to a point nearer the bin's centre).
  EXPECT_EQ(road_points, 2336);
  EXPECT_EQ(curb_points, 381);
  EXPECT_EQ(road_bins, road_points);
  EXPECT_EQ(curb_bins, curb_points);
  // Every labelled point is in a bin or among its line's lost points: none goes unscored unseen. (Exact for
  // road and curb: the repeated points above are all on the vehicle.)
  EXPECT_EQ(road_bins + road_lost, road_points);
  EXPECT_EQ(curb_bins + curb_lost, curb_points);
  std::printf("CASIA labelled bins: road %d of %d points, curb %d of %d\n", road_bins, road_points, curb_bins,
              curb_points);
}

TEST(DatasetScanLines, SemanticKittiFolderGives64LinesPerFrameStampedByTimes) {
  TREAD_REQUIRE_SHARED_DATA("semantickitti-00");
  auto ds = DatasetScanLines::open(kittiDir().string(), "semantickitti");
  ASSERT_TRUE(ds) << ds.status().message();
  EXPECT_EQ(ds->ringCount(), 64);
  EXPECT_EQ(ds->grid().beamCount(), 2083);
  ASSERT_EQ(ds->frames().size(), 6u);
  // times.txt: 0, 0.1037359, 0.2073381, ... seconds.
  const int64_t want[6] = {0, 103735900, 207338100, 311075200, 414691700, 518430200};
  std::set<int64_t> stamps;
  for (size_t k = 0; k < 6; ++k) {
    EXPECT_EQ(ds->frames()[k].stamp_ns, want[k]) << k;
    EXPECT_EQ(ds->frames()[k].label.empty(), k != 0) << k;  // labels for scan 0 only
    auto lines = ds->read(k, true);
    ASSERT_TRUE(lines) << lines.status().message();
    ASSERT_EQ(lines->size(), 64u);
    for (const auto& l : *lines) stamps.insert(l.stamp_ns);
    if (k == 0) checkLineShapes(*ds, *lines);
  }
  EXPECT_EQ(stamps.size(), 6u * 64u);
}

TEST(DatasetScanLines, SemanticKittiLabelsStayWithTheirPoints) {
  TREAD_REQUIRE_SHARED_DATA("semantickitti-00");
  auto ds = DatasetScanLines::open(kittiDir().string(), "semantickitti");
  ASSERT_TRUE(ds) << ds.status().message();
  auto lines = ds->read(0, true);
  ASSERT_TRUE(lines) << lines.status().message();
  auto raw = readKittiScan(ds->frames()[0].bin);
  ASSERT_TRUE(raw);
  ASSERT_TRUE(readSemanticKittiLabels(ds->frames()[0].label, *raw).isOk());
  std::unordered_map<std::string, int32_t> label_of;
  std::set<std::string> ambiguous;
  for (size_t i = 0; i < raw->points.size(); ++i) {
    const auto [it, fresh] = label_of.emplace(key(raw->points[i].xyz), raw->labels[i]);
    if (!fresh && it->second != raw->labels[i]) ambiguous.insert(it->first);
  }
  int checked = 0, road = 0;
  for (const auto& l : *lines)
    for (size_t b = 0; b < l.point.size(); ++b) {
      if (!l.valid[b] || ambiguous.count(key(l.point[b]))) continue;
      auto it = label_of.find(key(l.point[b]));
      ASSERT_NE(it, label_of.end());
      ASSERT_EQ(l.label[b], it->second) << "ring " << l.ring << " bin " << b;
      ++checked;
      road += l.label[b] == 40;
    }
  // Most of the 124,668 points land in a bin of their own (measured below); road keeps its share.
  std::printf("KITTI scan 0: %d labelled bins checked, %d road\n", checked, road);
  EXPECT_GT(checked, 100000);
  EXPECT_GT(road, 34228 * 8 / 10);
  // Without labels requested, none are read.
  auto plain = ds->read(0, false);
  ASSERT_TRUE(plain);
  for (const auto& l : *plain)
    for (int32_t v : l.label) ASSERT_EQ(v, DatasetScanLine::kNoLabel);
}

/// Ring recovery of the KITTI files (no ring field): followed through DatasetScanLines::read by finding each
/// binned point among the file's points.
TEST(DatasetScanLines, SemanticKittiRingsAreRecoveredFromFiringOrder) {
  TREAD_REQUIRE_SHARED_DATA("semantickitti-00");
  auto ds = DatasetScanLines::open(kittiDir().string(), "semantickitti");
  ASSERT_TRUE(ds) << ds.status().message();
  for (size_t k = 0; k < ds->frames().size(); ++k) {
    SCOPED_TRACE("scan " + std::to_string(k));
    auto lines = ds->read(k, false);
    ASSERT_TRUE(lines) << lines.status().message();
    auto raw = readKittiScan(ds->frames()[k].bin);
    ASSERT_TRUE(raw);
    const size_t n = raw->points.size();
    std::unordered_map<std::string, int> ring_of_xyz;
    std::vector<double> median_elevation(64);
    for (int r = 0; r < 64; ++r) {
      const auto& l = (*lines)[static_cast<size_t>(r)];
      std::vector<double> el;
      for (size_t b = 0; b < l.point.size(); ++b)
        if (l.valid[b]) {
          el.push_back(elevationDeg(l.point[b]));
          ring_of_xyz[key(l.point[b])] = r;
        }
      // Every ring exists: a missed ring end would leave the last lines empty.
      ASSERT_GT(el.size(), 900u) << "ring " << r;
      median_elevation[static_cast<size_t>(r)] = median(el);
    }
    // Rings in order of elevation, top (+2.6 deg) to bottom (-23.7 deg), medians 0.2-0.7 deg apart. Seen from
    // the sensor origin a ring is no thin cone (its elevation wanders by 0.4-1.3 deg with range and azimuth:
    // the lasers sit off the axis), so elevation alone could not tell neighbours apart; but at one azimuth
    // (the same bin) the upper ring's point is the higher one: measured in 0.90-0.96 of the shared bins of
    // the worst pair per scan, where a swapped or merged pair gives 0.5 or less.
    EXPECT_NEAR(median_elevation[0], 2.57, 0.3);
    EXPECT_NEAR(median_elevation[63], -23.74, 0.3);
    double worst_order = 1.0;
    for (int r = 1; r < 64; ++r) {
      EXPECT_LT(median_elevation[static_cast<size_t>(r)], median_elevation[static_cast<size_t>(r) - 1] - 0.15)
          << "ring " << r;
      const auto& up = (*lines)[static_cast<size_t>(r) - 1];
      const auto& down = (*lines)[static_cast<size_t>(r)];
      int both = 0, ordered = 0;
      for (size_t b = 0; b < up.point.size(); ++b) {
        if (!up.valid[b] || !down.valid[b]) continue;
        ++both;
        ordered += elevationDeg(up.point[b]) > elevationDeg(down.point[b]);
      }
      ASSERT_GT(both, 500) << "ring " << r;
      const double fraction = static_cast<double>(ordered) / both;
      worst_order = std::min(worst_order, fraction);
      EXPECT_GT(fraction, 0.8) << "rings " << r - 1 << " and " << r;
    }

    // In file order, the rings of the binned points never step back (rings are contiguous runs of the
    // file), each run is one counter-clockwise turn: few backward azimuth steps, about 2 pi swept.
    std::vector<size_t> first(64, n), last(64, 0);
    std::vector<int> backward(64, 0), steps(64, 0);
    std::vector<double> swept(64, 0.0), prev_az(64, NAN);
    int prev_ring = 0, ring_inversions = 0;
    for (size_t i = 0; i < n; ++i) {
      auto it = ring_of_xyz.find(key(raw->points[i].xyz));
      if (it == ring_of_xyz.end()) continue;
      const int r = it->second;
      const auto rr = static_cast<size_t>(r);
      ring_inversions += r < prev_ring;
      prev_ring = r;
      first[rr] = std::min(first[rr], i);
      last[rr] = std::max(last[rr], i);
      const double az = std::atan2(raw->points[i].xyz.y(), raw->points[i].xyz.x());
      if (!std::isnan(prev_az[rr])) {
        const double d = std::remainder(az - prev_az[rr], 2 * kPi);
        ++steps[rr];
        backward[rr] += d < 0.0;
        swept[rr] += d;
      }
      prev_az[rr] = az;
    }
    EXPECT_EQ(ring_inversions, 0);
    size_t covered = 0;
    for (int r = 0; r < 64; ++r) {
      const auto rr = static_cast<size_t>(r);
      const size_t run = last[rr] - first[rr] + 1;
      covered += run;
      // One turn of one laser: at most 2,083 firings (0.1728 deg), fewer where nothing returns; measured
      // 1,126 (ring 63, which misses 40 deg ahead) to 2,159 over the six scans.
      EXPECT_GE(run, 1000u) << "ring " << r;
      EXPECT_LE(run, 2200u) << "ring " << r;
      if (r > 0) {
        EXPECT_GT(first[rr], last[rr - 1]) << "ring " << r;
      }
      EXPECT_LT(backward[rr], steps[rr] / 50) << "ring " << r << ": " << backward[rr] << " of " << steps[rr];
      EXPECT_GT(swept[rr], 5.3) << "ring " << r;  // ring 63: 2 pi less the 0.7 rad gap ahead
      EXPECT_LT(swept[rr], 2 * kPi + 0.1) << "ring " << r;
    }
    // The 64 runs cover the file but for the few points before/after the first/last binned ones.
    EXPECT_GT(covered, n * 99 / 100);
    EXPECT_LE(covered, n);
    if (k == 0) {
      std::printf("KITTI scan 0 rings: elevation %.2f .. %.2f deg, runs", median_elevation[0],
                  median_elevation[63]);
      for (int r = 0; r < 64; r += 9)
        std::printf(" r%d=%zu", r, last[static_cast<size_t>(r)] - first[static_cast<size_t>(r)] + 1);
      std::printf(", upper ring higher in at least %.3f of shared bins\n", worst_order);
    }
  }
}

/// Writes a KITTI-like scan: `rings` turns, ring r at elevation 2 - 0.4 r deg, each firing `firings`
/// azimuths counter-clockwise from 0, keeping those `keep(r, azimuth)` accepts (no return otherwise).
template <typename Keep>
void writeSyntheticKittiScan(const fs::path& bin, int rings, int firings, Keep keep) {
  std::vector<float> v;
  for (int r = 0; r < rings; ++r) {
    const double el = (2.0 - 0.4 * r) / kRadToDeg;
    for (int i = 0; i < firings; ++i) {
      double az = 2 * kPi * (i + 0.5) / firings;
      if (az > kPi) az -= 2 * kPi;
      if (!keep(r, az)) continue;
      const double range = 20.0;
      v.insert(v.end(), {static_cast<float>(range * std::cos(el) * std::cos(az)),
                         static_cast<float>(range * std::cos(el) * std::sin(az)),
                         static_cast<float>(range * std::sin(el)), 0.5f});
    }
  }
  std::ofstream out(bin, std::ios::binary);
  out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * 4));
}

/// Median elevation of each line's points, or NaN for an empty line.
std::vector<double> lineElevations(const std::vector<DatasetScanLine>& lines) {
  std::vector<double> out;
  for (const auto& l : lines) {
    std::vector<double> el;
    for (size_t b = 0; b < l.point.size(); ++b)
      if (l.valid[b]) el.push_back(elevationDeg(l.point[b]));
    out.push_back(median(el));
  }
  return out;
}

TEST(DatasetScanLines, SparseKittiRingsStayRingsOfTheirOwn) {
  // Upper rings looking at open sky return a fraction of their firings, and a ring can return nothing behind
  // the car; each is still one turn of its own laser.
  test::TempDir tmp;
  fs::create_directories(tmp / "velodyne");
  writeSyntheticKittiScan(tmp / "velodyne/000000.bin", 64, 2000, [](int r, double az) {
    if (r < 8) return std::abs(az) < 1.2;     // sky: returns only within 70 deg ahead
    if (r < 12) return std::abs(az) < 2.0;    // nothing behind the car
    if (r >= 60) return std::abs(az) > 0.35;  // the lowest rings miss 40 deg ahead
    return true;
  });
  auto ds = DatasetScanLines::open(tmp.path().string(), "semantickitti");
  ASSERT_TRUE(ds) << ds.status().message();
  EXPECT_EQ(ds->frames()[0].stamp_ns, 0);
  auto lines = ds->read(0, false);
  ASSERT_TRUE(lines) << lines.status().message();
  const std::vector<double> el = lineElevations(*lines);
  for (int r = 0; r < 64; ++r) EXPECT_NEAR(el[static_cast<size_t>(r)], 2.0 - 0.4 * r, 0.01) << "ring " << r;
}

TEST(DatasetScanLines, KittiWithoutTimesIsStampedAtTenHertz) {
  test::TempDir tmp;
  fs::create_directories(tmp / "velodyne");
  for (const char* name : {"000000.bin", "000001.bin", "000007.bin"})
    writeSyntheticKittiScan(tmp / "velodyne" / name, 64, 2000, [](int, double) { return true; });
  auto ds = DatasetScanLines::open(tmp.path().string(), "semantickitti");
  ASSERT_TRUE(ds) << ds.status().message();
  ASSERT_EQ(ds->frames().size(), 3u);
  EXPECT_EQ(ds->frames()[1].stamp_ns, 100'000'000);
  EXPECT_EQ(ds->frames()[2].stamp_ns, 700'000'000);
  EXPECT_TRUE(ds->frames()[2].label.empty());
  auto lines = ds->read(2, true);
  ASSERT_TRUE(lines) << lines.status().message();
  const std::vector<double> el = lineElevations(*lines);
  for (int r = 0; r < 64; ++r) EXPECT_NEAR(el[static_cast<size_t>(r)], 2.0 - 0.4 * r, 0.01) << "ring " << r;
  EXPECT_EQ((*lines)[5].stamp_ns, 700'000'005);
}

TEST(DatasetScanLines, AFolderWithoutFramesIsBadInputNamingIt) {
  test::TempDir tmp;
  for (const char* kind : {"casia", "semantickitti"}) {
    auto ds = DatasetScanLines::open(tmp.path().string(), kind);
    ASSERT_FALSE(ds) << kind;
    EXPECT_EQ(ds.status().code(), StatusCode::BadInput) << kind;
    EXPECT_NE(ds.status().message().find(tmp.path().string()), std::string::npos) << ds.status().message();
  }
  // Subfolders present but holding no .bin file.
  fs::create_directories(tmp / "frames");
  fs::create_directories(tmp / "velodyne");
  std::ofstream(tmp / "frames" / "readme.txt") << "x";
  EXPECT_EQ(DatasetScanLines::open(tmp.path().string(), "casia").status().code(), StatusCode::BadInput);
  EXPECT_EQ(DatasetScanLines::open(tmp.path().string(), "semantickitti").status().code(),
            StatusCode::BadInput);
  // A folder that does not exist at all.
  const auto missing = (tmp / "nope").string();
  auto ds = DatasetScanLines::open(missing, "casia");
  ASSERT_FALSE(ds);
  EXPECT_EQ(ds.status().code(), StatusCode::BadInput);
  EXPECT_NE(ds.status().message().find(missing), std::string::npos);
  // An unknown kind.
  ds = DatasetScanLines::open(tmp.path().string(), "nuscenes");
  ASSERT_FALSE(ds);
  EXPECT_EQ(ds.status().code(), StatusCode::BadInput);
  EXPECT_NE(ds.status().message().find("nuscenes"), std::string::npos);
}

/// Writes a CASIA frame (x, y, z, intensity, ring as float32) and, when `labels` is not empty, its labels.
void writeCasiaFrame(const fs::path& dir, const std::string& stem,
                     const std::vector<Eigen::Vector4f>& xyz_ring, const std::vector<int8_t>& labels) {
  fs::create_directories(dir / "frames");
  std::ofstream bin(dir / "frames" / (stem + ".bin"), std::ios::binary);
  for (const auto& p : xyz_ring) {
    const float rec[5] = {p.x(), p.y(), p.z(), 10.0f, p.w()};
    bin.write(reinterpret_cast<const char*>(rec), sizeof rec);
  }
  if (labels.empty()) return;
  fs::create_directories(dir / "labels");
  std::ofstream lab(dir / "labels" / (stem + ".label"), std::ios::binary);
  lab.write(reinterpret_cast<const char*>(labels.data()), static_cast<std::streamsize>(labels.size()));
}

TEST(DatasetScanLines, LabelledPointsThatNoBinCarriesAreKeptAsLostAndFarPointsAreNoReturn) {
  test::TempDir tmp;
  const float y_in_bin = 0.0002f;  // 5 m ahead: 0.002 deg apart, one 0.1 deg bin
  writeCasiaFrame(tmp.path(), "1000",
                  {{5.0f, 0.0f, -0.7f, 0.0f},      // ring 0, bin centre: keeps the bin
                   {5.0f, y_in_bin, -0.7f, 0.0f},  // same bin, farther from its centre: lost
                   {0.0f, 0.0f, 0.0f, 1.0f},       // at the origin: no return
                   {1e8f, 1e8f, 1e8f, 2.0f},       // beyond range_max: no return
                   {NAN, 0.0f, 0.0f, 3.0f},        // not finite
                   {0.0f, 4.0f, -0.7f, 3.0f},      // an ordinary point on ring 3
                   {0.0f, -4.0f, -0.7f, 9.0f}},    // ring 9: not a scan line, not scored
                  {1, 0, 0, 1, 0, 0, 1});
  auto ds = DatasetScanLines::open(tmp.path().string(), "casia");
  ASSERT_TRUE(ds) << ds.status().message();
  DatasetFrameFaults faults;
  auto lines = ds->read(0, true, &faults);
  ASSERT_TRUE(lines) << lines.status().message();
  checkLineShapes(*ds, *lines);
  EXPECT_EQ(faults.points_without_return, 3) << "the origin, beyond range_max, not finite";
  EXPECT_EQ(faults.labelled_off_the_lines, 1) << "the kerb label on ring 9";
  const auto& l = *lines;
  EXPECT_EQ(validCount(l[0]), 1);
  EXPECT_EQ(l[0].lost_label, std::vector<int32_t>{0});
  EXPECT_EQ(validCount(l[1]), 0);
  EXPECT_EQ(l[1].lost_label, std::vector<int32_t>{0});
  EXPECT_EQ(validCount(l[2]), 0) << "a point beyond range_max is no return";
  EXPECT_EQ(l[2].lost_label, std::vector<int32_t>{1});
  EXPECT_EQ(validCount(l[3]), 1);
  EXPECT_EQ(l[3].lost_label, std::vector<int32_t>{0});
  for (int r : {4, 5, 6}) EXPECT_TRUE(l[static_cast<size_t>(r)].lost_label.empty());
  // The same frame without labels loses nothing it has to score.
  lines = ds->read(0, false);
  ASSERT_TRUE(lines);
  for (const auto& line : *lines) EXPECT_TRUE(line.lost_label.empty());
}

TEST(DatasetScanLines, APointWithAFaultyRingIsOnNoLineAndALabelledOneIsLost) {
  test::TempDir tmp;
  writeCasiaFrame(tmp.path(), "1000",
                  {{5.0f, 0.0f, -0.7f, 2.0f},    // an ordinary point on ring 2
                   {5.0f, 1.0f, -0.7f, NAN},     // faulty ring, labelled kerb: lost
                   {5.0f, -1.0f, -0.7f, 40.0f},  // faulty ring, unlabelled: nothing to score
                   {5.0f, 2.0f, -0.7f, -3.0f}},  // faulty ring, labelled road: lost
                  {0, 1, -1, 0});
  auto ds = DatasetScanLines::open(tmp.path().string(), "casia");
  ASSERT_TRUE(ds) << ds.status().message();
  DatasetFrameFaults faults;
  auto lines = ds->read(0, true, &faults);
  ASSERT_TRUE(lines) << lines.status().message();
  checkLineShapes(*ds, *lines);
  EXPECT_EQ(faults.points_without_ring, 3);
  EXPECT_EQ(faults.points_without_return, 0);
  int on_lines = 0;
  for (const auto& l : *lines) on_lines += validCount(l);
  EXPECT_EQ(on_lines, 1) << "only the point with a ring is on a scan line";
  EXPECT_EQ(validCount((*lines)[2]), 1);
  EXPECT_EQ((*lines)[0].lost_label, (std::vector<int32_t>{1, -1, 0}))
      << "every label of a point without a line is kept on the first line; eval ignores -1";
  for (size_t r = 1; r < lines->size(); ++r) EXPECT_TRUE((*lines)[r].lost_label.empty());
}

TEST(DatasetScanLines, CasiaFramesAreInTheOrderOfTheirStampsNotOfTheirNames) {
  test::TempDir tmp;
  for (const char* stem : {"14", "7", "133", "1000"})
    writeCasiaFrame(tmp.path(), stem, {{5, 0, -0.7f, 0}}, {});
  auto ds = DatasetScanLines::open(tmp.path().string(), "casia");
  ASSERT_TRUE(ds) << ds.status().message();
  std::vector<int64_t> stamps;
  for (const auto& f : ds->frames()) stamps.push_back(f.stamp_ns);
  EXPECT_EQ(stamps, (std::vector<int64_t>{7'000, 14'000, 133'000, 1'000'000}));
}

TEST(DatasetScanLines, ACopyANanosecondNameOrTwoNamesOfOneStampAreBadInputNamingTheFile) {
  const auto refused = [](const fs::path& dir, const std::string& kind, const std::string& file,
                          const std::string& why) {
    auto ds = DatasetScanLines::open(dir.string(), kind);
    ASSERT_FALSE(ds) << file;
    EXPECT_EQ(ds.status().code(), StatusCode::BadInput);
    EXPECT_NE(ds.status().message().find(file), std::string::npos) << ds.status().message();
    EXPECT_NE(ds.status().message().find(why), std::string::npos) << ds.status().message();
  };
  {
    test::TempDir tmp;  // a file manager's copy: "1000 (copy)" is no timestamp, though it starts with one
    writeCasiaFrame(tmp.path(), "1000", {{5, 0, -0.7f, 0}}, {});
    writeCasiaFrame(tmp.path(), "1000 (copy)", {{5, 0, -0.7f, 0}}, {});
    refused(tmp.path(), "casia", "1000 (copy).bin", "digits only");
  }
  {
    test::TempDir tmp;  // nanoseconds: as microseconds its stamp would overflow an int64
    writeCasiaFrame(tmp.path(), "1526096352654186000", {{5, 0, -0.7f, 0}}, {});
    refused(tmp.path(), "casia", "1526096352654186000.bin", "19 digits: not microseconds?");
    // A copy of a real 16-digit name is a copy, not a time in other units.
    fs::rename(tmp / "frames/1526096352654186000.bin", tmp / "frames/1526096352654186 (copy).bin");
    auto copy = DatasetScanLines::open(tmp.path().string(), "casia");
    ASSERT_FALSE(copy);
    EXPECT_EQ(copy.status().message().find("microseconds?"), std::string::npos) << copy.status().message();
  }
  {
    test::TempDir tmp;  // "7" and "007" are one stamp
    writeCasiaFrame(tmp.path(), "7", {{5, 0, -0.7f, 0}}, {});
    writeCasiaFrame(tmp.path(), "007", {{5, 0, -0.7f, 0}}, {});
    refused(tmp.path(), "casia", "7.bin: has the same stamp as ", "one scan twice");
  }
  {
    test::TempDir tmp;
    fs::create_directories(tmp / "velodyne");
    writeSyntheticKittiScan(tmp / "velodyne/000003.bin", 64, 200, [](int, double) { return true; });
    fs::copy_file(tmp / "velodyne/000003.bin", tmp / "velodyne/000003 (copy).bin");
    refused(tmp.path(), "semantickitti", "000003 (copy).bin", "digits only");
    fs::rename(tmp / "velodyne/000003 (copy).bin", tmp / "velodyne/3.bin");
    refused(tmp.path(), "semantickitti", "has the same stamp as", "one scan twice");
  }
}

TEST(DatasetScanLines, BadFrameNamesAndFilesAreBadInputNamingTheFile) {
  test::TempDir tmp;
  fs::create_directories(tmp / "frames");
  std::ofstream(tmp / "frames" / "frame-a.bin") << "";
  auto ds = DatasetScanLines::open(tmp.path().string(), "casia");
  ASSERT_FALSE(ds);
  EXPECT_EQ(ds.status().code(), StatusCode::BadInput);
  EXPECT_NE(ds.status().message().find("frame-a.bin"), std::string::npos) << ds.status().message();

  // A frame whose size is not whole points: open() lists it, read() refuses it naming the file.
  fs::remove(tmp / "frames" / "frame-a.bin");
  std::ofstream(tmp / "frames" / "1000.bin") << "0123456789";
  ds = DatasetScanLines::open(tmp.path().string(), "casia");
  ASSERT_TRUE(ds) << ds.status().message();
  EXPECT_EQ(ds->frames()[0].stamp_ns, 1'000'000);
  auto lines = ds->read(0, true);
  ASSERT_FALSE(lines);
  EXPECT_EQ(lines.status().code(), StatusCode::BadInput);
  EXPECT_NE(lines.status().message().find("1000.bin"), std::string::npos) << lines.status().message();

  // A label file without its frame: its points could not be scored, so the folder is refused naming it.
  fs::create_directories(tmp / "labels");
  std::ofstream(tmp / "labels" / "2000.label") << "";
  ds = DatasetScanLines::open(tmp.path().string(), "casia");
  ASSERT_FALSE(ds);
  EXPECT_NE(ds.status().message().find("2000.label"), std::string::npos) << ds.status().message();
  fs::remove(tmp / "labels" / "2000.label");
  // A folder where a frame file should be is not skipped unseen.
  fs::create_directories(tmp / "frames" / "3000.bin");
  ds = DatasetScanLines::open(tmp.path().string(), "casia");
  ASSERT_FALSE(ds);
  EXPECT_NE(ds.status().message().find("3000.bin"), std::string::npos) << ds.status().message();
}

TEST(DatasetScanLines, KittiTimesMustHoldOneNumberPerScan) {
  test::TempDir tmp;
  fs::create_directories(tmp / "velodyne");
  for (const char* name : {"000000.bin", "000001.bin", "000002.bin"})
    writeSyntheticKittiScan(tmp / "velodyne" / name, 64, 2000, [](int, double) { return true; });
  const auto open = [&](const std::string& times) {
    std::ofstream(tmp / "times.txt") << times;
    return DatasetScanLines::open(tmp.path().string(), "semantickitti");
  };
  // KITTI's own format, with a final newline and a blank line after it.
  auto ds = open("0.000000e+00\n1.036e-01\n2.07e-01\n\n");
  ASSERT_TRUE(ds) << ds.status().message();
  EXPECT_FALSE(ds->nominalTimes());
  EXPECT_EQ(ds->frames()[2].stamp_ns, 207'000'000);
  // Too short: scan 2 has no line. Falling back to 10 Hz for it alone would put it out of step.
  ds = open("0.0\n0.1036\n");
  ASSERT_FALSE(ds);
  EXPECT_EQ(ds.status().code(), StatusCode::BadInput);
  EXPECT_NE(ds.status().message().find("times.txt"), std::string::npos) << ds.status().message();
  EXPECT_NE(ds.status().message().find("000002.bin"), std::string::npos) << ds.status().message();
  // A line that is not one number, a blank line between times, and a time that goes back are named by
  // their line numbers.
  for (const std::string& bad :
       {std::string("0.0\n0.1 0.2\n0.3\n"), std::string("0.0\nnan\n0.3\n"), std::string("0.0\n\n0.1\n0.2\n"),
        std::string("0.0\nabc\n0.2\n"), std::string("0.2\n0.1\n0.3\n")}) {
    ds = open(bad);
    ASSERT_FALSE(ds) << bad;
    EXPECT_NE(ds.status().message().find("times.txt: line 2"), std::string::npos) << ds.status().message();
  }
  // Without the file: the nominal 10 Hz, said by nominalTimes() so that a command can warn.
  fs::remove(tmp / "times.txt");
  ds = DatasetScanLines::open(tmp.path().string(), "semantickitti");
  ASSERT_TRUE(ds) << ds.status().message();
  EXPECT_TRUE(ds->nominalTimes());
  EXPECT_EQ(ds->frames()[2].stamp_ns, 200'000'000);
}

}  // namespace
}  // namespace tread
