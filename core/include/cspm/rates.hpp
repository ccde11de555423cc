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

  void resize(Index n) {
    grad_v.assign(std::size_t(n), Mat<Dim>::Zero());
    grad_p.setZero(Dim, n);
    div_v.setZero(n);
    drho.setZero(n);
    du.setZero(n);
    dv.setZero(Dim, n);
  }

  /// Sizes every array to n without zeroing, for a caller that writes every value before reading
  /// it (the time loop: the approximation fills grad_v and grad_p, the rates loop the rest).
  void size_for_overwrite(Index n) {
    if (grad_v.size() != std::size_t(n)) grad_v.resize(std::size_t(n));
    if (grad_p.cols() != n) grad_p.resize(Dim, n);
    if (div_v.size() != n) div_v.resize(n);
    if (drho.size() != n) drho.resize(n);
    if (du.size() != n) du.resize(n);
    if (dv.cols() != n) dv.resize(Dim, n);
  }
};

}  // namespace cspm
