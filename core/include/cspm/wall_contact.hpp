// Which particles a boundary treatment acts on (METHOD.md section 3 leaves it open): a particle
// is a boundary particle of a wall when it is on the wall's gas side, closer than one local
// spacing dn_i = V_i^(1/D) to it, and its projection falls on the wall (within dn_i of an end).
#pragma once

#include <algorithm>
#include <cmath>
#include <cspm/execution.hpp>
#include <cspm/particles.hpp>
#include <cspm/wall.hpp>
#include <cstdint>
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

/// The most particles screen_near takes at a time.
inline constexpr Index kScreenBlock = 256;

/// dn[k] = local_spacing(ps, i0 + k) for k < len; returns the largest.
template <int Dim>
double local_spacings(const Particles<Dim>& ps, Index i0, Index len, double* dn) {
  for (Index k = 0; k < len; ++k) dn[k] = local_spacing(ps, i0 + k);
  double dn_max = 0;
#pragma omp simd reduction(max : dn_max)
  for (Index k = 0; k < len; ++k) dn_max = std::max(dn_max, dn[k]);
  return dn_max;
}

/// near[k] |= bit for each particle i0 + k (k < len <= kScreenBlock) that may be closer than
/// reach x dn[k] to the wall's face it is on at time t, or behind a one-sided wall: every
/// particle the exact test (Wall::distance) finds, and a few within screen_tolerance more, from
/// signed distances in a loop that vectorises (dn from local_spacings, dn_max its largest).
template <int Dim, class Mask>
void screen_near(const Particles<Dim>& ps, const Wall<Dim>& wall, double t, double reach, Index i0,
                 Index len, const double* dn, double dn_max, Mask bit, Mask* near) {
  double d[kScreenBlock];
  const Vec<Dim> s = wall.shift(t);
  wall.distances_at(ps.x.data() + Dim * i0, len, s, d);
  const double tol = wall.screen_tolerance(s, reach * dn_max);
  for (Index k = 0; k < len; ++k)
    near[k] |= ((wall.two_sided ? std::abs(d[k]) : d[k]) < reach * dn[k] + tol) ? bit : Mask(0);
}

/// found(contact) for each contact of the owned particles of block `block` (particles from
/// block x kScreenBlock) with the walls at time t, as find_wall_contacts defines them, in its
/// order. The block is screened wall by wall (bit w of near[k]: particle k may touch wall w),
/// then the exact test where a particle may (every particle through the exact test would cost
/// more than the screen).
template <int Dim, class Found>
void block_wall_contacts(const Particles<Dim>& ps, const std::vector<Wall<Dim>>& walls, double t,
                         double reach, Index block, Found&& found) {
  constexpr std::size_t kScreened = 32;  // walls past these take the exact test everywhere
  const Index i0 = block * kScreenBlock, len = std::min(kScreenBlock, ps.n_owned - i0);
  double dn[kScreenBlock];
  std::uint32_t near[kScreenBlock] = {};
  const double dn_max = local_spacings(ps, i0, len, dn);
  for (std::size_t w = 0; w < std::min(walls.size(), kScreened); ++w)
    screen_near(ps, walls[w], t, reach, i0, len, dn, dn_max, std::uint32_t(1) << w, near);
  for (Index k = 0; k < len; ++k) {
    if (near[k] == 0 && walls.size() <= kScreened) continue;
    const Index i = i0 + k;
    const Vec<Dim> y = ps.x.col(i);
    for (std::size_t w = 0; w < walls.size(); ++w) {
      if (w < kScreened && !(near[k] >> w & 1)) continue;
      const Wall<Dim>& wall = walls[w];
      double dist = wall.distance(y, t);
      Vec<Dim> nrm = wall.normal;
      if (wall.two_sided && dist < 0) {
        dist = -dist;
        nrm = -nrm;
      }
      if (dist >= reach * dn[k] || !wall.covers(y, t, dn[k])) continue;
      found(WallContact<Dim>{i, int(w), dist, dn[k], nrm, wall.velocity_at(t)});
    }
  }
}

/// How many blocks of kScreenBlock particles n owned particles make.
inline Index wall_contact_blocks(Index n) {
  return (n + kScreenBlock - 1) / kScreenBlock;
}

/// Contacts of owned particles with the walls at time t: every particle closer than reach x dn_i
/// to a wall's face it is on, or behind a one-sided wall (any depth; for a two-sided wall the
/// side is where the particle is, so "behind" is not defined), in particle order. A particle
/// near two walls appears twice.
template <int Dim>
void find_wall_contacts(const Particles<Dim>& ps, const std::vector<Wall<Dim>>& walls, double t,
                        double reach, std::vector<WallContact<Dim>>& out) {
  collect(wall_contact_blocks(ps.n_owned), out, [&](Index block, auto& list) {
    block_wall_contacts(ps, walls, t, reach, block,
                        [&](const WallContact<Dim>& c) { list.push_back(c); });
  });
}

/// act(c, tally) for every contact c of find_wall_contacts, in parallel, once its block's
/// contacts are found (no list of them all is made): act may change c's particle and the tally
/// (a T with +=) only. Returns `tally` plus the tallies of the ranges of blocks, joined in
/// order (as reduce, with up to one range per block: a block is a few hundred particles).
template <int Dim, class T, class Act>
T for_each_wall_contact(const Particles<Dim>& ps, const std::vector<Wall<Dim>>& walls, double t,
                        double reach, T tally, Act&& act) {
  const auto blocks = [&](Index b, Index e) {
    static thread_local std::vector<WallContact<Dim>> found;  // a block's (kept between calls)
    T mine{};
    for (; b < e; ++b) {
      found.clear();
      block_wall_contacts(ps, walls, t, reach, b,
                          [&](const WallContact<Dim>& c) { found.push_back(c); });
      for (const WallContact<Dim>& c : found) act(c, mine);
    }
    return mine;
  };
  const Index n = wall_contact_blocks(ps.n_owned);
  return detail::reduce_in(n, n, std::move(tally), blocks, [](T a, const T& b) {
    a += b;
    return a;
  });
}

}  // namespace cspm
