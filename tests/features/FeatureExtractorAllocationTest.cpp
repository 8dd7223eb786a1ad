// Per-scan work allocates nothing after warm-up: malloc (which Eigen and operator new both end in) is
// replaced in this test binary by a counting forwarder to glibc's allocator, counted only around the call
// under test. Not in sanitizer builds: there the sanitizer runtime owns malloc.
#ifndef TREAD_SANITIZE_BUILD

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <vector>

#include <gtest/gtest.h>

#include "FeatureTestScenes.hpp"
#include "tread/features/FeatureExtractor.hpp"

extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t n, size_t size);
void* __libc_realloc(void* p, size_t size);
void* __libc_memalign(size_t alignment, size_t size);
void __libc_free(void* p);
}

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
/// Keeps the compiler from eliding the allocations of the self-check.
std::vector<double>* volatile g_sink = nullptr;
void count() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* malloc(size_t size) {
  count();
  return __libc_malloc(size);
}
void* calloc(size_t n, size_t size) {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, size_t size) {
  count();
  return __libc_realloc(p, size);
}
void* memalign(size_t alignment, size_t size) {
  count();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(size_t alignment, size_t size) {
  count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, size_t alignment, size_t size) {
  count();
  *out = __libc_memalign(alignment, size);
  return *out ? 0 : 12;  // ENOMEM
}
void free(void* p) {
  __libc_free(p);
}
}

namespace tread {
namespace {

/// Allocations made by one more process() call on a scan of the same size as the warm-up scan.
long allocationsOfASecondScan(const char* preset, GpMode mode) {
  const SensorModel sensor = test::tiltedSensor(preset);
  const BeamPoints points = test::benchmarkScan(sensor);
  FeatureExtractor fx(sensor.beamCount(), FeatureConfig{});
  fx.configureFor(sensor);
  std::vector<double> vertical;  // each beam's own noise in the GP, as the pipeline runs it
  for (int i = 0; i < sensor.beamCount(); ++i)
    vertical.push_back(sensor.verticalComponent(i, sensor.mount()));
  BeamFeatures out;
  fx.process(points, 0.0, out, mode, vertical);  // warm-up: buffers reach their size
  fx.process(points, 0.05, out, mode, vertical);
  g_allocations = 0;
  g_counting = true;
  fx.process(points, 0.10, out, mode, vertical);
  g_counting = false;
  EXPECT_GT(out.ground_count, 100) << preset;  // the call did real work
  return g_allocations.load();
}

TEST(FeatureExtractorAllocation, TheCounterSeesAllocations) {
  g_allocations = 0;
  g_counting = true;
  g_sink = new std::vector<double>(100);
  Eigen::MatrixXd m = Eigen::MatrixXd::Random(20, 20);
  g_counting = false;
  EXPECT_GE(g_allocations.load(), 3);  // the vector object, its buffer, the matrix
  delete g_sink;
  EXPECT_GT(m.norm(), 0.0);
}

TEST(FeatureExtractorAllocation, FastPathAllocatesNothingAfterWarmUp) {
  EXPECT_EQ(allocationsOfASecondScan("lms111", GpMode::Fast), 0);
  EXPECT_EQ(allocationsOfASecondScan("urg04lx", GpMode::Fast), 0);
  EXPECT_EQ(allocationsOfASecondScan("vlp16_ring", GpMode::Fast), 0);
}

}  // namespace
}  // namespace tread

#endif  // TREAD_SANITIZE_BUILD
