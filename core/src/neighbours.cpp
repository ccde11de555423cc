// The core's neighbour rows (neighbour_store.hpp): rows from a search, joined in row order, and
// the pair data cached per entry once per rate evaluation (grad_i W_ij = dW/dr (x_i - x_j) / r).
#include <algorithm>
#include <cmath>
#include <cspm/execution.hpp>
#include <cspm_internal/chunks.hpp>
#include <cspm_internal/neighbour_store.hpp>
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
void pair_pass(NeighbourStore<Dim>& nb, const Points<Dim>& x, const Scalars& h,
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

/// A row writer over one of the store's buffers: it grows the buffer (never shrinks it), so the
/// room a search asks for is mapped once and reused from build to build.
class BufferWriter final : public RowWriter {
 public:
  explicit BufferWriter(BigVector<NeighbourIndex>& buf) : buf_(buf) {
    data_ = buf.data();
    capacity_ = Index(buf.size());
  }
  Index end() const { return end_; }

 private:
  void grow(Index need) override {
    buf_.resize(std::max(std::size_t(need), buf_.capacity()));  // new entries not zeroed
    data_ = buf_.data();
    capacity_ = Index(buf_.size());
  }
  BigVector<NeighbourIndex>& buf_;
};

}  // namespace

template <int Dim>
void build_rows(NeighbourSearch<Dim>& search, const Points<Dim>& x, const Scalars& h,
                double support, Index rows, NeighbourStore<Dim>& out) {
  check_neighbour_points(x.cols(), "the neighbour search");
  if (rows < 0 || rows > x.cols()) throw std::invalid_argument("build_rows: rows out of range");
  search.prepare(x, h, support, rows);
  out.offset.resize(std::size_t(rows) + 1);
  const int nc = internal::chunk_count();
  if (out.range_rows.size() < std::size_t(nc)) out.range_rows.resize(std::size_t(nc));
  out.range_entries.assign(std::size_t(nc), 0);
  Index* offset = out.offset.data();
  // Range 0 writes into out.j itself, the others into buffers of their own, appended after.
  internal::for_each_chunk(rows, nc, [&](int c, Index first, Index last) {
    BigVector<NeighbourIndex>& buf = c == 0 ? out.j : out.range_rows[std::size_t(c)];
    BufferWriter to(buf);
    for (Index i = first; i < last; ++i) {
      [[maybe_unused]] const Index from = to.end();
      search.row(i, to);
      offset[i + 1] = to.end();
#ifdef CSPM_SORTED_ROWS
      // The row in ascending index order: a rank's local order is the particles' id order, so
      // its sums then run in the same order as in one process (docs/developer/distributed.md).
      std::sort(buf.data() + from, buf.data() + to.end());
#endif
    }
    out.range_entries[std::size_t(c)] = to.end();
  });
  internal::join_chunk_rows(
      rows, nc, out.range_entries.data(), out.range_base, offset,
      [&](Index total) { resize_with_room(out.j, std::size_t(total)); },
      [&](int c, Index at) {
        const auto& buf = out.range_rows[std::size_t(c)];
        std::copy(buf.begin(), buf.begin() + out.range_entries[std::size_t(c)], out.j.begin() + at);
      });
}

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
void NeighbourStore<Dim>::compute_pairs(const Points<Dim>& x, const Scalars& h,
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
template struct NeighbourStore<1>;
template struct NeighbourStore<2>;
template struct NeighbourStore<3>;
template void build_rows(NeighbourSearch<1>&, const Points<1>&, const Scalars&, double, Index,
                         NeighbourStore<1>&);
template void build_rows(NeighbourSearch<2>&, const Points<2>&, const Scalars&, double, Index,
                         NeighbourStore<2>&);
template void build_rows(NeighbourSearch<3>&, const Points<3>&, const Scalars&, double, Index,
                         NeighbourStore<3>&);

}  // namespace cspm
