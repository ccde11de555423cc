// What stabilizers and boundary treatments see of the run besides the particles: time, step,
// the walls, the scene's initial discontinuities and the kernel.
#pragma once

#include <cspm/discontinuity.hpp>
#include <cspm/kernel.hpp>
#include <cspm/wall.hpp>
#include <vector>

namespace cspm {

template <int Dim>
struct StepContext {
  double t = 0;   // time at the start of the step
  double dt = 0;  // step size
  /// The walls: a boundary treatment's own (those whose [wall.NAME] treatments name it, every
  /// wall by default; its contacts' wall indices refer to this list), every wall for the other
  /// families. The mirror ghosts in the particles and neighbours come from every wall.
  const std::vector<Wall<Dim>>* walls = nullptr;
  const std::vector<Discontinuity<Dim>>* discontinuities = nullptr;  // posed by the scene
  const Kernel<Dim>* kernel = nullptr;
};

}  // namespace cspm
