// What stabilizers and boundary treatments see of the run besides the particles: time, step,
// the walls, the scene's initial discontinuities, the kernel, and a neighbour set of their own
// on request (with the walls applied as in the rates).
#pragma once

#include <cspm/discontinuity.hpp>
#include <cspm/kernel.hpp>
#include <cspm/neighbours.hpp>
#include <cspm/particles.hpp>
#include <cspm/wall.hpp>
#include <vector>

namespace cspm {

/// The run's neighbour search with the walls applied as for the rates: the mirror ghosts (if the
/// run uses them) and no pairs through a finite plate.
template <int Dim>
class WallAwareSearch {
 public:
  virtual ~WallAwareSearch() = default;
  /// Appends the ghosts of ps's owned particles (at time t) to ps, rows beyond ps.n_owned (the
  /// arrays may move; the run removes the rows after the stabilizer or treatment), and puts
  /// into out the rows (offset, j) of the owned particles among them all, with smoothing length
  /// scale x h and the pair data `what` of the run's kernel (as Neighbours::compute_pairs with
  /// scale x h).
  virtual void build(Particles<Dim>& ps, double t, double scale, PairData what,
                     Neighbours<Dim>& out) = 0;
};

template <int Dim>
struct StepContext {
  double t = 0;   // time at the start of the step
  double dt = 0;  // step size
  const std::vector<Wall<Dim>>* walls = nullptr;
  const std::vector<Discontinuity<Dim>>* discontinuities = nullptr;  // posed by the scene
  const Kernel<Dim>* kernel = nullptr;
  WallAwareSearch<Dim>* wall_search = nullptr;  // a neighbour set of their own (set by the run)
};

}  // namespace cspm
