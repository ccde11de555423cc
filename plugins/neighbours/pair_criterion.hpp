// The neighbour criterion shared by every search of this library, so that all of them return
// bit-for-bit the same rows: j != i and |x_i - x_j| < support * (h_i + h_j) / 2.
#pragma once

namespace cspm::neighbours {

/// True when the particles at xi, xj (Dim coordinates each) with smoothing lengths hi, hj are
/// neighbours. Compares squared distances; the caller excludes j == i.
template <int Dim>
inline bool within_support(const double* xi, const double* xj, double hi, double hj,
                           double support) {
  double r2 = 0.0;
  for (int d = 0; d < Dim; ++d) {
    const double dx = xi[d] - xj[d];
    r2 += dx * dx;
  }
  const double reach = support * 0.5 * (hi + hj);
  return r2 < reach * reach;
}

}  // namespace cspm::neighbours
