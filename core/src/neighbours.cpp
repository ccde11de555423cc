// Pair geometry and kernel values cached per neighbour entry, computed once per step and shared
// by the approximation and the stabilizers (grad_i W_ij = dW/dr (x_i - x_j) / r).
#include <cspm/neighbours.hpp>

namespace cspm {

template <int Dim>
void Neighbours<Dim>::compute_geometry(const Points<Dim>& x, const Scalars& h) {
  const Index n = entries();
  dx.resize(Dim, n);
  r.resize(std::size_t(n));
  hij.resize(std::size_t(n));
  const Index rows_n = rows();
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < rows_n; ++i) {
    for (Index e = offset[std::size_t(i)]; e < offset[std::size_t(i) + 1]; ++e) {
      const Index k = j[std::size_t(e)];
      dx.col(e) = x.col(i) - x.col(k);
      r[std::size_t(e)] = dx.col(e).norm();
      hij[std::size_t(e)] = 0.5 * (h[i] + h[k]);
    }
  }
}

template <int Dim>
void Neighbours<Dim>::compute_kernel(const Kernel<Dim>& kernel) {
  const Index n = entries();
  w.resize(std::size_t(n));
  dwdr.resize(std::size_t(n));
  kernel.evaluate(r.data(), hij.data(), w.data(), dwdr.data(), n);
  gradw.resize(Dim, n);
#pragma omp parallel for schedule(static)
  for (Index e = 0; e < n; ++e) {
    const double re = r[std::size_t(e)];
    gradw.col(e) = re > 0 ? Vec<Dim>(dx.col(e) * (dwdr[std::size_t(e)] / re)) : Vec<Dim>::Zero();
  }
}

template struct Neighbours<1>;
template struct Neighbours<2>;
template struct Neighbours<3>;

}  // namespace cspm
