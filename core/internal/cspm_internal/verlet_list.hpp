// Verlet neighbour list: candidate rows from a NeighbourSearch at the support enlarged by a skin,
// reused while no point has moved (or h grown) enough to bring a new pair within support * h_ij.
#pragma once

#include <cspm/state.hpp>
#include <cspm_internal/neighbour_store.hpp>
#include <memory>
#include <vector>

namespace cspm {

/// A further test of the pairs of an update, applied while filtering (the plate filter of
/// mirror_ghosts.hpp): applies is asked once per range of rows [first, last) and sets
/// to[i - first] for each row i it may drop pairs from; keep once per such row i, for its
/// neighbours j[0, count) within support, and sets to[c] for each pair (i, j[c]) it keeps.
/// Threads call both at once for disjoint rows; no call per pair.
struct PairFilter {
  virtual ~PairFilter() = default;
  virtual void applies(Index first, Index last, bool* to) const = 0;
  virtual void keep(Index i, const NeighbourIndex* j, Index count, bool* to) const = 0;
};

/// Each update filters the candidates into the exact rows of neighbours.hpp (the same rows as
/// a fresh search, in the candidates' order) and, given a kernel, computes their pair data as
/// compute_pairs would, in the same pass. The candidates stay valid while every point moved
/// |x - x0| <= support/2 ((1 + skin) h0 - h), x0, h0 at their build; a change of the point set
/// (`layout`) or skin = 0 rebuilds at every update.
template <int Dim>
class VerletList {
 public:
  /// prepare, then filter.
  void update(NeighbourSearch<Dim>& search, const Points<Dim>& x, const Scalars& h, double support,
              double skin, Index rows, long layout, NeighbourStore<Dim>& out,
              const PairFilter* filter = nullptr, const Kernel<Dim>* kernel = nullptr,
              PairData what = PairData::gradients) {
    prepare(search, x, h, support, skin, rows, layout);
    this->filter(x, h, support, out, filter, kernel, what);
  }
  /// Candidates for the rows of points [0, rows) among all x.cols() points: kept if still
  /// valid, else searched again.
  void prepare(NeighbourSearch<Dim>& search, const Points<Dim>& x, const Scalars& h, double support,
               double skin, Index rows, long layout);
  /// Whether the candidates hold every pair of these points (prepare keeps them): of the
  /// points [0, points) only, if given, for a caller that knows the others moved with them.
  bool valid(const Points<Dim>& x, const Scalars& h, double support, double skin, Index rows,
             long layout, Index points = -1) const;
  /// Counts an update whose candidates the caller has checked with valid (no prepare).
  void reuse() { ++updates_; }
  /// The next prepare searches again, whatever moved: the points were replaced by others (a
  /// distributed run's new cut, docs/developer/distributed.md).
  void invalidate() { layout_ = -2; }
  /// Rows (offset, j) of the candidates within support x h_ij into out, without the pairs
  /// `filter` (if any) drops; with a kernel also their pair data `what` (out.x = &x).
  void filter(const Points<Dim>& x, const Scalars& h, double support, NeighbourStore<Dim>& out,
              const PairFilter* filter = nullptr, const Kernel<Dim>* kernel = nullptr,
              PairData what = PairData::gradients);

  long builds() const { return builds_; }
  long updates() const { return updates_; }
  /// The candidates and what they were built at, and the counts, to or from a checkpoint: a
  /// restarted run then filters the same candidates in the same order (a search again would
  /// order them by the cells of other positions, and sums in another order round otherwise).
  void state(StateArchive& a);

 private:
  NeighbourStore<Dim> candidates_;  // rows within support (1 + skin) h_ij at the last build
  Points<Dim> x0_;                  // positions and smoothing lengths at the last build
  Scalars h0_;
  long layout_ = -1;
  /// Flags (bool, not char: a char store could alias anything), grown as needed.
  struct Flags {
    std::unique_ptr<bool[]> flags;
    Index size = 0;
    bool* get(Index n) {
      if (size < n) flags.reset(new bool[std::size_t(size = n)]);
      return flags.get();
    }
  };
  struct alignas(64) Buffer {     // one range's of the filter's rows
    BigVector<NeighbourIndex> j;  // rows of a range c > 0 (entries, pair data) before they are
    BigVector<double> data;       // appended
    std::vector<double> scratch;  // a block's r^2 and h_ij, then the kernel's scratch
    Flags applies, kept;          // the filter's: a range's rows, a row's pairs
  };
  std::vector<Buffer> buffers_;
  std::vector<Index> count_, base_;  // each range's entries, where its rows start in out.j
  long builds_ = 0, updates_ = 0;
};

extern template class VerletList<1>;
extern template class VerletList<2>;
extern template class VerletList<3>;

}  // namespace cspm
