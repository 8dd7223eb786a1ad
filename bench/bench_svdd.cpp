// Benchmarks of the SVDD module (doc/svdd.md, "Speed"): the (gamma, nu) selection on the default grid, one
// 541-beam scan through the decision table against libsvm's exact decision in the same run, and a whole
// training run from ten minutes of driving (16 million samples read, subsampled, selected, trained, stored)
// against one plain pass over the same file in the same run.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>

#include "tread/io/SamplesFile.hpp"
#include "tread/svdd/BoundaryStore.hpp"
#include "tread/svdd/BoundaryTrainer.hpp"
#include "tread/svdd/DecisionTable.hpp"
#include "tread/svdd/FeatureScaler.hpp"
#include "tread/svdd/SvddSelection.hpp"

namespace {

constexpr int kSamples = 5000;
constexpr int kScanBeams = 541;

/// Raw (d, r) of a robot driving on one floor: squared ratios, so chi-square-like; rows correlated in time.
Eigen::MatrixXd rawSamples(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd raw(n, 2);
  double a = 0.0, b = 0.0;
  for (int i = 0; i < n; ++i) {
    a = 0.6 * a + 0.8 * normal(rng);
    b = 0.6 * b + 0.8 * normal(rng);
    raw.row(i) << a * a, b * b + 0.5 * std::abs(a * b);
  }
  return raw;
}

struct Fixture {
  tread::FeatureScaler scaler;
  Eigen::MatrixXd scaled;
  std::vector<uint8_t> flags;
  std::vector<uint8_t> mirrored;  ///< what tread train mirrors (the folded deviations)
};

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture x;
    const Eigen::MatrixXd raw = rawSamples(kSamples, 1);
    x.scaler = tread::FeatureScaler::fit({"d", "r"}, raw).value();
    x.scaled = x.scaler.apply(raw);
    x.flags = x.scaler.nonnegativeFlags();
    x.mirrored = x.scaler.foldedDeviationFlags();
    return x;
  }();
  return f;
}

void BM_SelectSvdd(benchmark::State& state) {
  const Fixture& f = fixture();
  tread::SvddSelectionConfig config;  // the default grid
  config.threads = 2;
  for (auto _ : state) {
    auto sel = tread::selectSvdd(f.scaled, f.flags, config, f.mirrored);
    if (!sel) state.SkipWithError(sel.status().message().c_str());
    benchmark::DoNotOptimize(sel);
  }
  state.counters["cells"] = static_cast<double>(config.gammas.size() * config.nus.size());
  state.counters["folds"] = config.folds;
}
BENCHMARK(BM_SelectSvdd)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

/// The chosen boundary of the default grid, its table, and one scan of raw beams: mostly floor, 10 %
/// obstacles.
struct ScanFixture {
  std::shared_ptr<const tread::SvddModel> model;
  tread::DecisionTable table;
  Eigen::MatrixXd beams;  ///< kScanBeams x 2 raw
};

const ScanFixture& scanFixture() {
  static const ScanFixture s = [] {
    const Fixture& f = fixture();
    ScanFixture x;
    auto sel = tread::selectSvdd(f.scaled, f.flags, {}, f.mirrored).value();
    x.model = sel.model;
    x.table = tread::DecisionTable::build(x.model, sel.box);
    x.beams = rawSamples(kScanBeams, 7);
    for (int i = 0; i < kScanBeams; i += 10) x.beams.row(i) *= 30.0;  // obstacle beams far outside
    return x;
  }();
  return s;
}

template <typename Decide>
void scoreScan(benchmark::State& state, Decide decide) {
  const ScanFixture& s = scanFixture();
  const tread::FeatureScaler& scaler = fixture().scaler;
  for (auto _ : state) {
    int traversable = 0;
    for (int i = 0; i < kScanBeams; ++i) {
      const double raw[2] = {s.beams(i, 0), s.beams(i, 1)};
      double z[2];
      scaler.apply(raw, z);
      traversable += decide(s, z) >= 0.0;
    }
    benchmark::DoNotOptimize(traversable);
  }
  state.counters["beams"] = kScanBeams;
  state.counters["SVs"] = s.model->supportVectorCount();
}

void BM_ScanDecisionTable(benchmark::State& state) {
  scoreScan(state, [](const ScanFixture& s, const double* z) { return s.table.score(z); });
}
BENCHMARK(BM_ScanDecisionTable)->Unit(benchmark::kMicrosecond);

void BM_ScanDecisionExact(benchmark::State& state) {
  scoreScan(state, [](const ScanFixture& s, const double* z) { return s.model->libsvmDecision(z); });
}
BENCHMARK(BM_ScanDecisionExact)->Unit(benchmark::kMicrosecond);

