// Neighbour search "cell_list": particles sorted by cell (counting sort over the cells of size
// >= support * max h: a row-major grid, or a hashed table where the grid would be sparse); each
// particle scans its 3^Dim adjacent cells, O(N). In 1D: particles sorted by x, each pair found
// from its right end by a bounded scan to the left.
#include <algorithm>
#include <cmath>
#include <cspm/errors.hpp>
#include <cspm/execution.hpp>
#include <cspm/neighbours.hpp>
#include <cspm/plugin.hpp>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "pair_criterion.hpp"

namespace {

using cspm::Index;

/// The same rows as all_pairs (same criterion) at O(N) cost whatever the layout. Where the cells
/// of the bounding box (with a border of one) number at most 2 N, each is its own bucket of a
/// row-major grid: the cells of a row are then contiguous in the sorted order, so a particle's
/// adjacent cells are 3^(Dim-1) runs of memory (a hashed table's scattered cells cost the
/// search many more cache misses). Otherwise cells are hashed into a table of about 2 N
/// buckets, so far-away particles cost neither time nor memory.
/// Each row is in scan order (adjacent cells, then ascending index within a cell): it depends on
/// the positions only. prepare bins (sorts, in 1D) the points; row scans one particle's cells
/// (copies its row, in 1D). Buffers are kept between calls: no allocation after the first call at
/// the same size.
template <int Dim>
class CellList : public cspm::NeighbourSearch<Dim> {
 public:
  explicit CellList(const cspm::Params&) {}

  void prepare(const cspm::Points<Dim>& x, const cspm::Scalars& h, double support,
               Index rows) override {
    const Index n = x.cols();
    if (!(support > 0)) throw std::invalid_argument("cell_list: the kernel support must be > 0");
    support_ = support;
    double lo[Dim] = {}, hi[Dim] = {};
    const double hmax = n > 0 ? bounding_box(x, h, lo, hi) : 0.0;
    const double reach = support * hmax;  // the largest pair distance that can be a neighbour
    empty_ = n == 0 || !(reach > 0);
    if (empty_) return;
    if constexpr (Dim == 1) {
      // 1D: particles sorted by x (an insertion sort from the last order: they barely move
      // between searches); each pair found once, from its right end, scanning left as far as
      // support (h_k + max h left of k) / 2. Cells of support x max h would hold 4x too many
      // candidates where h varies 4x (the equal-mass tube). Rows by ascending x.
      sort_1d(x, h, n);
      pairs_1d(rows);
      return;
    }
    // The margin keeps two points closer than `reach` in adjacent cells despite the rounding of
    // (x - lo) / cell (relative error ~1e-16 times the cell count per axis).
    inv_cell_ = 1.0 / (reach * (1.0 + 1e-6));
    choose_table(n, lo, hi);
    bin(x, h, n, lo);
  }

  void row(Index i, cspm::RowWriter& out) const override {
    if (empty_) return;
    if constexpr (Dim == 1) {
      const auto b = row_j_.begin() + row_offset_[std::size_t(i)];
      const auto e = row_j_.begin() + row_offset_[std::size_t(i) + 1];
      std::copy(b, e, out.room(Index(e - b)));
      out.add(Index(e - b));
    } else {
      scan(pos_[std::size_t(i)], out);
    }
  }

 private:
  /// 1D: id_ = the particles by ascending (x, index), pos_ its inverse, xs_ and hs_ in that
  /// order. Insertion sort from the previous order (O(N) when particles moved little), or a
  /// full sort for a new size or a shuffled layout. The result depends on the positions only.
  void sort_1d(const cspm::Points<Dim>& x, const cspm::Scalars& h, Index n) {
    const double* xs = x.data();
    auto less = [xs](Index a, Index b) { return xs[a] < xs[b] || (xs[a] == xs[b] && a < b); };
    bool sorted = false;
    if (id_.size() == std::size_t(n)) {
      long moves = 0;
      const long limit = 8 * long(n) + 64;
      for (Index k = 1; k < n && moves <= limit; ++k) {
        const Index v = id_[std::size_t(k)];
        Index m = k;
        for (; m > 0 && less(v, id_[std::size_t(m - 1)]) && moves <= limit; --m, ++moves)
          id_[std::size_t(m)] = id_[std::size_t(m - 1)];
        id_[std::size_t(m)] = v;
      }
      sorted = moves <= limit;
    } else {
      id_.resize(std::size_t(n));
    }
    if (!sorted) {
      for (Index k = 0; k < n; ++k) id_[std::size_t(k)] = k;
      std::sort(id_.begin(), id_.end(), less);
    }
    pos_.resize(std::size_t(n));
    xs_.resize(std::size_t(n));
    hs_.resize(std::size_t(n));
    for (Index k = 0; k < n; ++k) {
      const Index i = id_[std::size_t(k)];
      pos_[std::size_t(i)] = k;
      xs_[std::size_t(k)] = xs[i];
      hs_[std::size_t(k)] = h[i];
    }
  }

