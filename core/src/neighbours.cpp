// Pair geometry and kernel values cached per neighbour entry, computed once per rate evaluation
// and shared by the approximation and the stabilizers (grad_i W_ij = dW/dr (x_i - x_j) / r).
#include <cmath>
#include <cspm/execution.hpp>
#include <cspm/neighbours.hpp>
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

/// Contiguous ranges of rows in parallel, in blocks of whole rows of about kPairBlock entries:
/// r_ij^2, h_ij of a block gathered into scratch of the thread's, then pair_data straight into the
/// entry arrays.
template <int Dim>
void pair_pass(Neighbours<Dim>& nb, const Points<Dim>& x, const Scalars& h,
               const Kernel<Dim>& kernel, PairData what) {
  const Index rows = nb.rows();
  const double* xs = x.data();
  const double* hs = h.data();
  const Index* off = nb.offset.data();
  const NeighbourIndex* js = nb.j.data();
  double* data = what == PairData::gradients ? nb.dwdr_r.data() : nb.w.data();
  for_each_range(rows, [&](Index first, Index last) {
    thread_local std::vector<double> scratch;  // grown to the largest block once per thread
    while (first < last) {
      const Index end = pair_block_end(off, first, last);
      const Index b = off[first], len = off[end] - b;
      if (scratch.size() < std::size_t(4 * len)) scratch.resize(std::size_t(4 * len));
      double *r2 = scratch.data(), *hh = r2 + len;
      pair_geometry<Dim>(xs, hs, off + 1, js, first, end, b, r2, hh);
      pair_data(kernel, what, r2, hh, len, hh + len, data + b);
      first = end;
    }
  });
}

}  // namespace

template <int Dim>
void pair_data(const Kernel<Dim>& kernel, PairData what, double* r2, const double* hij, Index n,
               double* scratch, double* out) {
  // A loop of its own, so that the square roots run on full vectors (in a gather loop they
  // were scalar: half of the pass's time).
  for (Index k = 0; k < n; ++k) r2[k] = std::sqrt(r2[k]);
  const double* r = r2;
  if (what == PairData::values) {
    kernel.evaluate(r, hij, out, scratch, n);
    return;
  }
  double* dw = scratch + n;
  kernel.evaluate(r, hij, scratch, dw, n);
  for (Index k = 0; k < n; ++k) {
    const bool pos = r[k] > 0;  // selects only, no conditional division: vectorises
    const double q = dw[k] / (pos ? r[k] : 1.0);
    out[k] = pos ? q : 0.0;
  }
}

template <int Dim>
void Neighbours<Dim>::compute_pairs(const Points<Dim>& x, const Scalars& h,
                                    const Kernel<Dim>& kernel, PairData what) {
  const std::size_t n = j.size();
  this->x = &x;
  (what == PairData::gradients ? dwdr_r : w).resize(n);  // capacity kept: no page faults
  pair_pass(*this, x, h, kernel, what);
}

template void pair_data(const Kernel<1>&, PairData, double*, const double*, Index, double*,
                        double*);
template void pair_data(const Kernel<2>&, PairData, double*, const double*, Index, double*,
                        double*);
template void pair_data(const Kernel<3>&, PairData, double*, const double*, Index, double*,
                        double*);
template struct Neighbours<1>;
template struct Neighbours<2>;
template struct Neighbours<3>;

}  // namespace cspm
