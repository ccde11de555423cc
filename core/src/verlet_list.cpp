// Verlet list (verlet_list.hpp): validity check, candidate build, and the per-update filter of
// the candidates into exact rows (one pass into per-thread buffers, then concatenated).
#include <omp.h>

#include <algorithm>
#include <cspm/big_vector.hpp>
#include <cspm/parallel.hpp>
#include <cspm/thread_rows.hpp>
#include <cspm/verlet_list.hpp>
#include <vector>

namespace cspm {

template <int Dim>
bool VerletList<Dim>::valid(const Points<Dim>& x, const Scalars& h, double support, double skin,
                            Index rows, long layout) const {
  if (!(skin > 0) || layout != layout_ || x.cols() != x0_.cols() || candidates_.rows() != rows)
    return false;
  // A pair (i, j) outside the candidates had r0 >= support (1 + skin) h0_ij, and r >= r0 - d_i -
  // d_j: it stays out while every point moved d_i <= support/2 ((1 + skin) h0_i - h_i). 0.999: a
  // margin for the rounding of the squared-distance criterion.
  const Index n = x.cols();
  const double half = 0.5 * 0.999 * support;
  const auto count = [&](Index b, Index e) {
    long violations = 0;
    for (Index i = b; i < e; ++i) {
      const double allowed = half * ((1 + skin) * h0_[i] - h[i]);
      violations += !(allowed > 0 && (x.col(i) - x0_.col(i)).squaredNorm() <= allowed * allowed);
    }
    return violations;
  };
  return parallel_reduce(n, 0L, count, [](long a, long b) { return a + b; }) == 0;
}

template <int Dim>
void VerletList<Dim>::update(NeighbourSearch<Dim>& search, const Points<Dim>& x, const Scalars& h,
                             double support, double skin, Index rows, long layout,
                             Neighbours<Dim>& out, const PairFilter* filter) {
  ++updates_;
  if (!valid(x, h, support, skin, rows, layout)) {
    search.build(x, h, support * (1 + skin), rows, candidates_);
    resize_big(x0_, Dim, x.cols());
    resize_big(h0_, h.size(), 1);
    parallel_chunks(x.cols(), [&](Index b, Index e) {  // each thread copies what it checks
      x0_.middleCols(b, e - b) = x.middleCols(b, e - b);
      h0_.segment(b, e - b) = h.segment(b, e - b);
    });
    layout_ = layout;
    ++builds_;
  }
  const double half = 0.5 * support;
  // One pass into per-thread buffers (contiguous row ranges), then their concatenation.
  out.offset.resize(std::size_t(rows) + 1);
  out.offset[0] = 0;
  const int threads = omp_get_max_threads();
  if (buffers_.size() < std::size_t(threads)) buffers_.resize(std::size_t(threads));
  base_.assign(std::size_t(threads) + 1, 0);
  parallel_region([&](int t, int nt) {
    // Locals of the thread: nothing in the loops below is reloaded from the shared frame.
    const double* xs = x.data();
    const double* hs = h.data();
    const Index* co = candidates_.offset.data();
    const NeighbourIndex* cj = candidates_.j.data();
    Index* off = out.offset.data();
    const Index first = rows * t / nt, last = rows * (t + 1) / nt;
    BigVector<NeighbourIndex>& buf = buffers_[std::size_t(t)];
    buf.resize(std::size_t(co[last] - co[first]));  // at most every candidate
    NeighbourIndex* to = buf.data();
    Index k = 0;
    for (Index i = first; i < last; ++i) {
      const double* xi = xs + Dim * i;
      const double hi = hs[i];
      // Whether candidate j is a neighbour: the criterion of neighbours.hpp. Every candidate
      // is written and kept only if it passes (k advances then): no branch per candidate.
      const auto within = [&](NeighbourIndex j) {
        const double* xj = xs + Dim * Index(j);
        double r2 = 0;
        for (int d = 0; d < Dim; ++d) r2 += (xi[d] - xj[d]) * (xi[d] - xj[d]);
        const double reach = half * (hi + hs[j]);
        return r2 < reach * reach;
      };
      if (filter && filter->applies(i)) {
        for (Index e = co[i]; e < co[i + 1]; ++e) {
          to[k] = cj[e];
          k += within(cj[e]) && filter->keep(i, cj[e]);
        }
      } else {
        for (Index e = co[i]; e < co[i + 1]; ++e) {
          to[k] = cj[e];
          k += within(cj[e]);
        }
      }
      off[i + 1] = k;
    }
    join_thread_rows(t, nt, first, last, buf.data(), k, base_, out);
  });
}

template class VerletList<1>;
template class VerletList<2>;
template class VerletList<3>;

}  // namespace cspm
