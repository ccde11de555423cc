// Verlet list (verlet_list.hpp): validity check, candidate build, and the per-update filter of
// the candidates into exact rows with their pair data (neighbours.hpp), in one pass.
#include <algorithm>
#include <cspm/execution.hpp>
#include <cspm_internal/chunks.hpp>
#include <cspm_internal/verlet_list.hpp>
#include <cstring>
#include <memory>
#include <vector>

namespace cspm {

/// Whether the filter stores every candidate's r_ij^2 and h_ij as it tests it (the kept ones
/// are then the pair geometry), or the kept ones' are computed again after the block. In 1D the
/// test itself is a few instructions, and the three stores per candidate cost more than the
/// kept pairs' geometry computed again; in 2D and 3D the stores are cheaper.
template <int Dim>
constexpr bool kGeometryInFilter = Dim > 1;

/// From this many candidates (4 MiB of pair data), the filter asks for the next block's lines of
/// pair data after each block, for writing: beyond the caches the hardware prefetchers miss
/// them (`cspm_microbench --benchmark_filter=VerletFilter` measures it). Below, where the pair
/// data stay in the caches, the prefetches only cost time.
constexpr Index kPrefetchPairData = Index(1) << 19;

namespace {

/// Asks for the cache lines of p[lo, hi) ahead, for writing.
void prefetch_for_write(const double* p, Index lo, Index hi) {
  for (Index q = lo; q < hi; q += 64 / Index(sizeof(double))) __builtin_prefetch(p + q, 1);
}

}  // namespace

template <int Dim>
bool VerletList<Dim>::valid(const Points<Dim>& x, const Scalars& h, double support, double skin,
                            Index rows, long layout, Index points) const {
  const bool all = points < 0;
  if (!(skin > 0) || layout != layout_ || candidates_.rows() != rows ||
      (all ? x.cols() != x0_.cols() : points > x0_.cols() || points > x.cols()))
    return false;
  // A pair (i, j) outside the candidates had r0 >= support (1 + skin) h0_ij, and r >= r0 - d_i -
  // d_j: it stays out while every point moved d_i <= support/2 ((1 + skin) h0_i - h_i). 0.999: a
  // margin for the rounding of the squared-distance criterion.
  const Index n = all ? x.cols() : points;
  const double half = 0.5 * 0.999 * support;
  const auto count = [&, xs = x.data(), x0 = x0_.data(), hs = h.data(), h0 = h0_.data()](Index b,
                                                                                         Index e) {
    long violations = 0;  // locals and no branch: the loop vectorises
    for (Index i = b; i < e; ++i) {
      const double allowed = half * ((1 + skin) * h0[i] - hs[i]);
      double d2 = 0;
      for (int d = 0; d < Dim; ++d)
        d2 += (xs[Dim * i + d] - x0[Dim * i + d]) * (xs[Dim * i + d] - x0[Dim * i + d]);
      violations += long(!(allowed > 0) | !(d2 <= allowed * allowed));
    }
    return violations;
  };
  return reduce(n, 0L, count, [](long a, long b) { return a + b; }) == 0;
}

template <int Dim>
void VerletList<Dim>::prepare(NeighbourSearch<Dim>& search, const Points<Dim>& x, const Scalars& h,
                              double support, double skin, Index rows, long layout) {
  ++updates_;
  if (valid(x, h, support, skin, rows, layout)) return;
  build_rows(search, x, h, support * (1 + skin), rows, candidates_);
  resize_big(x0_, Dim, x.cols());
  resize_big(h0_, h.size(), 1);
  for_each_range(x.cols(), [&](Index b, Index e) {
    x0_.middleCols(b, e - b) = x.middleCols(b, e - b);
    h0_.segment(b, e - b) = h.segment(b, e - b);
  });
  layout_ = layout;
  ++builds_;
}

template <int Dim>
void VerletList<Dim>::state(StateArchive& a) {
  a.value("verlet.offset", candidates_.offset);
  a.value("verlet.j", candidates_.j);
  a.matrix("verlet.x0", x0_);
  a.matrix("verlet.h0", h0_);
  a.value("verlet.layout", layout_);
  a.value("verlet.builds", builds_);
  a.value("verlet.updates", updates_);
}

template <int Dim>
void VerletList<Dim>::filter(const Points<Dim>& x, const Scalars& h, double support,
                             NeighbourStore<Dim>& out, const PairFilter* filter,
                             const Kernel<Dim>* kernel, PairData what) {
  const Index rows = candidates_.rows();
  const double half = 0.5 * support;
  BigVector<double>& data = what == PairData::gradients ? out.dwdr_r : out.w;
  out.x = &x;
  out.offset.resize(std::size_t(rows) + 1);
  const int nc = internal::chunk_count();
  if (buffers_.size() < std::size_t(nc)) buffers_.resize(std::size_t(nc));
  count_.assign(std::size_t(nc), 0);
  // Room for every candidate: what is never written is never mapped. Nothing in them is kept,
  // so when they move they are emptied first: not copied; with just the room they needed, a
  // search that found a few more candidates moved them to new memory.
  const Index* co = candidates_.offset.data();
  const std::size_t room = std::size_t(co[rows] - co[0]);
  resize_with_room(out.j, room, false);
  if (kernel) resize_with_room(data, room, false);
  const bool ahead = kernel && room >= std::size_t(kPrefetchPairData);
  // Range c of the rows: range 0 into out.j itself, the others into buffers of their own,
  // appended after (join_chunk_rows).
  internal::for_each_chunk(rows, nc, [&](int c, Index first, Index last) {
    // Locals of the range: nothing in the loops below is reloaded from the shared frame.
    const double* xs = x.data();
    const double* hs = h.data();
    const NeighbourIndex* cj = candidates_.j.data();
    Index* off = out.offset.data();
    Buffer& buf = buffers_[std::size_t(c)];
    if (c > 0) {
      buf.j.resize(std::size_t(co[last] - co[first]));  // every candidate kept
      if (kernel) buf.data.resize(buf.j.size());
    }
    NeighbourIndex* to = c > 0 ? buf.j.data() : out.j.data();
    double* pd = c > 0 ? buf.data.data() : data.data();
    const Index pd_size = Index(c > 0 ? buf.data.size() : data.size());
    // The range's block buffers: members, not thread_local (each access of a thread_local in a
    // shared library is a call of __tls_get_addr).
    std::vector<double>& scratch = buf.scratch;
    // Every candidate is written and kept only if it passes (k moves then): no branch per
    // candidate.
    Index k = 0;
    // Row i. In 2D and 3D (kGeometryInFilter) its candidates' r_ij^2 and h_ij go to
    // r2[at - origin] and hh[at - origin] for entry `at`, kept or not: the kept ones are the
    // block's pair geometry (as pair_geometry computes it), so it is not computed twice. Everything
    // the loops read is a local of the call: the stores to r2 and hh could alias anything else of
    // type double (the captures, x_i), which would then be reloaded per candidate; through the
    // reference k and co[i + 1] would be stored and reloaded per candidate. If `filtered`, the
    // row's neighbours then go through the filter, and the ones it keeps (with their r_ij^2 and
    // h_ij) close up towards the row's start.
    const auto row = [=, &k, &buf](Index i, double* r2, double* hh, Index origin, auto filtered) {
      const double* xl = xs;
      const double* hl = hs;
      const double hf = half;
      double xi[Dim];
      for (int d = 0; d < Dim; ++d) xi[d] = xl[Dim * i + d];
      const double hi = hl[i];
      // Whether candidate j is a neighbour: the criterion of neighbours.hpp.
      const auto keep = [&](NeighbourIndex j, Index s) {
        const double* xj = xl + Dim * Index(j);
        double d2 = 0;
        for (int d = 0; d < Dim; ++d) d2 += (xi[d] - xj[d]) * (xi[d] - xj[d]);
        const double hsum = hi + hl[j];
        if constexpr (kGeometryInFilter<Dim>) {
          r2[s] = d2;
          hh[s] = 0.5 * hsum;
        }
        const double reach = hf * hsum;
        return d2 < reach * reach;
      };
      Index at = k;
      const Index e0 = co[i], e1 = co[i + 1];
      NeighbourIndex* tl = to;
      for (Index e = e0; e < e1; ++e) {
        tl[at] = cj[e];
        at += keep(cj[e], at - origin);
      }
      if constexpr (filtered) {
        const Index lo = k, hi = at;
        bool* kept = buf.kept.get(hi - lo);
        filter->keep(i, tl + lo, hi - lo, kept);
        // Each kept entry written over the first free place, without a branch per entry.
        at = lo;
        for (Index e = lo; e < hi; ++e) {
          tl[at] = tl[e];
          if constexpr (kGeometryInFilter<Dim>) {
            r2[at - origin] = r2[e - origin];
            hh[at - origin] = hh[e - origin];
          }
          at += kept[e - lo];
        }
      }
      off[i + 1] = at;
      k = at;
    };
    // Rows [b, end), their geometry in scratch, then their pair data while their points are
    // still in L1. With a filter, applies[i - b] says whether row i is filtered.
    const auto block = [&](Index b, Index end, const bool* applies) {
      const Index origin = k, cands = co[end] - co[b];  // written: [origin, + cands)
      if (scratch.size() < std::size_t(4 * cands)) scratch.resize(std::size_t(4 * cands));
      double *r2 = scratch.data(), *hh = r2 + cands;
      for (Index i = b; i < end; ++i) {
        if (filter && applies[i - b])
          row(i, r2, hh, origin, std::true_type{});
        else
          row(i, r2, hh, origin, std::false_type{});
      }
      if (kernel) {
        if constexpr (!kGeometryInFilter<Dim>)
          pair_geometry<Dim>(xs, hs, off + 1, to, b, end, origin, r2, hh);
        pair_data(*kernel, what, r2, hh, k - origin, hh + cands, pd + origin);
      }
    };
    // The range's rows in blocks of whole rows of at most kPairBlock candidates, as in
    // compute_pairs. The filter is asked which rows it applies to once for all of them (asked
    // per block, of a few rows each, it took a noticeable share of the run).
    bool* applies = filter ? buf.applies.get(last - first) : nullptr;
    if (filter) filter->applies(first, last, applies);
    for (Index i = first; i < last;) {
      const Index end = pair_block_end(co, i, last);
      block(i, end, applies ? applies + (i - first) : nullptr);
      // The next block's lines of pair data asked for (kPrefetchPairData).
      if (ahead) prefetch_for_write(pd, k, std::min(pd_size, k + kPairBlock));
      i = end;
    }
    count_[std::size_t(c)] = k;
  });
  // out.j and data keep the candidates' length (the entries end at offset[rows]), so the
  // resizes above change nothing until the candidates do.
  internal::join_chunk_rows(
      rows, nc, count_.data(), base_, out.offset.data(), [](Index) {},
      [&](int c, Index at) {
        const Buffer& buf = buffers_[std::size_t(c)];
        const Index k = count_[std::size_t(c)];
        std::copy(buf.j.begin(), buf.j.begin() + k, out.j.begin() + at);
        if (kernel) std::copy(buf.data.begin(), buf.data.begin() + k, data.begin() + at);
      });
}

template class VerletList<1>;
template class VerletList<2>;
template class VerletList<3>;

}  // namespace cspm