  /// 1D rows from the sorted order: every pair (m < k in sorted position) from k's scan to the
  /// left, bounded by the largest h left of k; then each row gets its left neighbours (in k's
  /// scan) before its right ones (in later scans), both by ascending x, into row_offset_ and
  /// row_j_ (row() copies them out). One thread: this is a few operations per pair.
  void pairs_1d(Index rows) {
    const Index n = Index(xs_.size());
    const double* xs = xs_.data();
    const double* hs = hs_.data();
    pairs_.clear();
    count_.assign(std::size_t(n), 0);
    double hleft = 0;  // max h over sorted positions < k
    for (Index k = 0; k < n; ++k) {
      const double xk = xs[k], hk = hs[k];
      const double bound = 0.5 * support_ * (hk + hleft) * (1.0 + 1e-12);
      Index lo = k;
      while (lo > 0 && xk - xs[lo - 1] <= bound) --lo;
      for (Index m = lo; m < k; ++m)
        if (cspm::neighbours::within_support<Dim>(xs + k, xs + m, hk, hs[m], support_)) {
          pairs_.push_back({m, k});
          ++count_[std::size_t(m)];
          ++count_[std::size_t(k)];
        }
      hleft = std::max(hleft, hk);
    }
    row_offset_.resize(std::size_t(rows) + 1);
    Index* off = row_offset_.data();
    off[0] = 0;
    for (Index i = 0; i < rows; ++i)
      off[i + 1] = off[i] + count_[std::size_t(pos_[std::size_t(i)])];
    row_j_.resize(std::size_t(off[rows]));
    cursor_.assign(off, off + rows);
    for (const auto& [m, k] : pairs_) {
      const Index a = id_[std::size_t(k)], b = id_[std::size_t(m)];
      if (a < rows) row_j_[std::size_t(cursor_[std::size_t(a)]++)] = cspm::NeighbourIndex(b);
      if (b < rows) row_j_[std::size_t(cursor_[std::size_t(b)]++)] = cspm::NeighbourIndex(a);
    }
  }

  /// Corners of the box of x into lo and hi; returns max h. Non-finite input is an error (a NaN
  /// would make the cell index undefined).
  double bounding_box(const cspm::Points<Dim>& x, const cspm::Scalars& h, double* lo, double* hi) {
    const Index n = x.cols();
    const double* xs = x.data();
    const auto box_of = [&](Index b, Index e) {
      Box box;
      for (Index i = b; i < e; ++i) {
        for (int d = 0; d < Dim; ++d) {
          const double v = xs[Dim * i + d];
          box.finite = box.finite && std::isfinite(v);
          box.lo[d] = std::min(box.lo[d], v);
          box.hi[d] = std::max(box.hi[d], v);
        }
        box.finite = box.finite && std::isfinite(h[i]);
        box.hmax = std::max(box.hmax, h[i]);
      }
      return box;
    };
    const auto join = [](Box all, const Box& b) {
      for (int d = 0; d < Dim; ++d) {
        all.lo[d] = std::min(all.lo[d], b.lo[d]);
        all.hi[d] = std::max(all.hi[d], b.hi[d]);
      }
      all.hmax = std::max(all.hmax, b.hmax);
      all.finite = all.finite && b.finite;
      return all;
    };
    const Box all = cspm::reduce(n, Box{}, box_of, join);
    if (!all.finite) {
      for (Index i = 0; i < n; ++i) {
        bool ok = std::isfinite(h[i]);
        for (int d = 0; d < Dim; ++d) ok = ok && std::isfinite(xs[Dim * i + d]);
        if (!ok)
          throw cspm::NumericalBreakdown("cell_list: particle " + std::to_string(i) +
                                         " has a non-finite position or smoothing length");
      }
    }
    for (int d = 0; d < Dim; ++d) {
      lo[d] = all.lo[d];
      hi[d] = all.hi[d];
    }
    return all.hmax;
  }

