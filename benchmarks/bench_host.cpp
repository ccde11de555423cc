// Micro-benchmarks of the host, not of cspm: what an OpenMP region, a barrier, a cache line passed
// between two cores and a write after the other core's read cost. They bound how well a small run
// can scale (docs/performance.md).
#include <benchmark/benchmark.h>
#include <omp.h>

#include <atomic>
#include <vector>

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

/// Each of 2 threads adds 1 to every value of its half of 20 000 doubles, then (argument 1) reads
/// every line of the other's half or (2) writes it, or (0) does nothing else; 100 rounds per
/// iteration. Counters: each thread's seconds per line of its half: what a loop pays to write
/// lines that the other core read (or wrote) since this core last wrote them.
void HostWriteAfter(benchmark::State& state) {
  if (omp_get_max_threads() < 2) {
    state.SkipWithError("needs 2 threads (OMP_NUM_THREADS >= 2)");
    return;
  }
  constexpr long kValues = 20000, kRounds = 100;
  const int other_does = int(state.range(0));
  std::vector<double> a(kValues, 1.0);
  alignas(64) std::atomic<long> arrived{0};
  double busy[2] = {0, 0}, sink[2] = {0, 0};
  for (auto _ : state) {
    arrived.store(0);
#pragma omp parallel num_threads(2)
    {
      const int me = omp_get_thread_num();
      double* mine = a.data() + me * kValues / 2;
      double* theirs = a.data() + (1 - me) * kValues / 2;
      const auto barrier = [&](long& passed) {  // all arrivals counted; 2 per barrier
        arrived.fetch_add(1);
        passed += 2;
        while (arrived.load(std::memory_order_acquire) < passed) {
        }
      };
      long passed = 0;
      double s = 0;
      for (long r = 0; r < kRounds; ++r) {
        const double t0 = omp_get_wtime();
        for (long i = 0; i < kValues / 2; ++i) mine[i] += 1.0;
        busy[me] += omp_get_wtime() - t0;
        barrier(passed);
        for (long i = 0; other_does && i < kValues / 2; i += 8) {
          if (other_does == 1) s += theirs[i];
          if (other_does == 2) theirs[i] += 0.0;
        }
        barrier(passed);
      }
      sink[me] = s;
    }
  }
  benchmark::DoNotOptimize(sink);
  const double lines = double(state.iterations()) * kRounds * (kValues / 2 / 8);
  state.counters["thread0_ns_per_line"] = 1e9 * busy[0] / lines;
  state.counters["thread1_ns_per_line"] = 1e9 * busy[1] / lines;
}
BENCHMARK(HostWriteAfter)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace
