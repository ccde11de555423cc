// Micro-benchmark of the output: one .vtu frame (appended raw binary) of 10^6 2D particles,
// written atomically to a scratch folder under the system's temporary directory.
#include <benchmark/benchmark.h>

#include <cspm_internal/vtk_output.hpp>
#include <filesystem>

#include "fixture.hpp"

namespace cspm::bench {
namespace {

void VtuFrame(benchmark::State& state) {
  const Particles<2> ps = lattice(int(state.range(0)));
  const auto dir = std::filesystem::temp_directory_path() / "cspm_microbench_vtu";
  std::filesystem::create_directories(dir);
  VtkOutput<2> out(dir.string());
  double t = 0;
  for (auto _ : state) out.write_frame(ps, t += 0.1);
  state.SetItemsProcessed(state.iterations() * ps.size());
  std::filesystem::remove_all(dir);
}
BENCHMARK(VtuFrame)->Arg(1000)->Unit(benchmark::kMillisecond)->Iterations(4);

}  // namespace
}  // namespace cspm::bench