  /// The grid of the box [lo, hi] (cell coordinates from 1, a border of empty cells around)
  /// if it has at most 2 n cells, else a hashed table of 2^bits >= 2 n buckets.
  void choose_table(Index n, const double* lo, const double* hi) {
    double cells = 1, extent[Dim];
    for (int d = 0; d < Dim; ++d) cells *= extent[d] = std::floor((hi[d] - lo[d]) * inv_cell_) + 3;
    dense_ = cells <= double(2 * n);
    if (dense_) {
      std::size_t stride = 1;
      for (int d = 0; d < Dim; ++d) {
        stride_[d] = stride;
        stride *= std::size_t(extent[d]);
      }
      table_ = stride;
      return;
    }
    int bits = 4;
    while ((std::size_t(1) << bits) < std::size_t(2 * n)) ++bits;
    shift_ = 64 - bits;
    table_ = std::size_t(1) << bits;
  }

  /// Bucket of the cell with coordinates c: its row-major index in the grid, or Fibonacci
  /// hashing of the packed coordinates.
  std::size_t bucket(const std::int64_t* c) const {
    if (dense_) {
      std::size_t b = 0;
      for (int d = 0; d < Dim; ++d) b += std::size_t(c[d]) * stride_[d];
      return b;
    }
    std::uint64_t key = 0;
    for (int d = 0; d < Dim; ++d) key = key * 0x100000001b3ULL + std::uint64_t(c[d]);
    return std::size_t((key * 0x9E3779B97F4A7C15ULL) >> shift_);
  }

  /// Counting sort of the particles by bucket (stable: ascending index within a bucket), with
  /// sorted copies of positions, smoothing lengths and cell coordinates for locality. The cells
  /// and the copies in parallel, the counts and the scatter on one thread.
  void bin(const cspm::Points<Dim>& x, const cspm::Scalars& h, Index n, const double* lo) {
    const double* xs = x.data();
    constexpr double kMaxCoord = 1e15;  // far outliers share a cell: slow for them, never wrong
    coord_.resize(std::size_t(Dim * n));
    bucket_of_.resize(std::size_t(n));
    cspm::for_each_particle(n, [&](Index i) {
      std::int64_t* c = coord_.data() + Dim * i;
      for (int d = 0; d < Dim; ++d)  // from 1: the grid's cell 0 is the border
        c[d] = 1 + std::int64_t(std::min((xs[Dim * i + d] - lo[d]) * inv_cell_, kMaxCoord));
      bucket_of_[std::size_t(i)] = bucket(c);
    });
    start_.assign(table_ + 1, 0);
    for (Index i = 0; i < n; ++i) ++start_[bucket_of_[std::size_t(i)] + 1];
    for (std::size_t b = 0; b < table_; ++b) start_[b + 1] += start_[b];
    cursor_.assign(start_.begin(), start_.end() - 1);
    id_.resize(std::size_t(n));
    pos_.resize(std::size_t(n));
    for (Index i = 0; i < n; ++i) {
      const Index k = cursor_[bucket_of_[std::size_t(i)]]++;
      id_[std::size_t(k)] = i;
      pos_[std::size_t(i)] = k;
    }
    xs_.resize(std::size_t(Dim * n));
    hs_.resize(std::size_t(n));
    scoord_.resize(std::size_t(Dim * n));
    cspm::for_each_particle(n, [&](Index k) {
      const Index i = id_[std::size_t(k)];
      for (int d = 0; d < Dim; ++d) {
        xs_[std::size_t(Dim * k + d)] = xs[Dim * i + d];
        scoord_[std::size_t(Dim * k + d)] = coord_[std::size_t(Dim * i + d)];
      }
      hs_[std::size_t(k)] = h[i];
    });
  }

