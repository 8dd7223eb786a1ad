// The 3D fast path of the basic obstacle detection on one core (doc/terrain3d.md, "Speed"): stepHeight and
// incline in points per second, and the per-scan fast path (organize, measures, grid update) on a
// 124,668-point HDL-64E scan of the shared KITTI sequence, and the terrain update (registration, features,
// forest, fusion) per d of travel, and the safe / risky / obstacle features and forest per scan; each next to
// a plain pass over the same points
// timed in the same run, so the figures can be read as ratios on a loaded machine. Needs ../shared/data
// beside the checkout (or TREAD_SHARED_DATA set to the data folder).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "tread/io/PointDatasets.hpp"
#include "tread/terrain/BasicObstacleDetector.hpp"
#include "tread/terrain/GeometricMeasures.hpp"
#include "tread/terrain/ScanOrganizer.hpp"
#include "tread/terrain/TerrainClassMap.hpp"
#include "tread/terrain/TerrainLabelMap.hpp"
#include "tread/terrain/TerrainTraining.hpp"
#include "tread/terrain/TraversabilityTraining.hpp"

namespace {

namespace fs = std::filesystem;

fs::path sharedData() {
  if (const char* env = std::getenv("TREAD_SHARED_DATA")) return env;
  return fs::path(TREAD_SOURCE_DIR) / ".." / "shared" / "data";
}

/// The first KITTI scan (124,668 points), read once.
const tread::DatasetFrame& kittiScan() {
  static const tread::DatasetFrame frame = [] {
    auto f = tread::readKittiScan((sharedData() / "semantickitti-00/velodyne/000000.bin").string());
    return f ? *f : tread::DatasetFrame{};
  }();
  return frame;
}

/// The first CASIA frame (VLP-16, ring field), read once.
const tread::DatasetFrame& casiaFrame() {
  static const tread::DatasetFrame frame = [] {
    auto f = tread::readCasiaFrame((sharedData() / "casia-curb-vlp16/frames/1526096352654186.bin").string());
    return f ? *f : tread::DatasetFrame{};
  }();
  return frame;
}

tread::OrganizerParams casiaOrganizer() {
  tread::OrganizerParams p;
  p.rings = 16;
  p.columns = 1800;
  p.ring_source = tread::RingSource::Field;
  return p;
}

bool haveData(benchmark::State& state, const tread::DatasetFrame& frame) {
  if (!frame.points.empty()) return true;
  state.SkipWithError("shared data not found (../shared/data or TREAD_SHARED_DATA)");
  return false;
}

// stepHeight and incline (with the sliding-window average and the IMU levelling) on the organized scan.
void measures(benchmark::State& state, const tread::DatasetFrame& frame, const tread::OrganizerParams& op,
              bool scaled) {
  if (!haveData(state, frame)) return;
  tread::OrganizedScan scan;
  tread::ScanOrganizer(op).organize(frame.points, scan);
  tread::MeasureParams mp;
  mp.scale_along_ring_reach = scaled;
  const tread::GeometricMeasures fn(mp);
  const tread::Attitude attitude{0.01, -0.02};
  tread::TerrainMeasures out;
  fn.compute(scan, attitude, out);  // warm-up: buffers reach their size
  for (auto _ : state) {
    fn.compute(scan, attitude, out);
    benchmark::DoNotOptimize(out.step_height.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(out.valid));
  state.counters["points"] = static_cast<double>(out.valid);
  state.counters["cmp/pt"] = static_cast<double>(out.comparisons) / static_cast<double>(out.valid);
}

// The reference for the measures: one plain pass over the organized points (the squared distance of each to
// the next column), the least any per-point measure costs.
void plainCellPass(benchmark::State& state, const tread::DatasetFrame& frame,
                   const tread::OrganizerParams& op) {
  if (!haveData(state, frame)) return;
  tread::OrganizedScan scan;
  tread::ScanOrganizer(op).organize(frame.points, scan);
  std::vector<float> out(scan.point.size());
  size_t valid = 0;
  for (size_t c = 0; c < scan.point.size(); ++c) valid += scan.valid(c);
  for (auto _ : state) {
    for (size_t c = 0; c + 1 < scan.point.size(); ++c)
      out[c] = (scan.point[c + 1] - scan.point[c]).squaredNorm();
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(valid));
}

void BM_Measures_Kitti_ScaledK(benchmark::State& s) {
  measures(s, kittiScan(), tread::OrganizerParams{}, true);
}
void BM_Measures_Kitti_FixedK(benchmark::State& s) {
  measures(s, kittiScan(), tread::OrganizerParams{}, false);
}
void BM_Measures_Casia_ScaledK(benchmark::State& s) {
  measures(s, casiaFrame(), casiaOrganizer(), true);
}
void BM_PlainCellPass_Kitti(benchmark::State& s) {
  plainCellPass(s, kittiScan(), tread::OrganizerParams{});
}

// The per-scan fast path: ring recovery and organize, measures, grid update (the default 600 x 600 grid).
void BM_FastPath_Kitti(benchmark::State& state) {
  if (!haveData(state, kittiScan())) return;
  tread::BasicObstacleDetector det;
  const tread::Attitude attitude{0.01, -0.02};
  det.process(kittiScan().points, attitude);
  for (auto _ : state) {
    det.process(kittiScan().points, attitude);
    benchmark::DoNotOptimize(det.measures().step_height.data());
  }
  state.counters["points"] = static_cast<double>(kittiScan().points.size());
  state.counters["obstacles"] = static_cast<double>(det.grid().obstacleCount());
}

// The paper's fast path alone (the ground planes off), in the same run.
void BM_FastPathGridOnly_Kitti(benchmark::State& state) {
  if (!haveData(state, kittiScan())) return;
  tread::TerrainParams params;
  params.ground.enabled = false;
  tread::BasicObstacleDetector det(params);
  const tread::Attitude attitude{0.01, -0.02};
  det.process(kittiScan().points, attitude);
  for (auto _ : state) {
    det.process(kittiScan().points, attitude);
    benchmark::DoNotOptimize(det.measures().step_height.data());
  }
}

// Its parts, each alone.
void BM_GroundPlanes_Kitti(benchmark::State& state) {
  if (!haveData(state, kittiScan())) return;
  tread::ConcentricZoneGround ground;
  const Eigen::Matrix3f levelling = tread::Attitude{0.01, -0.02}.rotation().cast<float>();
  std::vector<float> height;
  ground.fit(kittiScan().points, levelling, height);
  for (auto _ : state) {
    ground.fit(kittiScan().points, levelling, height);
    benchmark::DoNotOptimize(height.data());
  }
  state.counters["planes"] = static_cast<double>(ground.counts().planes);
  state.counters["tilted"] = static_cast<double>(ground.counts().tilted);
}

void BM_Organize_Kitti(benchmark::State& state) {
  if (!haveData(state, kittiScan())) return;
  tread::ScanOrganizer org;
  tread::OrganizedScan scan;
  for (auto _ : state) {
    org.organize(kittiScan().points, scan);
    benchmark::DoNotOptimize(scan.point.data());
  }
}

void BM_GridUpdate_Kitti(benchmark::State& state) {
  if (!haveData(state, kittiScan())) return;
  tread::OrganizedScan scan;
  tread::ScanOrganizer().organize(kittiScan().points, scan);
  tread::TerrainMeasures m;
  tread::GeometricMeasures().compute(scan, std::nullopt, m);
  tread::StepObstacleGrid grid;
  for (auto _ : state) benchmark::DoNotOptimize(grid.update(m, Eigen::Isometry3f::Identity()));
}

// The reference for the fast path: one plain pass over the scan's input points (their azimuth, which any
// organizer must compute), read from the same memory.
void BM_PlainPointPass_Kitti(benchmark::State& state) {
  if (!haveData(state, kittiScan())) return;
  const auto& pts = kittiScan().points;
  std::vector<float> az(pts.size());
  for (auto _ : state) {
    for (size_t i = 0; i < pts.size(); ++i) az[i] = std::atan2(pts[i].xyz.y(), pts[i].xyz.x());
    benchmark::DoNotOptimize(az.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(pts.size()));
}

/// A forest as `tread terrain3d train` fits it, from the labelled cells of KITTI scan 0 alone (the speed
/// does not depend on what it learnt, only on the trees' size).
const tread::TerrainForest& kittiForest() {
  static const tread::TerrainForest forest = [] {
    tread::DatasetFrame frame = kittiScan();
    if (!tread::readSemanticKittiLabels((sharedData() / "semantickitti-00/labels/000000.label").string(),
                                        frame))
      return tread::TerrainForest{};
    auto labels = tread::TerrainLabelMap::semanticKitti().classesOf(frame.labels, "000000.label");
    if (!labels) return tread::TerrainForest{};
    tread::TerrainFeatureGrid grid;
    grid.add(frame.points, Eigen::Isometry3d::Identity(), *labels);
    std::vector<std::vector<tread::CellFeature>> updates(1);
    grid.computeFeatures(updates[0]);
    std::vector<tread::ForestSample> samples;
    for (const auto& f : tread::labelCellFeatures(updates)) samples.push_back({f.feature.f, f.label});
    auto f = tread::TerrainForest::train(samples);
    return f ? std::move(*f) : tread::TerrainForest{};
  }();
  return forest;
}

// The terrain update per d of travel (Sec. IV; target < 100 ms, off the scan thread): registering one
// scan 0.86 m on (the KITTI step, more than d = 0.5 m, so every scan triggers an update), then features of
// every cell with >= minPoints points, the forest's votes and the Bayes fusion, on the 300 x 300 map.
void BM_TerrainUpdate_Kitti(benchmark::State& state) {
  if (!haveData(state, kittiScan())) return;
  const tread::TerrainForest& forest = kittiForest();
  if (forest.trees() == 0) {
    state.SkipWithError("could not train the forest from the shared labels");
    return;
  }
  tread::TerrainMapper mapper(tread::ClassMapParams{}, &forest);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  double t = 0.0;
  size_t features = 0, updates = 0;
  for (auto _ : state) {
    pose.translation().x() += 0.86;
    t += 0.1;
    updates += mapper.addScan(kittiScan().points, pose, t);
    features += mapper.lastUpdate().features;
  }
  state.counters["features_per_update"] =
      static_cast<double>(features) / static_cast<double>(std::max<size_t>(1, updates));
}

// Its registration alone: one scan into the 0.2 m grid.
void BM_TerrainRegistration_Kitti(benchmark::State& state) {
  if (!haveData(state, kittiScan())) return;
  tread::TerrainFeatureGrid grid;
  for (auto _ : state) benchmark::DoNotOptimize(grid.add(kittiScan().points, Eigen::Isometry3d::Identity()));
}

// The safe / risky / obstacle path per scan (doc/terrain3d.md, "Safe / risky / obstacle"; no target in the
// issue): the per-point features of scan 0 (cells, blocks, normals, the map's classes), and the level forest's
// prediction of every point, a forest trained on scan 0's derived levels (40,000 points).
void BM_TraversabilityFeatures_Kitti(benchmark::State& state) {
  if (!haveData(state, kittiScan())) return;
  tread::TraversabilityFeatureExtractor extractor;
  tread::TraversabilityFeatures features;
  for (auto _ : state) {
    if (!extractor.compute(kittiScan().points, Eigen::Isometry3d::Identity(), nullptr, {}, 0, features)) {
      state.SkipWithError("features failed");
      break;
    }
    benchmark::DoNotOptimize(features.rows.data());
  }
}

void BM_LevelForestPredict_Kitti(benchmark::State& state) {
  if (!haveData(state, kittiScan())) return;
  tread::DatasetFrame frame = kittiScan();
  if (!tread::readSemanticKittiLabels((sharedData() / "semantickitti-00/labels/000000.label").string(), frame)) {
    state.SkipWithError("no labels for scan 0");
    return;
  }
  tread::TraversabilityFeatureExtractor extractor;
  tread::TraversabilityFeatures features;
  auto levels = tread::deriveTraversabilityLabels(frame.points, Eigen::Isometry3d::Identity(), frame.labels, {},
                                                  "000000.label");
  if (!levels || !extractor.compute(frame.points, Eigen::Isometry3d::Identity(), nullptr, {}, 0, features)) {
    state.SkipWithError("labels or features failed");
    return;
  }
  tread::TraversabilityTrainingSet set;
  tread::appendTrainingPoints(features, levels->level, std::vector<uint8_t>(frame.points.size(), 1), set);
  tread::subsampleTrainingSet(set, 40000, 1);
  auto forest = tread::TraversabilityForest::train(set.rows, 0, set.labels);
  if (!forest) {
    state.SkipWithError(forest.status().message().c_str());
    return;
  }
  std::vector<tread::TraversabilityLevel> out;
  for (auto _ : state) {
    if (!forest->predict(features, out)) break;
    benchmark::DoNotOptimize(out.data());
  }
}

// Five repetitions; the median and the minimum: on a shared VM other jobs slow some repetitions down (steal
// time counts as CPU time there), and the minimum is the least disturbed one.
double minimum(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end());
}

/// Every benchmark here: milliseconds, 5 repetitions, their minimum reported (a loaded machine only adds
/// time).
void millisecondsMinOfFive(benchmark::internal::Benchmark* b) {
  b->Unit(benchmark::kMillisecond)
      ->Repetitions(5)
      ->ComputeStatistics("min", minimum)
      ->ReportAggregatesOnly(true);
}

BENCHMARK(BM_Measures_Kitti_ScaledK)->Apply(millisecondsMinOfFive);
BENCHMARK(BM_Measures_Kitti_FixedK)->Apply(millisecondsMinOfFive);
BENCHMARK(BM_Measures_Casia_ScaledK)->Apply(millisecondsMinOfFive);
BENCHMARK(BM_PlainCellPass_Kitti)->Apply(millisecondsMinOfFive);
BENCHMARK(BM_FastPath_Kitti)->Apply(millisecondsMinOfFive);
BENCHMARK(BM_FastPathGridOnly_Kitti)->Apply(millisecondsMinOfFive);
BENCHMARK(BM_GroundPlanes_Kitti)->Apply(millisecondsMinOfFive);
BENCHMARK(BM_Organize_Kitti)->Apply(millisecondsMinOfFive);
BENCHMARK(BM_GridUpdate_Kitti)->Apply(millisecondsMinOfFive);
BENCHMARK(BM_PlainPointPass_Kitti)->Apply(millisecondsMinOfFive);
BENCHMARK(BM_TerrainUpdate_Kitti)->Apply(millisecondsMinOfFive);
BENCHMARK(BM_TerrainRegistration_Kitti)->Apply(millisecondsMinOfFive);
BENCHMARK(BM_TraversabilityFeatures_Kitti)->Apply(millisecondsMinOfFive);
BENCHMARK(BM_LevelForestPredict_Kitti)->Apply(millisecondsMinOfFive);

}  // namespace

BENCHMARK_MAIN();
