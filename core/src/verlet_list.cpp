// Verlet list (verlet_list.hpp): validity check, candidate build, and the per-update filter of
// the candidates into exact rows with their pair data (neighbours.hpp), in one pass.
#include <omp.h>

#include <algorithm>
#include <cspm/big_vector.hpp>
#include <cspm/parallel.hpp>
#include <cspm/verlet_list.hpp>
#include <cstring>
#include <memory>
#include <vector>

namespace cspm {

/// Whether the filter stores every candidate's r_ij^2 and h_ij as it tests it (the kept ones
/// are then the pair geometry), or the kept ones' are computed again after the block. The 10^4
/// explosion took 8.7 % less with the first, the 3200-particle tube 2.6 % more (three stores per
/// candidate where the 1D test itself is a few instructions): so 1D computes again.
template <int Dim>
constexpr bool kGeometryInFilter = Dim > 1;

/// From this many candidates (4 MiB of pair data), the filter asks for the next block's lines of
/// pair data after each block, for writing. Beyond the caches the prefetchers missed them,
/// thread 0's descending blocks worst: `cspm_microbench --benchmark_filter=VerletFilter/316/1`
/// (10^5 points, 2.4 M candidates), 1 thread forward 6.7-7.0 -> 6.0-6.7 ms, backward 7.9-8.1 ->
/// 6.5-6.7; 2 threads 3.7-3.8 -> 3.2-3.4 (docs/performance.md, twentieth round). Not below: the
/// 10^4 explosion (0.24 M candidates) and the 1D tube took 1 % longer with it.
constexpr Index kPrefetchPairData = Index(1) << 19;

namespace {

/// Asks for the cache lines of p[lo, hi) ahead, for writing.
void prefetch_for_write(const double* p, Index lo, Index hi) {
  for (Index q = lo; q < hi; q += 64 / Index(sizeof(double))) __builtin_prefetch(p + q, 1);
}

}  // namespace

/// The fewest rows a thread takes at a time on 2 threads (TwoThreadRows): about one block.
constexpr Index kGrain = 8;

/// Moves the entries [b, e) of out.j (and their pair data) by `shift` places.
template <int Dim>
void move_entries(Neighbours<Dim>& out, BigVector<double>& data, bool with_data, Index b, Index e,
                  Index shift) {
  if (shift == 0 || b >= e) return;
  const auto move = [&](auto* p) { std::memmove(p + b + shift, p + b, sizeof(*p) * (e - b)); };
  move(out.j.data());
  if (with_data) move(data.data());
}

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
    long violations = 0;  // locals, no branch: 3.8 % of the 1D tube before, 1 % after
    for (Index i = b; i < e; ++i) {
      const double allowed = half * ((1 + skin) * h0[i] - hs[i]);
      double d2 = 0;
      for (int d = 0; d < Dim; ++d)
        d2 += (xs[Dim * i + d] - x0[Dim * i + d]) * (xs[Dim * i + d] - x0[Dim * i + d]);
      violations += long(!(allowed > 0) | !(d2 <= allowed * allowed));
    }
    return violations;
  };
  // Each thread checks the points it works on (points_of), the ones prepare copied.
  long violations = 0;
  parallel_region([&](int t, int nt) {
    long mine = 0;
    points_of(all ? rows : points, n, t, nt, [&](Index b, Index e) { mine += count(b, e); });
#pragma omp atomic
    violations += mine;
  });
  return violations == 0;
}

template <int Dim>
void VerletList<Dim>::prepare(NeighbourSearch<Dim>& search, const Points<Dim>& x, const Scalars& h,
                              double support, double skin, Index rows, long layout) {
  ++updates_;
  if (valid(x, h, support, skin, rows, layout)) return;
  search.build(x, h, support * (1 + skin), rows, candidates_);
  resize_big(x0_, Dim, x.cols());
  resize_big(h0_, h.size(), 1);
  parallel_region([&](int t, int nt) {  // each thread copies what it checks
    points_of(rows, x.cols(), t, nt, [&](Index b, Index e) {
      x0_.middleCols(b, e - b) = x.middleCols(b, e - b);
      h0_.segment(b, e - b) = h.segment(b, e - b);
    });
  });
  layout_ = layout;
  ++builds_;
}