  /// Writes every neighbour j (original index) of the particle at sorted position k into out:
  /// the particles of the buckets of its 3^Dim adjacent cells, each bucket visited once (two
  /// cells may share a hashed bucket; its particles are distance-checked anyway). Every
  /// candidate is written and kept only if it passes: no branch per candidate.
  void scan(Index k, cspm::RowWriter& out) const {
    constexpr int kCells = Dim == 1 ? 3 : Dim == 2 ? 9 : 27;
    const std::int64_t* c = scoord_.data() + Dim * k;
    const double* xs = xs_.data();
    const double* hs = hs_.data();
    const Index* id = id_.data();
    const double hk = hs[k];
    // The particles in sorted positions [from, to) (whole buckets).
    const double support = support_;
    const auto visit = [&](Index from, Index to) {
      cspm::NeighbourIndex* room = out.room(to - from);
      Index kept = 0;
      for (Index m = from; m < to; ++m) {
        room[kept] = cspm::NeighbourIndex(id[m]);
        kept += (m != k) & cspm::neighbours::within_support<Dim>(xs + Dim * k, xs + Dim * m, hk,
                                                                 hs[m], support);
      }
      out.add(kept);
    };
    std::int64_t cc[Dim];
    if (dense_) {  // the 3 cells along axis 0 are 3 consecutive buckets: one run per row
      for (int row = 0; row < kCells / 3; ++row) {
        cc[0] = c[0] - 1;
        for (int d = 1, rest = row; d < Dim; ++d, rest /= 3) cc[d] = c[d] + rest % 3 - 1;
        const std::size_t b = bucket(cc);
        visit(start_[b], start_[b + 3]);
      }
      return;
    }
    std::size_t seen[kCells];
    int nseen = 0;
    for (int cell = 0; cell < kCells; ++cell) {
      for (int d = 0, rest = cell; d < Dim; ++d, rest /= 3) cc[d] = c[d] + rest % 3 - 1;
      const std::size_t b = bucket(cc);
      if (std::find(seen, seen + nseen, b) != seen + nseen) continue;
      seen[nseen++] = b;
      visit(start_[b], start_[b + 1]);
    }
  }

  /// A range's share of bounding_box.
  struct Box {
    double lo[Dim], hi[Dim], hmax = 0;
    bool finite = true;
    Box() {
      for (int d = 0; d < Dim; ++d) {
        lo[d] = INFINITY;
        hi[d] = -INFINITY;
      }
    }
  };
  double support_ = 0;
  bool empty_ = true;  // no point, or no reach: every row empty
  double inv_cell_ = 0;
  bool dense_ = false;                  // cells are buckets of a row-major grid (else hashed)
  std::size_t stride_[Dim] = {};        // the grid's strides
  std::size_t table_ = 0;               // buckets
  int shift_ = 60;                      // hashing: 64 - log2(table_)
  std::vector<Index> start_;            // bucket b holds sorted positions [start_[b], start_[b+1])
  std::vector<Index> cursor_;           // counting-sort cursors
  std::vector<std::size_t> bucket_of_;  // bucket of particle i
  std::vector<std::int64_t> coord_;     // cell coordinates of particle i
  std::vector<Index> id_;               // original index of sorted position k
  std::vector<Index> pos_;              // sorted position of particle i
  std::vector<std::int64_t> scoord_;    // cell coordinates of sorted position k
  std::vector<double> xs_;              // positions in sorted order
  std::vector<double> hs_;              // smoothing lengths in sorted order
  std::vector<std::pair<Index, Index>> pairs_;  // 1D: pairs (m < k) in sorted positions
  std::vector<Index> count_;                    // 1D: neighbours per sorted position
  std::vector<Index> row_offset_;               // 1D: the rows, as row() copies them out
  std::vector<cspm::NeighbourIndex> row_j_;
};

}  // namespace

CSPM_REGISTER_PLUGIN(
    NeighbourSearch, CellList, "cell_list",
    "Cell-list search, particles sorted by hashed cell (counting sort), O(N); rows as all_pairs", 1,
    2, 3);
