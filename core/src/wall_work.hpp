// Work done by the gas on moving walls (for the energy balance in summary.json): the integral
// over time of p_wall (v_B . -n) A, p_wall from the particles in contact with the wall.
#pragma once

#include <cspm/particles.hpp>
#include <cspm/wall.hpp>
#include <vector>

namespace cspm {

/// A moving wall takes energy from the gas at the rate p A v_B . (-n) (n into the gas): a
/// receding wall is worked on, an advancing one works. Each step adds, per moving wall, the sum
/// over the particles on its gas side within one local spacing dn_i of p_i dn_i^(D-1) v_B . (-n)
/// dt (the particle's share of the face); in 1D that is the particle next to the wall.
template <int Dim>
class WallWork {
 public:
  void observe(const Particles<Dim>& ps, const std::vector<Wall<Dim>>& walls, double t, double dt);
  double total() const { return work_; }
  bool any_moved() const { return moved_; }

 private:
  double work_ = 0;
  bool moved_ = false;
};

}  // namespace cspm
