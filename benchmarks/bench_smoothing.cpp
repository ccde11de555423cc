// Micro-benchmark of velocity smoothing (Eq. 31) as after a step that moved no particle past the
// skin: the filter of its own h' = 0.6 h Verlet list, the kernel values and the Shepard average.
#include <benchmark/benchmark.h>

#include <cspm/stabilizer.hpp>

#include "../core/src/mirror_ghosts.hpp"
#include "fixture.hpp"

namespace cspm::bench {
namespace {

void VelocitySmoothing(benchmark::State& state) {
  Scene s(int(state.range(0)));
  auto smoothing = make<Stabilizer>("velocity_smoothing");
  // The run's neighbour set of the stabilizer's own, without walls, with the default skin: the
  // candidates are searched once, then reused.
  const std::vector<Wall<2>> walls;
  WallNeighbours<2> set(false, *s.search, *s.kernel, 0.15, walls);
  StepContext<2> ctx;
  ctx.kernel = s.kernel.get();
  const NeighbourRequest req = *smoothing->step_neighbours();
  NeighbourStore<2> nb;
  const Points<2> v0 = s.ps.v;
  for (auto _ : state) {
    s.ps.v = v0;
    set.build(s.ps, 0.0, req.scale, req.what, nb);
    smoothing->after_step(s.ps, nb.view(), ctx);
    benchmark::DoNotOptimize(s.ps.v.data());
  }
  state.SetItemsProcessed(state.iterations() * s.ps.size());
}
BENCHMARK(VelocitySmoothing)->CSPM_BENCH_SIZES;

}  // namespace
}  // namespace cspm::bench
