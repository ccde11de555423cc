// Equation of state interface: pressure and sound speed from density and internal energy.
// The ideal gas (METHOD.md Eq. 5 and Eq. 30) is a plugin.
#pragma once

#include <cspm/particles.hpp>
#include <optional>

namespace cspm {

template <int Dim>
class EquationOfState {
 public:
  virtual ~EquationOfState() = default;
  virtual double pressure(double rho, double u) const = 0;
  virtual double sound_speed(double rho, double u) const = 0;
  virtual double internal_energy(double rho, double p) const = 0;
  /// gamma when the gas is ideal (exact solutions need it), nothing otherwise.
  virtual std::optional<double> ideal_gamma() const { return std::nullopt; }

  /// p and c of particles [begin, end) from rho and u, on the calling thread: the core calls it
  /// from each thread of a region for that thread's particles (no region inside, please).
  virtual void update(Particles<Dim>& ps, Index begin, Index end) const {
    for (Index i = begin; i < end; ++i) {
      ps.p[i] = pressure(ps.rho[i], ps.u[i]);
      ps.c[i] = sound_speed(ps.rho[i], ps.u[i]);
    }
  }
};

}  // namespace cspm
