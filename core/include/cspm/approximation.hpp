// Approximation interface: how gradients are computed from neighbours (standard SPH, CSPM).
// Fills grad_v and grad_p of Rates (METHOD.md section 4, Eq. 23-27 for CSPM).
#pragma once

#include <cspm/neighbours.hpp>
#include <cspm/particles.hpp>
#include <cspm/rates.hpp>
#include <cspm/state.hpp>
#include <map>
#include <string>

namespace cspm {

template <int Dim>
class Approximation {
 public:
  virtual ~Approximation() = default;
  /// Computes out.grad_v and out.grad_p for particles [0, ps.n_owned).
  virtual void gradients(const Particles<Dim>& ps, const Neighbours<Dim>& nb, Rates<Dim>& out) = 0;
  /// Counters reported in summary.json (e.g. singular-matrix fallbacks).
  virtual std::map<std::string, double> statistics() const { return {}; }
  /// Its state between steps, for a checkpoint: reads or writes (a.loading()) every member a
  /// later step, statistics() or the end of the run depends on, in one order both ways (state.hpp).
  /// What the deck sets need not be: a restarted run builds the plugin from the same deck first.
  virtual void state(StateArchive& /*a*/) {}
};

}  // namespace cspm
