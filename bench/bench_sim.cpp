// Simulator speed: the target is 10 minutes of LMS-111 at 50 Hz (30,000 scans of 541 beams) in under
// 60 s on one core. BM_SimulateCampusSlice times a representative slice (the campus scene driven in loops,
// every beam ray cast and labelled) and reports the projection to the full run; BM_SimulateCampusFull runs
// the whole 10 minutes once. Figures: doc/simulator.md.
#include <benchmark/benchmark.h>

#include <string>

#include "tread/sim/Simulator.hpp"

namespace {

constexpr double kFullSeconds = 600.0;
constexpr int64_t kFullScans = 30000;

tread::Scene campusLoop(double seconds) {
  auto s = tread::loadScene(std::string(TREAD_SOURCE_DIR) + "/data/scenes/outdoor_campus.yaml");
  if (!s) throw tread::StatusError(s.status());
  // Drive the campus in loops (street, granite, wood, brick, the ramp, then back along the grass) for the
  // whole duration, so the robot keeps moving past obstacles instead of standing at the end of the path.
  std::vector<tread::SceneWaypoint> loop = {{0.0, 0.0, 1.0, 0.0},
                                            {17.0, 0.0, 1.0, 0.0},
                                            {17.0, 2.5, 0.8, 0.0},
                                            {2.0, 2.5, 1.2, 0.0},
                                            {0.0, 0.0, 1.0, 0.0}};
  s->path.clear();
  for (int k = 0; k < 40; ++k)
    for (size_t i = (k == 0 ? 0 : 1); i < loop.size(); ++i) s->path.push_back(loop[i]);
  s->duration = seconds;
  return *s;
}

void BM_SimulateCampusSlice(benchmark::State& state) {
  const int64_t scans = state.range(0);
  const tread::Scene scene = campusLoop(kFullSeconds);
  int64_t done = 0;
  for (auto _ : state) {
    tread::Simulator sim(scene, 1);
    tread::SimulatedFrame f;
    for (int64_t k = 0; k < scans && sim.next(f); ++k) benchmark::DoNotOptimize(f.scan.ranges.data());
    done += scans;
  }
  state.counters["scans_per_s"] = benchmark::Counter(static_cast<double>(done), benchmark::Counter::kIsRate);
  // Seconds the full 30,000-scan run takes at this rate.
  state.counters["full_run_s"] = benchmark::Counter(
      static_cast<double>(done) / kFullScans, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetItemsProcessed(done * 541);
}
BENCHMARK(BM_SimulateCampusSlice)->Arg(1500)->Unit(benchmark::kMillisecond);

void BM_SimulateCampusFull(benchmark::State& state) {
  const tread::Scene scene = campusLoop(kFullSeconds);
  int64_t scans = 0;
  for (auto _ : state) {
    tread::Simulator sim(scene, 1);
    tread::SimulatedFrame f;
    while (sim.next(f)) ++scans;
  }
  state.counters["scans"] = static_cast<double>(scans);
}
BENCHMARK(BM_SimulateCampusFull)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
