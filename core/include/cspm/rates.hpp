// Time derivatives of the Lagrangian Euler equations (METHOD.md Eq. 1-3) and the gradients
// they are assembled from: Drho/Dt = -rho div v, Dv/Dt = -grad p / rho, Du/Dt = -(p/rho) div v.
#pragma once

#include <cspm/types.hpp>
#include <vector>

namespace cspm {

template <int Dim>
struct Rates {
  std::vector<Mat<Dim>> grad_v;  // grad_v[i](l, k) = d v_k / d x_l at particle i
  Points<Dim> grad_p;            // grad p at particle i
  Scalars div_v;                 // trace of grad_v (boundary treatments may replace parts)
  Scalars drho, du;              // Drho/Dt, Du/Dt
  Points<Dim> dv;                // Dv/Dt

  /// n particles, every value 0 (the run sizes its rates itself, without zeroing).
  void resize(Index n) {
    grad_v.assign(std::size_t(n), Mat<Dim>::Zero());
    for (auto* a : {&grad_p, &dv}) a->setZero(Dim, n);
    for (auto* a : {&div_v, &drho, &du}) a->setZero(n);
  }
};

}  // namespace cspm
