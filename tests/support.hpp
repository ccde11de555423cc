// Test support: loads the built-in plugins once and builds plugin objects from a deck snippet.
// Paths of the source and build trees come from CMake.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cspm/deck.hpp>
#include <cspm/particles.hpp>
#include <cspm/registry.hpp>
#include <cspm/stabilizer.hpp>
#include <cspm/wall.hpp>
#include <cspm_internal/neighbour_store.hpp>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace cspm::test {

/// Loads the plugin folder of the build tree (once per process).
void load_plugins();

/// Creates plugin `name` of Iface's family for Dim with parameters from "key = value" lines.
template <template <int> class Iface, int Dim>
std::unique_ptr<Iface<Dim>> make(const std::string& name, const std::string& params = "") {
  load_plugins();
  const Deck deck = Deck::from_ini_text("[p]\n" + params, "test");
  const auto& reg = Registry::instance();
  const auto& e = reg.lookup(FamilyOf<Iface>::name, name, Dim, "test");
  return reg.create<Iface, Dim>(e, deck.params("p", e.params));
}

/// A random gas in [0, 1]^Dim: positions, velocities, densities, masses, energies, pressures,
/// sound speeds and smoothing lengths all independent (no EOS ties them): the conservation
/// properties below are algebraic, so they must hold on any state.
template <int Dim>
Particles<Dim> random_gas(Index n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Particles<Dim> ps;
  ps.resize(n);
  const double spacing = std::pow(1.0 / double(n), 1.0 / Dim);
  for (Index i = 0; i < n; ++i) {
    for (int d = 0; d < Dim; ++d) {
      ps.x(d, i) = u(gen);
      ps.v(d, i) = u(gen) - 0.5;
    }
    ps.rho[i] = 0.5 + u(gen);
    ps.m[i] = ps.rho[i] * std::pow(spacing, Dim) * (0.8 + 0.4 * u(gen));
    ps.u[i] = 1 + 2 * u(gen);
    ps.p[i] = 0.2 + u(gen);
    ps.c[i] = 0.5 + u(gen);
    ps.h[i] = 1.5 * spacing * (1.0 + 0.5 * u(gen));
  }
  return ps;
}

/// Gives wall w the "constant" motion law: velocity v from time `start` (infinite: never).
template <int Dim>
void move_at(Wall<Dim>& w, const Vec<Dim>& v, double start) {
  std::string keys = "velocity =";
  char num[32];
  for (int d = 0; d < Dim; ++d) {
    std::snprintf(num, sizeof num, " %.17g", v[d]);
    keys += num;
  }
  std::snprintf(num, sizeof num, "%.17g", start);
  keys += std::string("\nstart = ") + (std::isinf(start) ? "never" : num) + "\n";
  w.motion_law = "constant";
  w.motion = make<WallMotion, Dim>("constant", keys);
}

/// Stabilizer::after_step as the run calls it when the scene has no walls: with the neighbour
/// set the stabilizer asks for (the search's rows of the owned particles over scale x h, with
/// the pair data asked for), else an empty one. ctx.kernel must be set.
template <int Dim>
void after_step(Stabilizer<Dim>& st, Particles<Dim>& ps, NeighbourSearch<Dim>& search,
                const StepContext<Dim>& ctx) {
  NeighbourStore<Dim> nb;
  Scalars h;
  if (const auto req = st.step_neighbours()) {
    h = req->scale * ps.h;
    build_rows(search, ps.x, h, ctx.kernel->support(), ps.n_owned, nb);
    nb.compute_pairs(ps.x, h, *ctx.kernel, req->what);
  }
  st.after_step(ps, nb.view(), ctx);
}

/// A case of a test over the registry: a plugin and one dimension it supports.
struct Case {
  std::string name;
  int dim = 1;
};
inline void PrintTo(const Case& c, std::ostream* os) {
  *os << c.name << " in " << c.dim << "D";
}
/// Every (entry, dimension) of `family`, in the registry's order.
inline std::vector<Case> cases(const std::string& family) {
  load_plugins();
  std::vector<Case> out;
  for (const std::string& name : Registry::instance().names(family)) {
    const PluginEntry* e = Registry::instance().find(family, name);
    for (int d = 1; d <= 3; ++d)
      if (e && e->supports(d)) out.push_back({name, d});
  }
  return out;
}
/// gtest case name: "<plugin>_<dim>D", other characters than [A-Za-z0-9_] as '_'.
inline std::string case_name(const testing::TestParamInfo<Case>& info) {
  std::string s = info.param.name + "_" + std::to_string(info.param.dim) + "D";
  for (char& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
}

/// Lattice coordinate k_d of particle i of a lattice with per_axis points per axis.
template <int Dim>
int lattice_index(Index i, int per_axis, int d) {
  for (int e = 0; e < d; ++e) i /= per_axis;
  return int(i % per_axis);
}

/// Particles on a lattice of spacing dx in [0, (per_axis - 1) dx]^Dim, optionally jittered and
/// with irregular densities (hence volumes); h = h_over_dx * dx, all owned.
template <int Dim>
Particles<Dim> lattice(int per_axis, double dx, double h_over_dx, double jitter = 0,
                       bool irregular_rho = false, unsigned seed = 42) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-jitter * dx, jitter * dx);
  Index n = 1;
  for (int d = 0; d < Dim; ++d) n *= per_axis;
  Particles<Dim> ps;
  ps.resize(n);
  for (Index i = 0; i < n; ++i) {
    for (int d = 0; d < Dim; ++d)
      ps.x(d, i) = double(lattice_index<Dim>(i, per_axis, d)) * dx + (jitter > 0 ? u(gen) : 0.0);
    ps.rho[i] = irregular_rho ? 1.0 + 0.3 * std::sin(double(i)) : 1.0;
    ps.m[i] = ps.rho[i] * std::pow(dx, Dim);
    ps.h[i] = h_over_dx * dx;
    ps.c[i] = 1.0;
  }
  return ps;
}

/// Row i of nb as (x_j, y_j, dW/dr / r) of each neighbour, sorted: two runs whose ghost rows
/// are numbered differently compared by the ghosts' positions.
inline std::vector<std::array<double, 3>> sorted_row(const NeighbourStore<2>& nb,
                                                     const Points<2>& x, Index i) {
  std::vector<std::array<double, 3>> r;
  for (Index e = nb.offset[std::size_t(i)]; e < nb.offset[std::size_t(i) + 1]; ++e) {
    const Index j = nb.j[std::size_t(e)];
    r.push_back({x(0, j), x(1, j), nb.dwdr_r[std::size_t(e)]});
  }
  std::sort(r.begin(), r.end());
  return r;
}

/// Runs a shell command, returns its exit code; stdout+stderr go to `output`.
int run_command(const std::string& cmd, std::string* output = nullptr);

/// Starts `cmd` in the background, waits until the shell test `ready` holds (at most 60 s,
/// however slow the machine is to start it), then `after` seconds more, and kills it with
/// SIGKILL: a run killed mid-way, for the tests of what a killed run leaves.
void run_then_kill(const std::string& cmd, const std::string& ready, double after);

/// A fresh empty folder under the build tree's test scratch space.
std::string scratch_dir(const std::string& name);

std::string read_text(const std::string& path);
/// The rows of a CSV file of numbers (final.csv, a trajectory), its header line skipped. strtod:
/// a subnormal value (a velocity of 1e-310) is out of stod's range.
std::vector<std::vector<double>> csv_rows(const std::string& path);

}  // namespace cspm::test
