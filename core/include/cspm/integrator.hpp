// Integrator interface: advances the particle state by one step dt in stages (METHOD.md
// section 6); the run computes the rates before each stage and closes the state after it.
#pragma once

#include <cspm/execution.hpp>
#include <cspm/particles.hpp>
#include <cspm/rates.hpp>
#include <cspm/state.hpp>

namespace cspm {

/// A step of an integrator is stages() stages. The run calls begin_step once, then for each
/// stage k: the rates at the current state, then stage(k, ...) for ranges of the owned particles
/// (in parallel), each range closed (p and c from the EOS, h from the density) as soon as it is
/// updated. An integrator keeps what it needs between stages in buffers of its own.
template <int Dim>
class Integrator {
 public:
  virtual ~Integrator() = default;
  /// Rate evaluations per step (for the CFL bound and cost reporting).
  virtual int stages() const = 0;
  /// Before the first stage of a step of size dt, with the state at its start (owned particles
  /// [0, ps.n_owned)): keep what the later stages need (y0 of a Runge-Kutta scheme).
  virtual void begin_step(const Particles<Dim>& /*ps*/, double /*dt*/) {}
  /// Stage k (0 <= k < stages()) for the owned particles [b, e): the new x, v, rho and u from
  /// the state and `rates` at it. Called at once from several threads for disjoint ranges: write
  /// only particles [b, e) and entries [b, e) of your own buffers.
  virtual void stage(int k, double dt, const Rates<Dim>& rates, Particles<Dim>& ps, Index b,
                     Index e) = 0;
  /// Its state between steps, for a checkpoint: reads or writes (a.loading()) every member a
  /// later step depends on (a multistep scheme's earlier rates), in one order both ways
  /// (state.hpp). What the deck sets need not be: a restarted run builds it from the same deck.
  virtual void state(StateArchive& /*a*/) {}
};

/// One step of `integrator` from the state ps, as the run takes it: for each stage, rates(ps,
/// out) (the rates of every owned particle), then the stage's update and close(ps, b, e) range
/// by range. For tests and tools that drive an integrator without a run.
template <int Dim, class RatesOf, class Close>
void take_step(Integrator<Dim>& integrator, Particles<Dim>& ps, double dt, Rates<Dim>& out,
               RatesOf&& rates, Close&& close) {
  integrator.begin_step(ps, dt);
  for (int k = 0; k < integrator.stages(); ++k) {
    rates(ps, out);
    for_each_range(ps.n_owned, [&](Index b, Index e) {
      integrator.stage(k, dt, out, ps, b, e);
      close(ps, b, e);
    });
  }
}

}  // namespace cspm
