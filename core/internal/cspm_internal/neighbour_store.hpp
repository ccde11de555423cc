// The core's neighbour rows: compressed rows with their pair data (on huge pages), filled by a
// neighbour search (build_rows) or the Verlet filter, and seen by plugins as a Neighbours view.
#pragma once

#include <cspm/kernel.hpp>
#include <cspm/neighbours.hpp>
#include <cspm_internal/big_vector.hpp>
#include <limits>
#include <vector>

namespace cspm {

/// A point set may hold at most kMaxNeighbourPoints points (rows index them in 32 bits).
inline constexpr Index kMaxNeighbourPoints = std::numeric_limits<NeighbourIndex>::max();
/// Throws std::length_error naming `who` if a search is given more points than rows can index.
void check_neighbour_points(Index points, const char* who);

/// Row i (i < rows()) is entries [offset[i], offset[i+1]) of j and of the pair data (offset[0]
/// = 0), over the positions of the last compute_pairs or filter (x).
template <int Dim>
struct NeighbourStore {
  BigVector<Index> offset;         // row i is [offset[i], offset[i+1])
  BigVector<NeighbourIndex> j;     // neighbour index per entry
  BigVector<double> dwdr_r;        // dW/dr(r_ij, h_ij) / r_ij (0 at r = 0) (PairData::gradients)
  BigVector<double> w;             // W(r_ij, h_ij) (PairData::values)
  const Points<Dim>* x = nullptr;  // the positions of the last compute_pairs
  /// Rows of ranges c > 0 while build_rows fills them (then appended); their entry counts.
  std::vector<BigVector<NeighbourIndex>> range_rows;
  std::vector<Index> range_entries, range_base;

  Index rows() const { return offset.empty() ? 0 : Index(offset.size()) - 1; }
  Index entries() const { return offset.empty() ? 0 : offset.back(); }
  /// What plugins see (valid while this store and x are unchanged).
  Neighbours<Dim> view() const {
    return {rows(),
            offset.data(),
            j.data(),
            dwdr_r.empty() ? nullptr : dwdr_r.data(),
            w.empty() ? nullptr : w.data(),
            x};
  }
  operator Neighbours<Dim>() const { return view(); }

  /// One pass over the rows (offset, j): fills dwdr_r, or w, from the positions (remembered for
  /// dx and gradw), the smoothing lengths and one kernel call per block of rows. No allocation
  /// once sized.
  void compute_pairs(const Points<Dim>& x, const Scalars& h, const Kernel<Dim>& kernel,
                     PairData what);
};

/// The rows (offset, j) of points [0, rows) among all x.cols() points from `search` with
/// support factor `support`: prepare, then row(i) for every i in parallel ranges, each range into
/// a buffer of its own, joined in row order (so the rows do not depend on the thread count).
template <int Dim>
void build_rows(NeighbourSearch<Dim>& search, const Points<Dim>& x, const Scalars& h,
                double support, Index rows, NeighbourStore<Dim>& out);

/// Entries are given pair data in blocks of whole rows of about this many entries: their r_ij
/// and h_ij in scratch, then one kernel call per block.
inline constexpr Index kPairBlock = 256;
/// The end of the block that starts at row b (rows up to `last`, row i's entries from off[i]):
/// whole rows, at least one, of at most kPairBlock entries together.
inline Index pair_block_end(const Index* off, Index b, Index last) {
  Index end = b + 1;
  while (end < last && off[end + 1] - off[b] <= kPairBlock) ++end;
  return end;
}

/// r_ij^2 and h_ij of the entries of rows [first, end) into r2 and hij from index 0: row i's
/// entries are js[e] for e up to row_end[i], the first row's from `begin`. The gather half of
/// a block's pair data (pair_data is the other).
template <int Dim>
inline void pair_geometry(const double* xs, const double* hs, const Index* row_end,
                          const NeighbourIndex* js, Index first, Index end, Index begin, double* r2,
                          double* hij) {
  for (Index i = first, e = begin; i < end; ++i) {
    const double* xi = xs + Dim * i;
    const double hi = hs[i];
    for (; e < row_end[i]; ++e) {
      const double* xj = xs + Dim * Index(js[e]);
      double d2 = 0;
      for (int d = 0; d < Dim; ++d) d2 += (xi[d] - xj[d]) * (xi[d] - xj[d]);
      r2[e - begin] = d2;
      hij[e - begin] = 0.5 * (hi + hs[js[e]]);
    }
  }
}

/// The pair data of n entries from their squared distances r2 (overwritten with r_ij) and h_ij:
/// W, or dW/dr / r (0 at r = 0), into out; scratch holds 2 n doubles. Elementwise: how entries
/// are blocked never changes a result.
template <int Dim>
void pair_data(const Kernel<Dim>& kernel, PairData what, double* r2, const double* hij, Index n,
               double* scratch, double* out);

}  // namespace cspm
