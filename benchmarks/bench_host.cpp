// Micro-benchmarks of the host, not of cspm: what an OpenMP region, a barrier and a cache line
// passed between two cores cost. They bound how well a small run can scale (docs/performance.md).
#include <benchmark/benchmark.h>
#include <omp.h>

#include <atomic>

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

/// A cache line passed from thread 0 to thread 1 and back (1000 round trips per iteration):
/// the latency of any value one core writes and the other reads next.
void HostRoundTrip(benchmark::State& state) {
  if (omp_get_max_threads() < 2) {
    state.SkipWithError("needs 2 threads (OMP_NUM_THREADS >= 2)");
    return;
  }
  constexpr long kTrips = 1000;
  alignas(64) std::atomic<long> turn{0};
  for (auto _ : state) {
    turn.store(0);
#pragma omp parallel num_threads(2)
    {
      const long me = omp_get_thread_num();
      for (long k = 0; k < 2 * kTrips; k += 2) {
        while (turn.load(std::memory_order_acquire) != k + me) {
        }
        turn.store(k + me + 1, std::memory_order_release);
      }
    }
  }
  state.SetItemsProcessed(state.iterations() * kTrips);
}
BENCHMARK(HostRoundTrip)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace
