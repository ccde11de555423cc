// Which particles a boundary treatment acts on (METHOD.md section 3 leaves it open): a particle
// is a boundary particle of a wall when it is on the wall's gas side, closer than one local
// spacing dn_i = V_i^(1/D) to it, and its projection falls on the wall (within dn_i of an end).
#pragma once

#include <cmath>
#include <cspm/parallel.hpp>
#include <cspm/particles.hpp>
#include <cspm/wall.hpp>
#include <vector>

namespace cspm {

template <int Dim>
struct WallContact {
  Index particle = -1;
  int wall = -1;
  double distance = 0;                 // from the wall, on the gas side (< 0: behind it)
  double dn = 0;                       // local spacing V_i^(1/D)
  Vec<Dim> normal = Vec<Dim>::Zero();  // unit normal into the particle's side of the wall
  Vec<Dim> wall_velocity = Vec<Dim>::Zero();
};

/// Local particle spacing dn_i = V_i^(1/D) (1D: m_i / rho_i, METHOD.md Eq. 8-12 and 15-19).
template <int Dim>
double local_spacing(const Particles<Dim>& ps, Index i) {
  if constexpr (Dim == 1) return ps.volume(i);
  if constexpr (Dim == 2) return std::sqrt(ps.volume(i));
  return std::cbrt(ps.volume(i));
}

/// Contacts of owned particles with the walls at time t: every particle closer than reach x dn_i
/// to a wall's face it is on, or behind a one-sided wall (any depth; for a two-sided wall the
/// side is where the particle is, so "behind" is not defined), in particle order. A particle
/// near two walls appears twice.
template <int Dim>
void find_wall_contacts(const Particles<Dim>& ps, const std::vector<Wall<Dim>>& walls, double t,
                        double reach, std::vector<WallContact<Dim>>& out) {
  parallel_collect(ps.n_owned, out, [&](Index i, std::vector<WallContact<Dim>>& found) {
    const Vec<Dim> y = ps.x.col(i);
    const double dn = local_spacing(ps, i);
    for (std::size_t w = 0; w < walls.size(); ++w) {
      const Wall<Dim>& wall = walls[w];
      double d = wall.distance(y, t);
      Vec<Dim> n = wall.normal;
      if (wall.two_sided && d < 0) {
        d = -d;
        n = -n;
      }
      if (d >= reach * dn || !wall.covers(y, t, dn)) continue;
      found.push_back({i, int(w), d, dn, n, wall.velocity_at(t)});
    }
  });
}

}  // namespace cspm
