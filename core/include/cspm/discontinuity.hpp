// An initial discontinuity a scene poses (the tube's inner edge, the explosion's circle): its
// signed distance function and the states on either side, for Eq. 32 initial smoothing.
#pragma once

#include <cspm/types.hpp>
#include <functional>

namespace cspm {

template <int Dim>
struct Discontinuity {
  /// Signed distance from the discontinuity: < 0 on the inner (left) side, > 0 outside.
  std::function<double(const Vec<Dim>&)> distance;
  double rho_in = 0, u_in = 0, rho_out = 0, u_out = 0;  // density and internal energy
  double spacing_in = 0, spacing_out = 0;               // particle spacing either side
};

}  // namespace cspm
