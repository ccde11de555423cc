// Stabilizer interface: extra rate terms (artificial viscosity, METHOD.md Eq. 28-29) and/or a
// correction after each step (velocity smoothing, Eq. 31) or of the initial state (Eq. 32).
#pragma once

#include <cspm/neighbours.hpp>
#include <cspm/particles.hpp>
#include <cspm/rates.hpp>
#include <cspm/step_context.hpp>
#include <map>
#include <string>

namespace cspm {

template <int Dim>
class Stabilizer {
 public:
  virtual ~Stabilizer() = default;
  /// Adds terms to out.dv and out.du of owned particles.
  virtual void add_rates(const Particles<Dim>& /*ps*/, const Neighbours<Dim>& /*nb*/,
                         Rates<Dim>& /*out*/, const StepContext<Dim>& /*ctx*/) {}
  /// Corrects the state after a completed step.
  virtual void after_step(Particles<Dim>& /*ps*/, const StepContext<Dim>& /*ctx*/) {}
  /// Corrects the initial state (before the first step).
  virtual void initialize(Particles<Dim>& /*ps*/, const StepContext<Dim>& /*ctx*/) {}
  virtual std::map<std::string, double> statistics() const { return {}; }
};

}  // namespace cspm
