// Micro-benchmarks of the neighbour structure: the cell-list build (rows), the Verlet list's
// filter of its candidates (verlet_list.hpp), alone and with the pair data in the same pass (as
// in a run), and the separate pair pass that caches dW/dr / r or W.
#include <benchmark/benchmark.h>

#include <cspm_internal/verlet_list.hpp>

#include "fixture.hpp"

namespace cspm::bench {
namespace {

void NeighbourBuild(benchmark::State& state) {
  Scene s(int(state.range(0)));
  for (auto _ : state) {
    build_rows(*s.search, s.ps.x, s.ps.h, s.kernel->support(), s.ps.size(), s.nb);
    benchmark::DoNotOptimize(s.nb.j.data());
  }
  state.SetItemsProcessed(state.iterations() * s.ps.size());
  state.counters["neighbours"] = double(s.nb.entries()) / double(s.ps.size());
}
BENCHMARK(NeighbourBuild)->CSPM_BENCH_SIZES;

/// The filter: candidates at the skin of the decks (0.15) built once, then every update filters
/// them into exact rows (the points do not move, so the list stays valid), with the pair data
/// dW/dr / r if range(1) is 1 (what a run does), rows only if 0.
void VerletFilter(benchmark::State& state) {
  Scene s(int(state.range(0)));
  VerletList<2> verlet;
  const double skin = 0.15;
  const Kernel<2>* kernel = state.range(1) ? s.kernel.get() : nullptr;
  verlet.update(*s.search, s.ps.x, s.ps.h, s.kernel->support(), skin, s.ps.size(), 0, s.nb);
  for (auto _ : state) {
    verlet.update(*s.search, s.ps.x, s.ps.h, s.kernel->support(), skin, s.ps.size(), 0, s.nb,
                  nullptr, kernel);
    benchmark::DoNotOptimize(s.nb.j.data());
  }
  if (verlet.builds() != 1) state.SkipWithError("the Verlet list was rebuilt");
  state.SetItemsProcessed(state.iterations() * s.ps.size());
}
BENCHMARK(VerletFilter)->ArgsProduct({{100, 316}, {0, 1}})->Unit(benchmark::kMicrosecond);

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
