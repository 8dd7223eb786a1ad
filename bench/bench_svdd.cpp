// Benchmarks of the SVDD module (doc/svdd.md, "Speed"): the (gamma, nu) selection on the default grid, and
// one 541-beam scan through the decision table against libsvm's exact decision in the same run.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <random>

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
};

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture x;
    const Eigen::MatrixXd raw = rawSamples(kSamples, 1);
    x.scaler = tread::FeatureScaler::fit({"d", "r"}, raw).value();
    x.scaled = x.scaler.apply(raw);
    x.flags = x.scaler.nonnegativeFlags();
    return x;
  }();
  return f;
}

void BM_SelectSvdd(benchmark::State& state) {
  const Fixture& f = fixture();
  tread::SvddSelectionConfig config;  // the default grid
  config.threads = 2;
  for (auto _ : state) {
    auto sel = tread::selectSvdd(f.scaled, f.flags, config);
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
    auto sel = tread::selectSvdd(f.scaled, f.flags).value();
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

}  // namespace

BENCHMARK_MAIN();
