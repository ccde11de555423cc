// Stabilizer interface: extra rate terms (artificial viscosity, METHOD.md Eq. 28-29) and/or a
// correction after each step (velocity smoothing, Eq. 31) or of the initial state (Eq. 32).
#pragma once

#include <cspm/neighbours.hpp>
#include <cspm/particles.hpp>
#include <cspm/rates.hpp>
#include <cspm/state.hpp>
#include <cspm/step_context.hpp>
#include <map>
#include <optional>
#include <string>

namespace cspm {

/// A neighbour set of a stabilizer's own for after_step: smoothing lengths scale x h, and the
/// pair data it carries.
struct NeighbourRequest {
  double scale = 1;
  PairData what = PairData::values;
};

template <int Dim>
class Stabilizer {
 public:
  virtual ~Stabilizer() = default;
  /// Adds terms to out.dv and out.du of owned particles.
  virtual void add_rates(const Particles<Dim>& /*ps*/, const Neighbours<Dim>& /*nb*/,
                         Rates<Dim>& /*out*/, const StepContext<Dim>& /*ctx*/) {}
  /// The neighbour set after_step needs, if any: asked once, when the run is set up. The run
  /// builds it at the end of every step with the walls applied as in the rates: mirror ghosts
  /// in ps behind n_owned, no pair through a plate.
  virtual std::optional<NeighbourRequest> step_neighbours() const { return std::nullopt; }
  /// Corrects the state of the owned particles after a completed step; nb is the set
  /// step_neighbours asked for (else empty). It may change v, rho and u: after the
  /// stabilizers the core computes p, c and h again from rho and u (EOS, h law).
  virtual void after_step(Particles<Dim>& /*ps*/, const Neighbours<Dim>& /*nb*/,
                          const StepContext<Dim>& /*ctx*/) {}
  /// Corrects the initial state (before the first step).
  virtual void initialize(Particles<Dim>& /*ps*/, const StepContext<Dim>& /*ctx*/) {}
  virtual std::map<std::string, double> statistics() const { return {}; }
  /// Its state between steps, for a checkpoint: reads or writes (a.loading()) every member a
  /// later step, statistics() or the end of the run depends on, in one order both ways (state.hpp).
  /// What the deck sets need not be: a restarted run builds the plugin from the same deck first.
  virtual void state(StateArchive& /*a*/) {}
};

}  // namespace cspm
