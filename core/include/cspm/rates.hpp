// Time derivatives of the Lagrangian Euler equations (METHOD.md Eq. 1-3) and the gradients
// they are assembled from: Drho/Dt = -rho div v, Dv/Dt = -grad p / rho, Du/Dt = -(p/rho) div v.
#pragma once

#include <algorithm>
#include <cspm/big_vector.hpp>
#include <cspm/types.hpp>

namespace cspm {

template <int Dim>
struct Rates {
  BigVector<Mat<Dim>> grad_v;  // grad_v[i](l, k) = d v_k / d x_l at particle i
  Points<Dim> grad_p;          // grad p at particle i
  Scalars div_v;               // trace of grad_v (boundary treatments may replace parts)
  Scalars drho, du;            // Drho/Dt, Du/Dt
  Points<Dim> dv;              // Dv/Dt

  void resize(Index n) {
    size_for_overwrite(n);
    std::fill(grad_v.begin(), grad_v.end(), Mat<Dim>::Zero());
    for (auto* a : {&grad_p, &dv}) a->setZero();
    for (auto* a : {&div_v, &drho, &du}) a->setZero();
  }

  /// Sizes every array to n without zeroing, for a caller that writes every value before reading
  /// it (the time loop: the approximation fills grad_v and grad_p, the rates loop the rest).
  void size_for_overwrite(Index n) {
    grad_v.resize(std::size_t(n));
    resize_big(grad_p, Dim, n);
    resize_big(div_v, n, 1);
    resize_big(drho, n, 1);
    resize_big(du, n, 1);
    resize_big(dv, Dim, n);
  }
};

}  // namespace cspm
