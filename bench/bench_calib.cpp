// Speed target (issue 4): calibrating 30 s of a 50 Hz LMS-111 takes under 2 s on one core.
#include <benchmark/benchmark.h>

#include "../tests/calib/FlatFloorWorld.hpp"
#include "tread/calib/FloorCalibrator.hpp"

namespace {

void BM_CalibrateLms111_30s(benchmark::State& state) {
  tread::SensorModel s = tread::SensorModel::fromPreset(*tread::findSensorPreset("lms111"), "front");
  tread::MountPose m;
  m.x = 0.2;
  m.z = 0.4;
  m.pitch = 0.45;
  m.roll = 0.012;
  s.setMount(m);
  tread::test::FlatFloorWorld world(s, tread::test::FlatFloorWorld::biasTable(s.beamCount(), 0.03, 11), 0.012,
                                    1);
  const auto scans = world.staticScans(1500);
  tread::SensorModel nominal = s;
  m.pitch += 0.0175;
  m.roll = 0.0;
  nominal.setMount(m);
  const tread::FloorCalibrator calibrator(nominal);
  for (auto _ : state) {
    auto rep = calibrator.calibrate(scans);
    benchmark::DoNotOptimize(rep);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(scans.size()));
}
BENCHMARK(BM_CalibrateLms111_30s)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
