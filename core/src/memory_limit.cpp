// The particle-count check of scenes (memory_limit.hpp): the bytes a particle costs, measured
// with `cspm bench` (peak memory per particle of the shipped decks, with their neighbour lists),
// against the machine's physical memory.
#include <spdlog/fmt/fmt.h>
#include <unistd.h>

#include <cmath>
#include <cspm/errors.hpp>
#include <cspm/memory_limit.hpp>
#include <cspm_internal/memory_budget.hpp>

namespace cspm {

namespace {

/// Bytes per particle by dimension, a little below the peak memory a particle added (arrays, the
/// last good state, the integrator's stages, the neighbour rows), so that the check never refuses
/// a run that fits. Measured with `cspm bench DECK --repeat 1 --threads 1` between two sizes:
/// shock_tube_1d_12800.ini (1D, ~500 B), scaling/explosion_2d_1e5.ini (2D, ~1140 B),
/// tests/hostile/cases/blast.ini in 3D at spacing 0.05 and 0.025 (~1950 B).
double bytes_per_particle(int dim) {
  return dim == 1 ? 400 : dim == 2 ? 1000 : 1800;
}

double budget = 0;  // set_memory_budget's cap, 0: none

double physical_memory() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  const double have = pages > 0 && page > 0 ? double(pages) * double(page) : 0;
  return budget > 0 && (have <= 0 || budget < have) ? budget : have;
}

std::string gigabytes(double bytes) {
  return fmt::format("{:.3g} GB", bytes / 1e9);
}

}  // namespace

void internal::set_memory_budget(double bytes) {
  budget = bytes;
}

void check_particle_count(double count, int dim, const std::string& where) {
  if (!std::isfinite(count) || count < 0)
    throw InputError(
        fmt::format("{}: would make {} particles; expected a finite particle count", where, count));
  const double need = count * bytes_per_particle(dim), have = physical_memory();
  if (have > 0 && need > have)
    throw InputError(fmt::format(
        "{}: would make {:.3g} particles, needing about {} of memory (about {:g} bytes each in "
        "{}D); this machine has {}. Expected at most about {:.3g} particles here",
        where, count, gigabytes(need), bytes_per_particle(dim), dim, gigabytes(have),
        have / bytes_per_particle(dim)));
}

}  // namespace cspm