template <int Dim>
void VerletList<Dim>::filter(const Points<Dim>& x, const Scalars& h, double support,
                             Neighbours<Dim>& out, const PairFilter* filter,
                             const Kernel<Dim>* kernel, PairData what) {
  const Index rows = candidates_.rows();
  const double half = 0.5 * support;
  BigVector<double>& data = what == PairData::gradients ? out.dwdr_r : out.w;
  out.x = &x;
  out.offset.resize(std::size_t(rows) + 1);
  const int threads = omp_get_max_threads();
  if (buffers_.size() < std::size_t(threads)) buffers_.resize(std::size_t(threads));
  base_.assign(std::size_t(threads) + 1, 0);
  busy_.assign(std::size_t(threads), 0.0);
  // Room for every candidate: what is never written is never mapped. Nothing in them is kept,
  // so when they move they are emptied first: not copied. With just the room they needed,
  // each of the 10^4 explosion's 35 searches per 5 runs on 2 threads mapped both anew and
  // unmapped the old ones, 73 us on thread 0 alone.
  const Index* co = candidates_.offset.data();
  const std::size_t room = std::size_t(co[rows] - co[0]);
  resize_with_room(out.j, room, false);
  if (kernel) resize_with_room(data, room, false);
  const bool ahead = kernel && room >= std::size_t(kPrefetchPairData);
  // On 2 threads each thread takes its own rows, then helps with the other's (rows_, split at
  // the shared split); own_end and stolen_end are where each one's writes ended.
  rows_.reset(rows, chunk_begin(rows, 1, 2));
  Index own_end[2] = {0, 0}, stolen_end[2] = {0, 0};
  parallel_region([&](int t, int nt) {
    // Locals of the thread: nothing in the loops below is reloaded from the shared frame.
    const double* xs = x.data();
    const double* hs = h.data();
    const NeighbourIndex* cj = candidates_.j.data();
    Index* off = out.offset.data();
    const double start = omp_get_wtime();
    const Index first = chunk_begin(rows, t, nt), last = chunk_begin(rows, t + 1, nt);
    // In a team, thread 0 writes its rows backward, so that they end at `mid` (its candidate
    // count), and thread 1 forward from there: on 2 threads nothing is copied, and out.offset[0]
    // is where thread 0's rows begin. Threads t > 1 fill buffers of their own, appended below.
    // Alone, a thread writes forward from 0 (backward took 2-3 % more time).
    const bool backward = t == 0 && nt > 1;
    const Index mid = co[chunk_begin(rows, 1, nt)] - co[0];
    Buffer& buf = buffers_[std::size_t(t)];
    if (t > 1) {
      buf.j.resize(std::size_t(co[last] - co[first]));  // every candidate kept
      if (kernel) buf.data.resize(buf.j.size());
    }
    NeighbourIndex* to = t > 1 ? buf.j.data() : out.j.data();
    double* pd = t > 1 ? buf.data.data() : data.data();
    const Index pd_size = Index(t > 1 ? buf.data.size() : data.size());
    // The thread's block buffers: members, not thread_local (each access of one in this shared
    // library called __tls_get_addr: 0.6 % of the 10^4 explosion's 1-thread samples).
    std::vector<double>& scratch = buf.scratch;
    // Every candidate is written and kept only if it passes (k moves then): no branch per
    // candidate. Backward, k is the end of what is written and each row still ascends.
    Index k = t > 1 || nt == 1 ? 0 : mid;
    // Row i. In 2D and 3D (kGeometryInFilter) its candidates' r_ij^2 and h_ij go to
    // r2[at - origin] and hh[at - origin] for entry `at`, kept or not: the kept ones are the
    // block's pair geometry (as pair_geometry computes it), so it is not computed twice. Everything
    // the loops read is a local of the call: the stores to r2 and hh could alias anything else of
    // type double (the captures, x_i), which would then be reloaded per candidate; through the
    // reference k and co[i + 1] were stored and reloaded per candidate. If `filtered`, the
    // row's neighbours then go through the filter, and the ones it keeps (with their r_ij^2 and
    // h_ij) close up towards the row's fixed end (forward its start, backward its end).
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
      if (backward) {
        off[i + 1] = at;
        for (Index e = e1 - 1; e >= e0; --e) {
          tl[at - 1] = cj[e];  // at > e - co[0] >= 0: in range
          at -= keep(cj[e], at - 1 - origin);
        }
      } else {
        for (Index e = e0; e < e1; ++e) {
          tl[at] = cj[e];
          at += keep(cj[e], at - origin);
        }
      }
      if constexpr (filtered) {
        const Index lo = backward ? at : k, hi = backward ? k : at;
        bool* kept = buf.kept.get(hi - lo);
        filter->keep(i, tl + lo, hi - lo, kept);
        // Each kept entry written over the first free place, without a branch per entry.
        const auto move = [&](Index from, Index to_) {
          tl[to_] = tl[from];
          if constexpr (kGeometryInFilter<Dim>) {
            r2[to_ - origin] = r2[from - origin];
            hh[to_ - origin] = hh[from - origin];
          }
        };
        if (backward) {
          at = hi;
          for (Index e = hi - 1; e >= lo; --e) {
            move(e, at - 1);
            at -= kept[e - lo];
          }
        } else {
          at = lo;
          for (Index e = lo; e < hi; ++e) {
            move(e, at);
            at += kept[e - lo];
          }
        }
      }
      if (!backward) off[i + 1] = at;
      k = at;
    };
    // Rows [b, end), their geometry in scratch, then their pair data while their points are
    // still in L1.
    // With a filter, applies[i - b] says whether row i is filtered.
    const auto block = [&](Index b, Index end, const bool* applies) {
      const Index k_before = k, cands = co[end] - co[b];
      if (scratch.size() < std::size_t(4 * cands)) scratch.resize(std::size_t(4 * cands));
      double *r2 = scratch.data(), *hh = r2 + cands;
      const Index origin = backward ? k_before - cands : k_before;  // written: [origin, + cands)
      for (Index n = 0; n < end - b; ++n) {
        const Index i = backward ? end - 1 - n : b + n;
        if (filter && applies[i - b])
          row(i, r2, hh, origin, std::true_type{});
        else
          row(i, r2, hh, origin, std::false_type{});
      }
      if (kernel) {
        const Index k0 = std::min(k, k_before), len = std::max(k, k_before) - k0;
        if constexpr (!kGeometryInFilter<Dim>)
          pair_geometry<Dim>(xs, hs, off + 1, to, b, end, k0, r2 + (k0 - origin),
                             hh + (k0 - origin));
        pair_data(*kernel, what, r2 + (k0 - origin), hh + (k0 - origin), len, hh + cands, pd + k0);
      }
    };
    // Rows [b, e) in the thread's direction, in blocks of whole rows of at most kPairBlock
    // candidates, as in compute_pairs. The filter is asked which rows it applies to once for
    // all of them (asked per block, about 9 rows of the 10^4 explosion, it took 1.8-2.9 % of
    // the run).
    const auto rows_of = [&](Index b, Index e) {
      bool* applies = filter ? buf.applies.get(e - b) : nullptr;
      if (filter) filter->applies(b, e, applies);
      const auto flags = [&](Index from) { return applies ? applies + (from - b) : nullptr; };
      // After each block, the next one's lines of pair data are asked for (kPrefetchPairData).
      if (backward) {
        for (Index end = e; end > b;) {
          const Index bb = pair_block_begin(co, end, b);
          block(bb, end, flags(bb));
          if (ahead) prefetch_for_write(pd, std::max<Index>(0, k - kPairBlock), k);
          end = bb;
        }
      } else {
        for (Index i = b; i < e;) {
          const Index end = pair_block_end(co, i, e);
          block(i, end, flags(i));
          if (ahead) prefetch_for_write(pd, k, std::min(pd_size, k + kPairBlock));
          i = end;
        }
      }
    };
    if (nt == 2) {
      // Its own rows from the split outward (thread 0 down to 0, thread 1 up to `rows`), then
      // the other's from the far end, written from that end of the candidates' space (thread 1
      // forward from 0, thread 0 backward from its end): apart from everything else written,
      // and moved next to the owner's rows below.
      rows_.run(t, kGrain, rows_of, [&] {
        own_end[t] = k;
        k = backward ? co[rows] - co[0] : 0;
      });
      stolen_end[t] = k;
    } else {
      if (nt == 1) off[0] = 0;
      rows_of(first, last);
      if (backward) off[0] = k;
    }
    base_[std::size_t(t) + 1] = k;  // thread 1: its end; threads > 1: their counts
    busy_[std::size_t(t)] = omp_get_wtime() - start;
    if (t == 0) team_ = nt;
    if (nt == 1) return;
    region_barrier();
    if (nt == 2) {
      // Each thread moves the rows it took next to the owner's (on thread 0 alone, after the
      // region, this took 2.9 us per call of the 10^4 explosion): thread 1 the rows [0, m0) to
      // end where thread 0's begin, thread 0 the rows [m1, rows) to begin where thread 1's end.
      if (t == 1) {
        const Index to = own_end[0] - stolen_end[1];
        move_entries(out, data, kernel != nullptr, 0, stolen_end[1], to);
        for (Index i = 1, m0 = rows_.met(0); i <= m0; ++i) off[i] += to;
        off[0] = to;
      } else {
        const Index to = own_end[1] - stolen_end[0];
        move_entries(out, data, kernel != nullptr, stolen_end[0], co[rows] - co[0], to);
        for (Index i = rows_.met(1); i < rows; ++i) off[i + 1] += to;
      }
      return;
    }
    region_single(t, [&] {  // then every thread sees where its rows go
      for (int m = 2; m < nt; ++m) base_[std::size_t(m) + 1] += base_[std::size_t(m)];
    });
    if (t > 1) {
      const Index at = base_[std::size_t(t)];
      for (Index i = first; i < last; ++i) off[i + 1] += at;
      std::copy(buf.j.begin(), buf.j.begin() + k, out.j.begin() + at);
      if (kernel) std::copy(buf.data.begin(), buf.data.begin() + k, data.begin() + at);
    }
  });
  double shares[2];
  if (team_ == 2) {
    shares[0] = rows_.share(0);
    shares[1] = rows_.share(1);
  }
  // out.j and data keep the candidates' length (the entries end at offset[rows]), so the
  // resizes above change nothing until the candidates do.
  // The filter's rows stand for every particle loop.
  rebalance(busy_.data(), team_, team_ == 2 ? shares : nullptr);
}

template class VerletList<1>;
template class VerletList<2>;
template class VerletList<3>;

}  // namespace cspm
