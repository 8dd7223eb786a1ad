// End-to-end time per scan of what the robot runs (runtime/Classifier: pipeline, SVDD boundary, levels,
// drops, obstacle grid update) on one core, with the pipeline's features alone timed in the same run on the
// same scans, so the classifier's and grid's share is a ratio. The boundary is trained here, in the setup,
// from a simulated flat-floor drive of the same sensor (LMS111: 541 beams). Results: doc/runtime.md, "Speed".
#include <benchmark/benchmark.h>

#include <unistd.h>
#include <filesystem>

#include "tread/features/FeatureConfigFile.hpp"
#include "tread/io/MessageConversion.hpp"
#include "tread/runtime/BeamSamples.hpp"
#include "tread/runtime/Classifier.hpp"
#include "tread/runtime/ClassifierSetup.hpp"
#include "tread/runtime/FixedMaterialSource.hpp"
#include "tread/runtime/MaterialSource.hpp"
#include "tread/runtime/SvddBeamClassifier.hpp"
#include "tread/sim/Scene.hpp"
#include "tread/sim/Simulator.hpp"
#include "tread/svdd/BoundaryTrainer.hpp"

namespace {

namespace fs = std::filesystem;

/// 20 s of an LMS111 robot driving a flat PVC floor at 0.5 m/s.
struct Drive {
  tread::Scene scene;
  std::vector<tread::SimulatedFrame> frames;
};

const Drive& drive() {
  static const Drive d = [] {
    Drive out;
    out.scene = tread::flatFloorScene("lms111", 0.6, 0.35, 20.0, 11);
    out.scene.path = {{0, 0, 0.5, 0.0}, {10.0, 0, 0.5, 0.0}};
    tread::Simulator sim(out.scene, 5);
    tread::SimulatedFrame f;
    while (sim.next(f)) out.frames.push_back(f);
    return out;
  }();
  return d;
}

/// The pipeline parameters `tread classify` uses for this robot: the defaults, the step window at the
/// robot's wheel radius (features.yaml `step.radius: wheel_radius`).
tread::ScanPipelineConfig robotPipelineConfig(const Drive& d) {
  tread::ScanPipelineConfig config;
  tread::applyRobotToFeatureConfig(config.features, d.scene.robot.wheel_radius);
  return config;
}

/// Trains a boundary from every valid beam of the drive and loads it back (as the store would hand it over).
tread::Boundary trainedBoundary(const Drive& d) {
  tread::ScanPipeline pipeline(d.scene.sensor.model, robotPipelineConfig(d));
  tread::SampleSet set;
  const tread::SensorModel& sensor = d.scene.sensor.model;
  set.header.robot = "bench";
  set.header.sensor_id = sensor.id();
  set.header.beam_count = sensor.beamCount();
  set.header.angle_min = sensor.angleMin();
  set.header.angle_increment = sensor.angleIncrement();
  set.header.collection = "footprint";
  set.header.feature_config_hash = tread::featureConfigHash(robotPipelineConfig(d).features);
  set.header.materials = {"pvc"};
  set.header.sources = {"bench"};
  tread::ScanResult r;
  for (const auto& f : d.frames) {
    pipeline.onOdometry(tread::toOdometrySample(f.odom));
    if (!pipeline.onScan(f.scan, r) || !r.has_features) continue;
    for (int b = 0; b < r.size(); ++b) {
      if (!r.features.valid[b]) continue;
      tread::Sample s;
      s.stamp_ns = r.stamp_ns;
      s.bin = static_cast<uint16_t>(b);
      s.d_valid = r.features.d_valid[b];
      s.features = tread::sampleFeatures(r.features, static_cast<size_t>(b));
      set.samples.push_back(s);
    }
  }
  const tread::BoundaryKey key{"bench", d.scene.sensor.model.id(), "pvc"};
  tread::BoundaryTrainingConfig config;
  config.subsample = 2000;
  auto trained = tread::trainBoundary(set, {"bench"}, key, config);
  if (!trained) throw tread::StatusError(trained.status());
  const fs::path dir = fs::temp_directory_path() / ("tread-bench-runtime-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  if (tread::Status s = tread::writeTrainedBoundary(*trained, dir.string()); !s) throw tread::StatusError(s);
  auto b = tread::Boundary::load(dir.string(), key, {});
  fs::remove_all(dir);
  if (!b) throw tread::StatusError(b.status());
  return *b;
}

/// The drive's frames again and again, each lap later than the last, so that stamps keep advancing.
class FrameLoop {
 public:
  explicit FrameLoop(const Drive& d)
      : d_(d), lap_(d.frames.back().scan.stamp_ns - d.frames.front().scan.stamp_ns + 100'000'000) {}
  tread::SimulatedFrame next() {
    tread::SimulatedFrame f = d_.frames[k_];
    f.odom.stamp_ns += offset_;
    f.scan.stamp_ns += offset_;
    if (++k_ == d_.frames.size()) {
      k_ = 0;
      offset_ += lap_;
    }
    return f;
  }

 private:
  const Drive& d_;
  int64_t lap_;
  int64_t offset_ = 0;
  size_t k_ = 0;
};

void BM_ClassifierEndToEnd(benchmark::State& state) {
  const Drive& d = drive();
  tread::SvddBoundarySet set;
  set.by_material.emplace_back(trainedBoundary(d));
  auto svdd = std::make_unique<tread::SvddBeamClassifier>(
      std::move(set), std::make_shared<tread::FixedMaterialSource>("pvc"));
  // The runtime's parameters as `tread classify` sets them: the robot's step limits turn the grid's height
  // test on (doc/runtime.md, "Height evidence").
  tread::ClassifierParams params;
  tread::setRobotStepLimits(params, d.scene.robot);
  tread::Classifier classifier(d.scene.sensor.model, robotPipelineConfig(d), std::move(svdd), params);
  if (!classifier.grid().hasHeightTest()) state.SkipWithError("the height test is off");
  FrameLoop loop(d);
  int64_t beams = 0;
  for (auto _ : state) {
    const tread::SimulatedFrame f = loop.next();
    classifier.onOdometry(tread::toOdometrySample(f.odom));
    if (!classifier.onScan(f.scan)) state.SkipWithError("scan rejected");
    benchmark::DoNotOptimize(classifier.lastDecisions().label.data());
    beams += classifier.lastScan().size();
  }
  state.counters["beams"] = static_cast<double>(beams) / static_cast<double>(state.iterations());
  // Real-time factor: scan period over the time per scan.
  state.counters["scans_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_PipelineOnly(benchmark::State& state) {
  const Drive& d = drive();
  tread::ScanPipeline pipeline(d.scene.sensor.model, robotPipelineConfig(d));
  tread::ScanResult r;
  FrameLoop loop(d);
  for (auto _ : state) {
    const tread::SimulatedFrame f = loop.next();
    pipeline.onOdometry(tread::toOdometrySample(f.odom));
    if (!pipeline.onScan(f.scan, r)) state.SkipWithError("scan rejected");
    benchmark::DoNotOptimize(r.features.score.data());
  }
}

}  // namespace

BENCHMARK(BM_PipelineOnly)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_ClassifierEndToEnd)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

BENCHMARK_MAIN();
