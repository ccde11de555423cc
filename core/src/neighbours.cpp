// Pair geometry and kernel values cached per neighbour entry, computed once per rate evaluation
// and shared by the approximation and the stabilizers (grad_i W_ij = dW/dr (x_i - x_j) / r).
#include <cmath>
#include <cspm/neighbours.hpp>
#include <cspm/parallel.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace cspm {

void check_neighbour_points(Index points, const char* who) {
  if (points > kMaxNeighbourPoints)
    throw std::length_error(std::string(who) + ": " + std::to_string(points) +
                            " points, more than the " + std::to_string(kMaxNeighbourPoints) +
                            " that neighbour rows can index");
}

namespace {

/// Entries are taken in blocks of whole rows of about kBlock entries (each thread its own
/// contiguous rows): r_ij, h_ij into per-thread scratch, one kernel call per block, then
/// dW/dr / r or W straight into the entry arrays. Elementwise, so blocks never change a result.
constexpr Index kBlock = 256;

template <int Dim, bool Grads>
void pair_pass(Neighbours<Dim>& nb, const Points<Dim>& x, const Scalars& h,
               const Kernel<Dim>& kernel) {
  const Index rows = nb.rows();
  const double* xs = x.data();
  const double* hs = h.data();
  const Index* off = nb.offset.data();
  const NeighbourIndex* js = nb.j.data();
  double* fs = Grads ? nb.dwdr_r.data() : nullptr;
  double* ws = Grads ? nullptr : nb.w.data();
  parallel_region([&](int t, int nt) {
    thread_local std::vector<double> scratch;  // grown to the largest block once per thread
    const Index last = rows * (t + 1) / nt;
    for (Index first = rows * t / nt; first < last;) {
      Index end = first + 1;
      while (end < last && off[end + 1] - off[first] <= kBlock) ++end;
      const Index b = off[first], len = off[end] - b;
      if (scratch.size() < std::size_t(4 * len)) scratch.resize(std::size_t(4 * len));
      double *r = scratch.data(), *hh = r + len, *wk = hh + len, *dw = wk + len;
      for (Index i = first; i < end; ++i) {
        const double* xi = xs + Dim * i;
        const double hi = hs[i];
        for (Index e = off[i]; e < off[i + 1]; ++e) {
          const Index j = js[e], k = e - b;
          double r2 = 0;
          for (int d = 0; d < Dim; ++d) {
            const double dd = xi[d] - xs[Dim * j + d];
            r2 += dd * dd;
          }
          r[k] = r2;
          hh[k] = 0.5 * (hi + hs[j]);
        }
      }
      // A loop of its own, so that the square roots run on full vectors (in the gather loop
      // above they were scalar: half of the pass's time).
      for (Index k = 0; k < len; ++k) r[k] = std::sqrt(r[k]);
      kernel.evaluate(r, hh, Grads ? wk : ws + b, dw, len);
      if constexpr (Grads) {
        for (Index k = 0; k < len; ++k) {
          const bool pos = r[k] > 0;  // selects only, no conditional division: vectorises
          const double q = dw[k] / (pos ? r[k] : 1.0);
          fs[b + k] = pos ? q : 0.0;
        }
      }
      first = end;
    }
  });
}

}  // namespace

template <int Dim>
void Neighbours<Dim>::compute_pairs(const Points<Dim>& x, const Scalars& h,
                                    const Kernel<Dim>& kernel, PairData what) {
  const std::size_t n = j.size();
  this->x = &x;
  if (what == PairData::gradients) {
    dwdr_r.resize(n);  // std::vector keeps its capacity: no page faults as n varies
    pair_pass<Dim, true>(*this, x, h, kernel);
  } else {
    w.resize(n);
    pair_pass<Dim, false>(*this, x, h, kernel);
  }
}

template struct Neighbours<1>;
template struct Neighbours<2>;
template struct Neighbours<3>;

}  // namespace cspm
