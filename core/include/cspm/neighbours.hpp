// Neighbour lists (compressed rows) with the kernel values cached per entry, computed once per
// rate evaluation: grad_i W_ij = dW/dr(r_ij, h_ij) (x_i - x_j) / r_ij (METHOD.md section 4).
#pragma once

#include <cspm/big_vector.hpp>
#include <cspm/kernel.hpp>
#include <cspm/types.hpp>
#include <cstdint>
#include <limits>
#include <vector>

namespace cspm {

/// What compute_pairs caches per entry: the gradients (dwdr_r, from which dx and gradw follow)
/// for the rates, or the kernel values (w) for a Shepard average.
enum class PairData { gradients, values };

/// A neighbour's index in a row: 32 bits, which halves the memory of the rows. A point set may
/// hold at most kMaxNeighbourPoints points; check_neighbour_points enforces it.
using NeighbourIndex = std::int32_t;
inline constexpr Index kMaxNeighbourPoints = std::numeric_limits<NeighbourIndex>::max();
/// Throws std::length_error naming `who` if a search is given more points than rows can index.
void check_neighbour_points(Index points, const char* who);

template <int Dim>
struct Neighbours;

/// One neighbour j of particle i in a row, with the pair's kernel data: for a plugin that reads
/// the neighbours (`for (const auto n : nb.row(i))`), no offsets or entry numbers.
template <int Dim>
class NeighbourPair {
 public:
  NeighbourPair(const Neighbours<Dim>& nb, Index i, Index e) : nb_(&nb), i_(i), e_(e) {}
  /// The neighbour's index (an owned particle, or a ghost beyond n_owned).
  Index j() const { return nb_->j[std::size_t(e_)]; }
  /// x_i - x_j.
  Vec<Dim> dx() const { return nb_->dx(i_, e_); }
  /// grad_i W(x_i - x_j, h_ij), h_ij = (h_i + h_j) / 2 (rows given PairData::gradients).
  Vec<Dim> gradw() const { return nb_->gradw(i_, e_); }
  /// dW/dr(r_ij, h_ij) / r_ij, 0 at r = 0: gradw() = dx() * dwdr_r() (PairData::gradients).
  double dwdr_r() const { return nb_->dwdr_r[std::size_t(e_)]; }
  /// W(r_ij, h_ij) (rows given PairData::values).
  double w() const { return nb_->w[std::size_t(e_)]; }

 private:
  const Neighbours<Dim>* nb_;
  Index i_, e_;
};

/// The neighbours of particle i, to iterate over as NeighbourPairs.
template <int Dim>
class NeighbourRow {
 public:
  class iterator {
   public:
    iterator(const Neighbours<Dim>& nb, Index i, Index e) : nb_(&nb), i_(i), e_(e) {}
    NeighbourPair<Dim> operator*() const { return {*nb_, i_, e_}; }
    iterator& operator++() {
      ++e_;
      return *this;
    }
    bool operator!=(const iterator& o) const { return e_ != o.e_; }

   private:
    const Neighbours<Dim>* nb_;
    Index i_, e_;
  };
  NeighbourRow(const Neighbours<Dim>& nb, Index i, Index b, Index e)
      : nb_(&nb), i_(i), b_(b), e_(e) {}
  iterator begin() const { return {*nb_, i_, b_}; }
  iterator end() const { return {*nb_, i_, e_}; }
  Index size() const { return e_ - b_; }

 private:
  const Neighbours<Dim>* nb_;
  Index i_, b_, e_;
};

/// Row i (i < rows()) lists every j != i among all points with |x_i - x_j| < support * h_ij,
/// h_ij = (h_i + h_j) / 2, in an order that depends on the positions only (never on threads).
/// The rows are consecutive from offset[0] = 0: loop over [offset[i], offset[i+1]) (or row(i)).
template <int Dim>
struct Neighbours {
  BigVector<Index> offset;         // row i is [offset[i], offset[i+1])
  BigVector<NeighbourIndex> j;     // neighbour index per entry
  BigVector<double> dwdr_r;        // dW/dr(r_ij, h_ij) / r_ij (0 at r = 0) (PairData::gradients)
  BigVector<double> w;             // W(r_ij, h_ij) (PairData::values)
  const Points<Dim>* x = nullptr;  // the positions of the last compute_pairs

  Index rows() const { return offset.empty() ? 0 : Index(offset.size()) - 1; }
  Index entries() const { return offset.empty() ? 0 : offset.back() - offset.front(); }
  /// The neighbours of particle i (i < rows()): `for (const auto n : nb.row(i))` gives n.j(),
  /// n.dx(), n.gradw(), n.dwdr_r(), n.w(). What plugins use; the arrays below are the storage.
  NeighbourRow<Dim> row(Index i) const {
    return {*this, i, offset[std::size_t(i)], offset[std::size_t(i) + 1]};
  }

  /// x_i - x_j of entry e of row i, from the positions given to the last compute_pairs (they
  /// must still exist). Computed, not stored: recomputing is cheaper than the memory traffic.
  Vec<Dim> dx(Index i, Index e) const { return x->col(i) - x->col(j[std::size_t(e)]); }
  /// grad_i W(x_i - x_j, h_ij) of entry e of row i (after compute_pairs(..., gradients)).
  Vec<Dim> gradw(Index i, Index e) const { return dx(i, e) * dwdr_r[std::size_t(e)]; }

  /// One pass over the rows (offset, j): fills dwdr_r, or w, from the positions (remembered for
  /// dx and gradw), the smoothing lengths and one kernel call per block of rows. No allocation
  /// once sized.
  void compute_pairs(const Points<Dim>& x, const Scalars& h, const Kernel<Dim>& kernel,
                     PairData what);
};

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

/// Neighbour search interface: builds the rows (offset, j) of the first `rows` particles.
template <int Dim>
class NeighbourSearch {
 public:
  virtual ~NeighbourSearch() = default;
  /// For every particle i in [0, rows): all j != i in [0, x.cols()) with
  /// |x_i - x_j| < support*(h_i+h_j)/2. Fills out.offset and out.j only.
  virtual void build(const Points<Dim>& x, const Scalars& h, double support, Index rows,
                     Neighbours<Dim>& out) = 0;
};

}  // namespace cspm
