// Boundary treatment interface for solid walls (METHOD.md section 3): it may replace parts of
// the velocity gradient of particles next to a wall, and correct velocities/positions after a step.
#pragma once

#include <cspm/neighbours.hpp>
#include <cspm/particles.hpp>
#include <cspm/rates.hpp>
#include <cspm/step_context.hpp>
#include <map>
#include <string>

namespace cspm {

template <int Dim>
class BoundaryTreatment {
 public:
  virtual ~BoundaryTreatment() = default;
  /// Called after the approximation filled grad_v/grad_p and before div_v is taken.
  virtual void modify_gradients(const Particles<Dim>& /*ps*/, const Neighbours<Dim>& /*nb*/,
                                Rates<Dim>& /*out*/, const StepContext<Dim>& /*ctx*/) {}
  /// Called after each completed step (zero normal velocity, elastic impact).
  virtual void after_step(Particles<Dim>& /*ps*/, const StepContext<Dim>& /*ctx*/) {}
  virtual std::map<std::string, double> statistics() const { return {}; }
};

}  // namespace cspm
