// Micro-benchmark set-up: a jittered 2D lattice of gas particles (h = 1.3 spacings, about 21
// neighbours, as the 2D explosion decks) and the built-in plugins made by name.
#pragma once

#include <cmath>
#include <cspm/deck.hpp>
#include <cspm/neighbours.hpp>
#include <cspm/particles.hpp>
#include <cspm/registry.hpp>
#include <cspm_internal/loader.hpp>
#include <cspm_internal/neighbour_store.hpp>
#include <memory>
#include <random>
#include <string>

namespace cspm::bench {

/// Creates plugin `name` of Iface's family in 2D with parameters from "key = value" lines.
template <template <int> class Iface>
std::unique_ptr<Iface<2>> make(const std::string& name, const std::string& params = "") {
  static const bool loaded = [] {
    PluginLoader::instance().load_all();
    return true;
  }();
  (void)loaded;
  const Deck deck = Deck::from_ini_text("[p]\n" + params, "bench");
  const auto& reg = Registry::instance();
  const auto& e = reg.lookup(FamilyOf<Iface>::name, name, 2, "bench");
  return reg.create<Iface, 2>(e, deck.params("p", e.params));
}

/// per_axis^2 particles of spacing dx = 1 / per_axis, jittered by 0.1 dx, with smooth
/// density, pressure and velocity fields.
inline Particles<2> lattice(int per_axis) {
  std::mt19937 gen(7);
  const double dx = 1.0 / per_axis;
  std::uniform_real_distribution<double> jitter(-0.1 * dx, 0.1 * dx);
  Particles<2> ps;
  ps.resize(Index(per_axis) * per_axis);
  for (Index i = 0; i < ps.size(); ++i) {
    const double x = double(i % per_axis) * dx + jitter(gen), y = double(i / per_axis) * dx;
    ps.x.col(i) << x, y + jitter(gen);
    ps.v.col(i) << std::sin(3 * x), std::cos(2 * y);
    ps.rho[i] = 1.0 + 0.2 * std::sin(5 * x + y);
    ps.m[i] = dx * dx;
    ps.p[i] = 1.0 + 0.5 * std::cos(4 * y);
    ps.u[i] = 2.5 * ps.p[i] / ps.rho[i];
    ps.c[i] = std::sqrt(1.4 * ps.p[i] / ps.rho[i]);
    ps.h[i] = 1.3 * dx;
  }
  return ps;
}

/// Particles with their main neighbour set and its pair gradients, as in a rate evaluation.
struct Scene {
  Particles<2> ps;
  std::unique_ptr<Kernel<2>> kernel = make<Kernel>("cubic_spline");
  std::unique_ptr<NeighbourSearch<2>> search = make<NeighbourSearch>("cell_list");
  NeighbourStore<2> nb;

  explicit Scene(int per_axis) : ps(lattice(per_axis)) {
    build_rows(*search, ps.x, ps.h, kernel->support(), ps.size(), nb);
    nb.compute_pairs(ps.x, ps.h, *kernel, PairData::gradients);
  }
};

/// Lattice sizes: 100^2 = 10^4 and 316^2 = 10^5 particles.
#define CSPM_BENCH_SIZES Arg(100)->Arg(316)->Unit(benchmark::kMicrosecond)

}  // namespace cspm::bench