void BM_ScanDecisionEq8(benchmark::State& state) {
  scoreScan(state, [](const ScanFixture& s, const double* z) { return s.model->score(z); });
}
BENCHMARK(BM_ScanDecisionEq8)->Unit(benchmark::kMicrosecond);

/// Ten minutes of driving: a 541-beam lidar at 50 Hz, 30,000 scans, every beam a footprint sample (about 16.2
/// million; the "about 16 million beam features before subsampling"), d available after the first
/// 2 s. Written once to a samples file in the temporary folder; removed at exit.
constexpr int kDriveScans = 30000;

struct DriveFile {
  std::filesystem::path dir;
  std::string path;
  size_t samples = 0;
  ~DriveFile() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};

const DriveFile& driveFile() {
  static const DriveFile f = [] {
    DriveFile x;
    x.dir = std::filesystem::temp_directory_path() / ("tread-bench-svdd-" + std::to_string(::getpid()));
    std::filesystem::create_directories(x.dir);
    x.path = (x.dir / "drive.smp").string();
    tread::SampleSet set;
    set.header.robot = "bench";
    set.header.sensor_id = "lms111";
    set.header.beam_count = kScanBeams;
    set.header.angle_min = -2.35619449;
    set.header.angle_increment = 0.00872664626;
    set.header.feature_config_hash = "bench";
    set.header.collection = "footprint";
    set.header.margin = 0.02;
    set.header.horizon = 3.0;
    set.header.sources = {"drive"};
    set.header.materials = {"asphalt"};
    std::mt19937_64 rng(3);
    std::normal_distribution<float> normal(0.0f, 1.0f);
    set.samples.resize(static_cast<size_t>(kDriveScans) * kScanBeams);
    size_t k = 0;
    for (int scan = 0; scan < kDriveScans; ++scan)
      for (int b = 0; b < kScanBeams; ++b, ++k) {
        tread::Sample& s = set.samples[k];
        s.stamp_ns = 1'000'000'000ll + static_cast<int64_t>(scan) * 20'000'000ll;
        s.bin = static_cast<uint16_t>(b);
        s.d_valid = scan >= 100;
        const float a = normal(rng), r = normal(rng), e = normal(rng), h = normal(rng);
        s.features = {s.d_valid ? a * a : 0.0f, r * r, 0.003f * e, 0.004f * std::abs(h),
                      0.5f * (r * r + h * h)};
        s.x = 0.01f * static_cast<float>(scan);
        s.y = 0.005f * static_cast<float>(b);
      }
    x.samples = set.samples.size();
    if (tread::Status st = tread::writeSamplesFile(x.path, set); !st) std::abort();
    return x;
  }();
  return f;
}

/// The whole of `tread train`: read the file, train both models (subsample, select, fit), publish the
/// boundary into a store.
void BM_TrainRun16M(benchmark::State& state) {
  const DriveFile& f = driveFile();
  int run = 0;
  for (auto _ : state) {
    auto set = tread::readSamplesFile(f.path);
    if (!set) {
      state.SkipWithError(set.status().message().c_str());
      break;
    }
    tread::BoundaryTrainingConfig config;  // the shipped defaults: 5,000 per model, the default grid
    config.selection.threads = 2;
    const tread::BoundaryKey key{"bench", "lms111", "asphalt"};
    auto trained = tread::trainBoundary(*set, {f.path}, key, config);
    if (!trained) {
      state.SkipWithError(trained.status().message().c_str());
      break;
    }
    auto store = tread::BoundaryStore::open((f.dir / ("store" + std::to_string(run++))).string(), true);
    auto dir = store ? store->publish(key,
                                      [&](const std::string& staging) {
                                        return tread::writeTrainedBoundary(*trained, staging);
                                      })
                     : tread::Expected<std::string>(store.status());
    if (!dir) {
      state.SkipWithError(dir.status().message().c_str());
      break;
    }
  }
  state.counters["samples"] = static_cast<double>(f.samples);
}
BENCHMARK(BM_TrainRun16M)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

/// Reference in the same run: one plain sequential read of the same file's bytes.
void BM_ReadDriveFileBytes(benchmark::State& state) {
  const DriveFile& f = driveFile();
  std::vector<char> buffer(1 << 20);
  for (auto _ : state) {
    std::ifstream in(f.path, std::ios::binary);
    size_t bytes = 0;
    while (in.read(buffer.data(), static_cast<std::streamsize>(buffer.size())) || in.gcount() > 0)
      bytes += static_cast<size_t>(in.gcount());
    benchmark::DoNotOptimize(bytes);
  }
}
BENCHMARK(BM_ReadDriveFileBytes)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
