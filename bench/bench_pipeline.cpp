// Per-scan time of the whole ScanPipeline (binning, self mask, projection with the IMU, de-skew, features) on
// one core, with the features alone timed in the same run on the same scan so the pipeline's own share is a
// ratio. Results: doc/pipeline.md.
#include <benchmark/benchmark.h>

#include <cmath>

#include "../tests/features/FeatureTestScenes.hpp"
#include "tread/features/FeatureExtractor.hpp"
#include "tread/runtime/ScanPipeline.hpp"

namespace {

/// The benchmark scan's points as the LaserScan a driver would publish (ranges along the table's beams).
tread::LaserScan asLaserScan(const tread::SensorModel& sensor, const tread::BeamPoints& points) {
  tread::LaserScan s;
  s.angle_min = static_cast<float>(sensor.angleMin());
  s.angle_increment = static_cast<float>(sensor.angleIncrement());
  s.time_increment = static_cast<float>(1.0 / sensor.rateHz() / sensor.beamCount() * 0.75);
  s.range_max = static_cast<float>(sensor.rangeMax());
  for (int i = 0; i < points.size(); ++i) {
    const auto b = static_cast<size_t>(i);
    s.ranges.push_back(points.valid[b] ? points.range[b] : std::numeric_limits<float>::infinity());
  }
  return s;
}

void BM_Pipeline(benchmark::State& state, const char* preset) {
  const tread::SensorModel sensor = tread::test::tiltedSensor(preset);
  const tread::BeamPoints points = tread::test::benchmarkScan(sensor);
  tread::LaserScan scan = asLaserScan(sensor, points);
  tread::ScanPipeline pipeline(sensor);
  tread::ScanResult result;
  int64_t t = 1'000'000'000;
  const int64_t period = static_cast<int64_t>(1e9 / sensor.rateHz());
  double x = 0.0;
  for (auto _ : state) {
    // Odometry and IMU at the scan rate, as a robot driving at 0.5 m/s publishes them.
    pipeline.onOdometry(tread::OdometrySample{{t, x, 0.0, 0.0}, 0.5, 0.0});
    pipeline.onImu(tread::ImuSample{t, tread::Attitude{0.001, -0.002}, {}});
    scan.stamp_ns = t;
    if (!pipeline.onScan(scan, result)) state.SkipWithError("scan rejected");
    benchmark::DoNotOptimize(result.features.r.data());
    t += period;
    x += 0.5 / sensor.rateHz();
  }
  state.counters["beams"] = sensor.beamCount();
}

void BM_FeaturesOnly(benchmark::State& state, const char* preset) {
  const tread::SensorModel sensor = tread::test::tiltedSensor(preset);
  const tread::BeamPoints points = tread::test::benchmarkScan(sensor);
  tread::FeatureExtractor fx(sensor.beamCount(), tread::FeatureConfig{});
  fx.configureFor(sensor);
  std::vector<double> vertical;  // as the pipeline hands them over (gp.beam_noise)
  for (int i = 0; i < sensor.beamCount(); ++i)
    vertical.push_back(sensor.verticalComponent(i, sensor.mount()));
  tread::BeamFeatures out;
  double travelled = 0.0;
  for (auto _ : state) {
    fx.process(points, travelled, out, tread::GpMode::Fast, vertical);
    travelled += 0.01;
    benchmark::DoNotOptimize(out.r.data());
  }
}

void BM_Pipeline_LMS111(benchmark::State& s) {
  BM_Pipeline(s, "lms111");
}
void BM_FeaturesOnly_LMS111(benchmark::State& s) {
  BM_FeaturesOnly(s, "lms111");
}
void BM_Pipeline_URG04LX(benchmark::State& s) {
  BM_Pipeline(s, "urg04lx");
}
void BM_FeaturesOnly_URG04LX(benchmark::State& s) {
  BM_FeaturesOnly(s, "urg04lx");
}

}  // namespace

BENCHMARK(BM_FeaturesOnly_LMS111)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_Pipeline_LMS111)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_FeaturesOnly_URG04LX)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_Pipeline_URG04LX)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

BENCHMARK_MAIN();
