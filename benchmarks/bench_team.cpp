// Micro-benchmarks of with_team (parallel.hpp): an empty parallel_region and a region_barrier
// inside it, against libgomp's region and barrier (bench_host.cpp) on the same team.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cspm/parallel.hpp>

namespace {

constexpr int kPerTeam = 1000;  // regions or barriers per with_team (reported per one)

/// An empty parallel_region inside with_team: the job's hand-over and the wait for its end.
void TeamRegion(benchmark::State& state) {
  int sink = 0;
  for (auto _ : state)
    cspm::with_team([&] {
      for (int k = 0; k < kPerTeam; ++k)
        cspm::parallel_region([&](int t, int) {
          if (t == 0) ++sink;
        });
    });
  benchmark::DoNotOptimize(sink);
  state.SetItemsProcessed(state.iterations() * kPerTeam);
  state.counters["threads"] = omp_get_max_threads();
}
BENCHMARK(TeamRegion)->Unit(benchmark::kMicrosecond)->UseRealTime();

/// region_barrier in a job of with_team.
void TeamBarrier(benchmark::State& state) {
  for (auto _ : state)
    cspm::with_team([] {
      cspm::parallel_region([](int, int) {
        for (int k = 0; k < kPerTeam; ++k) cspm::region_barrier();
      });
    });
  state.SetItemsProcessed(state.iterations() * kPerTeam);
  state.counters["threads"] = omp_get_max_threads();
}
BENCHMARK(TeamBarrier)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace
