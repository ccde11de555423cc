// Micro-benchmarks of the neighbour structure: the cell-list build (rows) and the pair pass
// that caches dx, grad W (or W) per entry (neighbours.hpp).
#include <benchmark/benchmark.h>

#include "fixture.hpp"

namespace cspm::bench {
namespace {

void NeighbourBuild(benchmark::State& state) {
  Scene s(int(state.range(0)));
  for (auto _ : state) {
    s.search->build(s.ps.x, s.ps.h, s.kernel->support(), s.ps.size(), s.nb);
    benchmark::DoNotOptimize(s.nb.j.data());
  }
  state.SetItemsProcessed(state.iterations() * s.ps.size());
  state.counters["neighbours"] = double(s.nb.entries()) / double(s.ps.size());
}
BENCHMARK(NeighbourBuild)->CSPM_BENCH_SIZES;

void PairGradients(benchmark::State& state) {
  Scene s(int(state.range(0)));
  for (auto _ : state) {
    s.nb.compute_pairs(s.ps.x, s.ps.h, *s.kernel, PairData::gradients);
    benchmark::DoNotOptimize(s.nb.dwdr_r.data());
  }
  state.SetItemsProcessed(state.iterations() * s.ps.size());
}
BENCHMARK(PairGradients)->CSPM_BENCH_SIZES;

}  // namespace
}  // namespace cspm::bench
