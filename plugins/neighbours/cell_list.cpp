// Neighbour search "cell_list": particles binned by counting sort into a dense grid of cells of
// size >= support * max h; each particle scans its 3^Dim adjacent cells (any dimension).
#include <algorithm>
#include <cmath>
#include <cspm/errors.hpp>
#include <cspm/neighbours.hpp>
#include <cspm/registry.hpp>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "pair_criterion.hpp"

namespace {

using cspm::Index;

/// Rows identical to all_pairs (same criterion, sorted ascending in j) at O(N) cost for
/// quasi-uniform layouts. The grid covers the bounding box; its cell count is capped at a few
/// times N by enlarging the cells, so far-away particles cost time, never memory. Buffers are
/// kept between calls: no allocation after the first call at the same size.
template <int Dim>
class CellList : public cspm::NeighbourSearch<Dim> {
 public:
  explicit CellList(const cspm::Params&) {}

  void build(const cspm::Points<Dim>& x, const cspm::Scalars& h, double support,
             cspm::Neighbours<Dim>& out) override {
    const Index n = x.cols();
    out.offset.resize(std::size_t(n) + 1);
    out.offset[0] = 0;
    if (!(support > 0)) throw std::invalid_argument("cell_list: the kernel support must be > 0");
    double hmax = 0.0;
    double lo[Dim] = {}, hi[Dim] = {};
    if (n > 0) {
      hmax = bounding_box(x, h, lo, hi);
    }
    const double reach = support * hmax;  // the largest pair distance that can be a neighbour
    if (n == 0 || !(reach > 0)) {
      std::fill(out.offset.begin(), out.offset.end(), Index(0));
      out.j.clear();
      return;
    }
    make_grid(n, reach, lo, hi);
    bin(x, h, n, lo);

    // Pass 1: row lengths (into offset[i + 1]), then their prefix sum.
#pragma omp parallel for schedule(dynamic, 64)
    for (Index k = 0; k < n; ++k) {
      Index count = 0;
      scan(k, support, [&](Index) { ++count; });
      out.offset[std::size_t(id_[std::size_t(k)]) + 1] = count;
    }
    for (Index i = 0; i < n; ++i) out.offset[std::size_t(i) + 1] += out.offset[std::size_t(i)];
    out.j.resize(std::size_t(out.offset[std::size_t(n)]));

    // Pass 2: fill each row and sort it (candidates arrive in cell order).
    Index* js = out.j.data();
    const Index* offset = out.offset.data();
#pragma omp parallel for schedule(dynamic, 64)
    for (Index k = 0; k < n; ++k) {
      const Index i = id_[std::size_t(k)];
      Index* row = js + offset[i];
      Index e = 0;
      scan(k, support, [&](Index j) { row[e++] = j; });
      std::sort(row, row + e);
    }
  }

 private:
  /// Bounding box of x into lo, hi; returns max h. Non-finite input is an error (a NaN would
  /// make the cell index undefined).
  static double bounding_box(const cspm::Points<Dim>& x, const cspm::Scalars& h, double* lo,
                             double* hi) {
    const Index n = x.cols();
    const double* xs = x.data();
    double hmax = 0.0;
    for (int d = 0; d < Dim; ++d) lo[d] = hi[d] = xs[d];
    bool finite = true;
    for (Index i = 0; i < n; ++i) {
      for (int d = 0; d < Dim; ++d) {
        const double v = xs[Dim * i + d];
        finite = finite && std::isfinite(v);
        lo[d] = std::min(lo[d], v);
        hi[d] = std::max(hi[d], v);
      }
      finite = finite && std::isfinite(h[i]);
      hmax = std::max(hmax, h[i]);
    }
    if (!finite) {
      for (Index i = 0; i < n; ++i) {
        bool ok = std::isfinite(h[i]);
        for (int d = 0; d < Dim; ++d) ok = ok && std::isfinite(xs[Dim * i + d]);
        if (!ok)
          throw cspm::NumericalBreakdown("cell_list: particle " + std::to_string(i) +
                                   " has a non-finite position or smoothing length");
      }
    }
    return hmax;
  }

  /// Chooses the cell size (>= reach, enlarged until there are at most ~4 N cells) and the grid
  /// dimensions over the box [lo, hi].
  void make_grid(Index n, double reach, const double* lo, const double* hi) {
    // The margin keeps two points closer than `reach` in adjacent cells despite the rounding of
    // (x - lo) / cell (relative error ~1e-16 times the cell count per axis).
    cell_ = reach * (1.0 + 1e-6);
    const double cap = 4.0 * double(n) + 16.0;
    for (;;) {
      double total = 1.0;
      for (int d = 0; d < Dim; ++d) total *= std::floor((hi[d] - lo[d]) / cell_) + 1.0;
      if (total <= cap) break;
      cell_ *= 1.01 * std::pow(total / cap, 1.0 / Dim);
    }
    inv_cell_ = 1.0 / cell_;
    cells_ = 1;
    for (int d = 0; d < Dim; ++d) {
      dims_[d] = Index(std::floor((hi[d] - lo[d]) / cell_)) + 1;
      cells_ *= dims_[d];
    }
  }

