// Per-scan feature time (d and r, fast GP path) on one core for the benchmark scans of three sensors, with
// the exact-GP reference timed in the same run so the speed-up is a side-by-side ratio. Results:
// doc/features.md.
#include <benchmark/benchmark.h>

#include "../tests/features/FeatureTestScenes.hpp"
#include "tread/features/FeatureExtractor.hpp"

namespace {

void runFeatures(benchmark::State& state, const char* preset, tread::GpMode mode) {
  const tread::SensorModel sensor = tread::test::tiltedSensor(preset);
  const tread::BeamPoints points = tread::test::benchmarkScan(sensor);
  tread::FeatureExtractor fx(sensor.beamCount(), tread::FeatureConfig{});
  fx.configureFor(sensor);
  tread::BeamFeatures out;
  fx.compute(points, out, mode);  // warm-up: buffers reach their final size
  double travelled = 0.0;
  for (auto _ : state) {
    fx.process(points, travelled, out, mode);
    travelled += 0.01;
    benchmark::DoNotOptimize(out.r.data());
  }
  state.counters["beams"] = sensor.beamCount();
  state.counters["ground"] = out.ground_count;
}

void BM_FeaturesFast_LMS111(benchmark::State& s) {
  runFeatures(s, "lms111", tread::GpMode::Fast);
}
void BM_FeaturesFast_URG04LX(benchmark::State& s) {
  runFeatures(s, "urg04lx", tread::GpMode::Fast);
}
void BM_FeaturesFast_VLP16Ring(benchmark::State& s) {
  runFeatures(s, "vlp16_ring", tread::GpMode::Fast);
}
void BM_FeaturesExact_LMS111(benchmark::State& s) {
  runFeatures(s, "lms111", tread::GpMode::Exact);
}
void BM_FeaturesExact_URG04LX(benchmark::State& s) {
  runFeatures(s, "urg04lx", tread::GpMode::Exact);
}
void BM_FeaturesExact_VLP16Ring(benchmark::State& s) {
  runFeatures(s, "vlp16_ring", tread::GpMode::Exact);
}

}  // namespace

BENCHMARK(BM_FeaturesFast_LMS111)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_FeaturesFast_URG04LX)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_FeaturesFast_VLP16Ring)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_FeaturesExact_LMS111)->Unit(benchmark::kMicrosecond)->Iterations(5);
BENCHMARK(BM_FeaturesExact_URG04LX)->Unit(benchmark::kMicrosecond)->Iterations(3);
BENCHMARK(BM_FeaturesExact_VLP16Ring)->Unit(benchmark::kMillisecond)->Iterations(1);

BENCHMARK_MAIN();
