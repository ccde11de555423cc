// Micro-benchmarks of the neighbour structure: the cell-list build (rows), the Verlet list's
// filter of its candidates (verlet_list.hpp) and the pair pass that caches dW/dr / r or W.
#include <benchmark/benchmark.h>

#include <cspm/verlet_list.hpp>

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

/// The filter alone: candidates at the skin of the decks (0.15) built once, then every update
/// filters them into exact rows (the points do not move, so the list stays valid).
void VerletFilter(benchmark::State& state) {
  Scene s(int(state.range(0)));
  VerletList<2> verlet;
  const double skin = 0.15;
  verlet.update(*s.search, s.ps.x, s.ps.h, s.kernel->support(), skin, s.ps.size(), 0, s.nb);
  for (auto _ : state) {
    verlet.update(*s.search, s.ps.x, s.ps.h, s.kernel->support(), skin, s.ps.size(), 0, s.nb);
    benchmark::DoNotOptimize(s.nb.j.data());
  }
  if (verlet.builds() != 1) state.SkipWithError("the Verlet list was rebuilt");
  state.SetItemsProcessed(state.iterations() * s.ps.size());
}
BENCHMARK(VerletFilter)->CSPM_BENCH_SIZES;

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
