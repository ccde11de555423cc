// Integrator interface: advances the particle state by one step dt (METHOD.md section 6).
// The integrator calls back into the System for rates and for the equation-of-state closure.
#pragma once

#include <cspm/particles.hpp>
#include <cspm/rates.hpp>

namespace cspm {

/// What an integrator may ask of the simulation.
template <int Dim>
class System {
 public:
  virtual ~System() = default;
  /// Rates of all owned particles at the state `ps` (neighbours, approximation, boundaries,
  /// stabilizers). May update flags, never the state. It appends the mirror ghosts to ps (rows
  /// beyond n_owned, so the arrays may move), and the run removes them when the step ends.
  virtual void rates(Particles<Dim>& ps, Rates<Dim>& out) = 0;
  /// Closes the state after rho and u changed: p and c from the EOS, h from the density.
  virtual void close(Particles<Dim>& ps) = 0;
  /// The same for the owned particles [begin, end) only, for an integrator that updates its
  /// state in for_each_range (execution.hpp) and closes each range as it goes: one pass and one
  /// region per stage. Threads call it at once for disjoint ranges (plugin ABI 7).
  virtual void close(Particles<Dim>& ps, Index begin, Index end) = 0;
};

template <int Dim>
class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual void step(Particles<Dim>& ps, double dt, System<Dim>& system) = 0;
  /// Rate evaluations per step (for the CFL bound and cost reporting).
  virtual int stages() const = 0;
};

}  // namespace cspm
