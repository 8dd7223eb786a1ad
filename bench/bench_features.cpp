// Per-scan feature time (d and r, fast GP path) on one core for the benchmark scans of three sensors, with
// the exact-GP reference timed in the same run so the speed-up is a side-by-side ratio, and the fast path
// without the beams' own noise (gp.beam_noise off) beside it. Results: doc/features.md.
#include <benchmark/benchmark.h>

#include "../tests/features/FeatureTestScenes.hpp"
#include "tread/features/FeatureExtractor.hpp"

namespace {

/// @param beam_noise hand the extractor each bin's |d_z|, as the pipeline does (gp.beam_noise, the default).
void runFeatures(benchmark::State& state, const char* preset, tread::GpMode mode, bool beam_noise = true) {
  const tread::SensorModel sensor = tread::test::tiltedSensor(preset);
  const tread::BeamPoints points = tread::test::benchmarkScan(sensor);
  tread::FeatureExtractor fx(sensor.beamCount(), tread::FeatureConfig{});
  fx.configureFor(sensor);
  std::vector<double> vertical;
  if (beam_noise)
    for (int i = 0; i < sensor.beamCount(); ++i)
      vertical.push_back(sensor.verticalComponent(i, sensor.mount()));
  tread::BeamFeatures out;
  fx.compute(points, out, mode, vertical);  // warm-up: buffers reach their final size
  double travelled = 0.0;
  for (auto _ : state) {
    fx.process(points, travelled, out, mode, vertical);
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
void BM_FeaturesFastSnOnly_LMS111(benchmark::State& s) {
  runFeatures(s, "lms111", tread::GpMode::Fast, false);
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
BENCHMARK(BM_FeaturesFastSnOnly_LMS111)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_FeaturesExact_LMS111)->Unit(benchmark::kMicrosecond)->Iterations(5);
BENCHMARK(BM_FeaturesExact_URG04LX)->Unit(benchmark::kMicrosecond)->Iterations(3);
BENCHMARK(BM_FeaturesExact_VLP16Ring)->Unit(benchmark::kMillisecond)->Iterations(1);

BENCHMARK_MAIN();
