// Neighbours: the read-only view of the rows a rate evaluation uses (each row iterated as pairs
// j, W, grad W: grad_i W_ij = dW/dr(r_ij, h_ij) (x_i - x_j) / r_ij, METHOD.md section 4), and
// the neighbour search interface, which writes one row at a time.
#pragma once

#include <cspm/types.hpp>
#include <cstdint>

namespace cspm {

/// What a neighbour set carries per pair: the gradients (dwdr_r, from which dx and gradw follow)
/// for the rates, or the kernel values (w) for a Shepard average.
enum class PairData { gradients, values };

/// A neighbour's index in a row: 32 bits, which halves the memory of the rows (a run has at most
/// 2^31 - 1 particles and ghosts).
using NeighbourIndex = std::int32_t;

template <int Dim>
class Neighbours;

/// One neighbour j of particle i in a row, with the pair's kernel data.
template <int Dim>
class NeighbourPair {
 public:
  NeighbourPair(const Neighbours<Dim>& nb, Index i, Index e) : nb_(&nb), i_(i), e_(e) {}
  /// The neighbour's index (an owned particle, or a ghost at n_owned or beyond).
  Index j() const { return nb_->j_[e_]; }
  /// x_i - x_j.
  Vec<Dim> dx() const { return nb_->x_->col(i_) - nb_->x_->col(j()); }
  /// grad_i W(x_i - x_j, h_ij), h_ij = (h_i + h_j) / 2 (a set with PairData::gradients).
  Vec<Dim> gradw() const { return dx() * dwdr_r(); }
  /// dW/dr(r_ij, h_ij) / r_ij, 0 at r = 0: gradw() = dx() * dwdr_r() (PairData::gradients).
  double dwdr_r() const { return nb_->dwdr_r_[e_]; }
  /// W(r_ij, h_ij) (a set with PairData::values).
  double w() const { return nb_->w_[e_]; }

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

/// The neighbours of particles [0, rows()): row i lists every j != i among the particles and
/// ghosts with |x_i - x_j| < support x h_ij, h_ij = (h_i + h_j) / 2, in an order that depends on
/// the positions only (never on the thread count). `for (const auto n : nb.row(i))` gives n.j(),
/// n.dx(), n.gradw(), n.dwdr_r(), n.w(). A view: the run owns the rows and keeps them, and the
/// particles they were computed from, unchanged while the view is in use.
template <int Dim>
class Neighbours {
 public:
  Neighbours() = default;
  /// A view of rows in compressed form (row i is entries [offset[i], offset[i+1]) of j and of
  /// the pair data, offset[0] = 0) over positions x: what the run and the tests build. Either
  /// pair array may be null when the set does not carry it.
  Neighbours(Index rows, const Index* offset, const NeighbourIndex* j, const double* dwdr_r,
             const double* w, const Points<Dim>* x)
      : rows_(rows), offset_(offset), j_(j), dwdr_r_(dwdr_r), w_(w), x_(x) {}

  Index rows() const { return rows_; }
  /// Pairs over all rows.
  Index entries() const { return rows_ > 0 ? offset_[rows_] : 0; }
  /// The neighbours of particle i (i < rows()).
  NeighbourRow<Dim> row(Index i) const { return {*this, i, offset_[i], offset_[i + 1]}; }

 private:
  friend class NeighbourPair<Dim>;
  Index rows_ = 0;
  const Index* offset_ = nullptr;
  const NeighbourIndex* j_ = nullptr;
  const double* dwdr_r_ = nullptr;
  const double* w_ = nullptr;
  const Points<Dim>* x_ = nullptr;
};

/// Where a neighbour search writes a row: room(k) for up to k more entries, then add(k') for the
/// k' <= k of them that are neighbours (so a search can write every candidate and keep the ones
/// that pass, without a branch per candidate).
class RowWriter {
 public:
  /// A pointer to room for k more entries of the row (valid until the next call of room).
  NeighbourIndex* room(Index k) {
    if (end_ + k > capacity_) grow(end_ + k);
    return data_ + end_;
  }
  /// The first k entries written at the last room() belong to the row.
  void add(Index k) { end_ += k; }
  /// Appends one neighbour.
  void push(NeighbourIndex j) {
    *room(1) = j;
    ++end_;
  }

 protected:
  RowWriter() = default;
  ~RowWriter() = default;
  /// Makes room for `need` entries in all (data_ and capacity_ updated, the entries kept).
  virtual void grow(Index need) = 0;
  NeighbourIndex* data_ = nullptr;
  Index end_ = 0, capacity_ = 0;
};

/// Neighbour search interface. For each build the run calls prepare once, then row(i, out) for
/// every i in [0, rows) in parallel loops of its own, and joins the rows in order.
template <int Dim>
class NeighbourSearch {
 public:
  virtual ~NeighbourSearch() = default;
  /// Takes the points of this build: positions x and smoothing lengths h of every point (the
  /// particles, then their ghosts: x.cols() of them) and the support factor; rows are asked of
  /// the points [0, rows). Sort, bin, size buffers here; x and h stay as they are until the
  /// build's last row call, so a search may keep pointers to them. A non-finite position or
  /// smoothing length may be reported by throwing NumericalBreakdown (errors.hpp).
  virtual void prepare(const Points<Dim>& x, const Scalars& h, double support, Index rows) = 0;
  /// Writes into out every j != i in [0, x.cols()) with |x_i - x_j| < support x (h_i + h_j) / 2,
  /// in an order that depends on the positions only. Called at once from several threads for
  /// different i: reads only what prepare made.
  virtual void row(Index i, RowWriter& out) const = 0;
};

}  // namespace cspm
