// Boundary treatment interface for solid walls (METHOD.md section 3): it may replace parts of
// the velocity gradient of particles next to a wall, and correct velocities/positions after a
// step, in bulk or contact by contact (the core finds each treatment's contacts).
#pragma once

#include <cspm/neighbours.hpp>
#include <cspm/particles.hpp>
#include <cspm/rates.hpp>
#include <cspm/state.hpp>
#include <cspm/step_context.hpp>
#include <cspm/wall_contact.hpp>
#include <map>
#include <string>
#include <vector>

namespace cspm {

template <int Dim>
class BoundaryTreatment {
 public:
  virtual ~BoundaryTreatment() = default;
  /// Called after the approximation filled grad_v/grad_p and before div_v is taken.
  virtual void modify_gradients(const Particles<Dim>& /*ps*/, const Neighbours<Dim>& /*nb*/,
                                Rates<Dim>& /*out*/, const StepContext<Dim>& /*ctx*/) {}
  /// Called after each completed step, on the whole state. It and after_contact may change x, v
  /// and u (and rho) of the particles they flag kFlagBoundary; the core then closes those: p and
  /// c from the EOS, h from rho.
  virtual void after_step(Particles<Dim>& /*ps*/, const StepContext<Dim>& /*ctx*/) {}

  /// The per-contact hook. A reach > 0 (in local spacings, wall_contact.hpp) asks the core to
  /// find the treatment's contacts with its walls at t + dt after each step, after after_step,
  /// and to call after_contact for each; 0: no such calls. Asked once, before the run.
  virtual double contact_reach() const { return 0; }
  /// One contact (c.wall indexes *ctx.walls). Called in parallel over particles, a particle's
  /// contacts one after the other on one thread: it may change particle c.particle only. Returns
  /// the events it counts, bit k for contact_events()[k]; the core sums them into statistics
  /// as "<treatment>_<event>", the same on any thread count.
  virtual unsigned after_contact(Particles<Dim>& /*ps*/, const WallContact<Dim>& /*c*/,
                                 const StepContext<Dim>& /*ctx*/) {
    return 0;
  }
  /// The names of after_contact's event bits, at most kContactEvents (asked once).
  virtual std::vector<std::string> contact_events() const { return {}; }
  static constexpr std::size_t kContactEvents = 8;
  virtual std::map<std::string, double> statistics() const { return {}; }
  /// Its state between steps, for a checkpoint: reads or writes (a.loading()) every member a
  /// later step, statistics() or the end of the run depends on, in one order both ways (state.hpp).
  /// What the deck sets need not be: a restarted run builds the plugin from the same deck first.
  virtual void state(StateArchive& /*a*/) {}
};

}  // namespace cspm
