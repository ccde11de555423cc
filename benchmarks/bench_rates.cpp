// Micro-benchmarks of the rate terms on a cached neighbour set: the CSPM gradients with their
// correction matrix (Eq. 24-27), the standard SPH gradients and the artificial viscosity (Eq.
// 28-29).
#include <benchmark/benchmark.h>

#include <cspm/approximation.hpp>
#include <cspm/stabilizer.hpp>

#include "fixture.hpp"

namespace cspm::bench {
namespace {

void Gradients(benchmark::State& state, const char* name) {
  Scene s(int(state.range(0)));
  auto approx = make<Approximation>(name);
  Rates<2> out;
  out.resize(s.ps.size());
  for (auto _ : state) {
    approx->gradients(s.ps, s.nb, out);
    benchmark::DoNotOptimize(out.grad_p.data());
  }
  state.SetItemsProcessed(state.iterations() * s.ps.size());
}
BENCHMARK_CAPTURE(Gradients, cspm, "cspm")->CSPM_BENCH_SIZES;
BENCHMARK_CAPTURE(Gradients, sph, "sph")->CSPM_BENCH_SIZES;

void ArtificialViscosity(benchmark::State& state) {
  Scene s(int(state.range(0)));
  auto av = make<Stabilizer>("artificial_viscosity");
  s.ps.v = -s.ps.x;  // converging: every pair is viscous
  Rates<2> out;
  out.resize(s.ps.size());
  const StepContext<2> ctx;
  for (auto _ : state) {
    av->add_rates(s.ps, s.nb, out, ctx);
    benchmark::DoNotOptimize(out.dv.data());
  }
  state.SetItemsProcessed(state.iterations() * s.ps.size());
}
BENCHMARK(ArtificialViscosity)->CSPM_BENCH_SIZES;

}  // namespace
}  // namespace cspm::bench
