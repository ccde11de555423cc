// Neighbour lists (compressed rows) with the pair geometry and kernel values cached per entry,
// computed once per rate evaluation: grad_i W_ij = dW/dr(r_ij, h_ij) (x_i - x_j) / r_ij.
#pragma once

#include <cspm/kernel.hpp>
#include <cspm/types.hpp>
#include <vector>

namespace cspm {

/// What compute_pairs caches per entry: the gradients (dx, gradw) for the rates, or the kernel
/// values (w) for a Shepard average.
enum class PairData { gradients, values };

/// Row i (i < rows()) lists every j != i among all points with |x_i - x_j| < support * h_ij,
/// h_ij = (h_i + h_j) / 2, in an order that depends on the positions only (never on threads).
template <int Dim>
struct Neighbours {
  std::vector<Index> offset;  // row i is [offset[i], offset[i+1])
  std::vector<Index> j;       // neighbour index per entry
  Points<Dim> dx;             // x_i - x_j per entry (PairData::gradients)
  Points<Dim> gradw;          // grad_i W(x_i - x_j, h_ij) (PairData::gradients)
  std::vector<double> w;      // W(r_ij, h_ij) (PairData::values)

  Index rows() const { return offset.empty() ? 0 : Index(offset.size()) - 1; }
  Index entries() const { return Index(j.size()); }

  /// One pass over the rows (offset, j): fills dx and gradw, or w, from the positions, the
  /// smoothing lengths and one kernel call per row. No allocation once sized.
  void compute_pairs(const Points<Dim>& x, const Scalars& h, const Kernel<Dim>& kernel,
                     PairData what);
};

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