  /// Counting sort of the particles by cell (stable: ascending index within a cell), with
  /// sorted copies of positions and smoothing lengths for locality.
  void bin(const cspm::Points<Dim>& x, const cspm::Scalars& h, Index n, const double* lo) {
    const double* xs = x.data();
    coord_.resize(std::size_t(Dim * n));
    cell_of_.resize(std::size_t(n));
    start_.assign(std::size_t(cells_) + 1, 0);
    for (Index i = 0; i < n; ++i) {
      Index lin = 0;
      for (int d = Dim - 1; d >= 0; --d) {
        const Index c = std::min(Index((xs[Dim * i + d] - lo[d]) * inv_cell_), dims_[d] - 1);
        coord_[std::size_t(Dim * i + d)] = c;
        lin = lin * dims_[d] + c;
      }
      cell_of_[std::size_t(i)] = lin;
      ++start_[std::size_t(lin) + 1];
    }
    for (Index c = 0; c < cells_; ++c) start_[std::size_t(c) + 1] += start_[std::size_t(c)];
    cursor_.assign(start_.begin(), start_.end() - 1);
    id_.resize(std::size_t(n));
    for (Index i = 0; i < n; ++i)
      id_[std::size_t(cursor_[std::size_t(cell_of_[std::size_t(i)])]++)] = i;
    xs_.resize(std::size_t(Dim * n));
    hs_.resize(std::size_t(n));
    scoord_.resize(std::size_t(Dim * n));
    for (Index k = 0; k < n; ++k) {
      const Index i = id_[std::size_t(k)];
      for (int d = 0; d < Dim; ++d) {
        xs_[std::size_t(Dim * k + d)] = xs[Dim * i + d];
        scoord_[std::size_t(Dim * k + d)] = coord_[std::size_t(Dim * i + d)];
      }
      hs_[std::size_t(k)] = h[i];
    }
  }

  /// Calls emit(j) for every neighbour j (original index) of the particle at sorted position k.
  /// Along axis 0 the three adjacent cells are contiguous in the sorted order, so each of the
  /// 3^(Dim-1) rows of cells is one range.
  template <class Emit>
  void scan(Index k, double support, Emit&& emit) const {
    const Index* c = scoord_.data() + Dim * k;
    const double* xk = xs_.data() + Dim * k;
    const double hk = hs_[std::size_t(k)];
    const Index a0 = std::max<Index>(c[0] - 1, 0), b0 = std::min<Index>(c[0] + 1, dims_[0] - 1);
    auto row = [&](Index base) {  // base = linear index of (0, c1, c2)
      const Index first = start_[std::size_t(base + a0)], last = start_[std::size_t(base + b0) + 1];
      for (Index m = first; m < last; ++m) {
        if (m != k && cspm::neighbours::within_support<Dim>(xk, xs_.data() + Dim * m, hk,
                                                            hs_[std::size_t(m)], support))
          emit(id_[std::size_t(m)]);
      }
    };
    if constexpr (Dim == 1) {
      row(0);
    } else {
      const Index a1 = std::max<Index>(c[1] - 1, 0), b1 = std::min<Index>(c[1] + 1, dims_[1] - 1);
      if constexpr (Dim == 2) {
        for (Index c1 = a1; c1 <= b1; ++c1) row(c1 * dims_[0]);
      } else {
        const Index a2 = std::max<Index>(c[2] - 1, 0), b2 = std::min<Index>(c[2] + 1, dims_[2] - 1);
        for (Index c2 = a2; c2 <= b2; ++c2)
          for (Index c1 = a1; c1 <= b1; ++c1) row((c2 * dims_[1] + c1) * dims_[0]);
      }
    }
  }

  double cell_ = 0, inv_cell_ = 0;
  Index dims_[Dim] = {};
  Index cells_ = 0;
  std::vector<Index> start_;    // particles of cell c are sorted positions [start_[c], start_[c+1])
  std::vector<Index> cursor_;   // counting-sort cursors
  std::vector<Index> cell_of_;  // linear cell of particle i
  std::vector<Index> coord_;    // cell coordinates of particle i
  std::vector<Index> id_;       // original index of sorted position k
  std::vector<Index> scoord_;   // cell coordinates of sorted position k
  std::vector<double> xs_;      // positions in sorted order
  std::vector<double> hs_;      // smoothing lengths in sorted order
};

}  // namespace

void register_cell_list(cspm::Registry& r) {
  cspm::register_plugin<cspm::NeighbourSearch, CellList, 1, 2, 3>(
      r, "cell_list", "Cell-list search on a dense grid (counting sort), O(N); rows as all_pairs",
      {});
}
