// Micro-benchmarks of the host, not of cspm: what an OpenMP region and a barrier cost. They bound
// how well a small run can scale, and why a loop on one thread opens no region (execution.hpp).
#include <benchmark/benchmark.h>
#include <omp.h>

namespace {

/// An empty parallel region of the default team (OMP_NUM_THREADS, else the cores).
void HostRegion(benchmark::State& state) {
  int sink = 0;
  for (auto _ : state) {
#pragma omp parallel reduction(+ : sink)
    sink += omp_get_thread_num();
  }
  benchmark::DoNotOptimize(sink);
  state.counters["threads"] = omp_get_max_threads();
}
BENCHMARK(HostRegion)->Unit(benchmark::kMicrosecond)->UseRealTime();

/// One barrier in a region that stays open (1000 per iteration, reported per barrier).
void HostBarrier(benchmark::State& state) {
  constexpr int kBarriers = 1000;
  for (auto _ : state) {
#pragma omp parallel
    for (int k = 0; k < kBarriers; ++k) {
#pragma omp barrier
    }
  }
  state.SetItemsProcessed(state.iterations() * kBarriers);
  state.counters["threads"] = omp_get_max_threads();
}
BENCHMARK(HostBarrier)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace
