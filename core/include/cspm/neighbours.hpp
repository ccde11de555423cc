// Neighbour lists (compressed rows) with the pair geometry and kernel values cached per entry.
// Row i lists every j != i with |x_i - x_j| < support * (h_i + h_j) / 2, in ascending j.
#pragma once

#include <cspm/kernel.hpp>
#include <cspm/types.hpp>
#include <vector>

namespace cspm {

template <int Dim>
struct Neighbours {
  std::vector<Index> offset;  // row i is [offset[i], offset[i+1])
  std::vector<Index> j;       // neighbour index per entry
  Points<Dim> dx;             // x_i - x_j per entry
  std::vector<double> r;      // |x_i - x_j|
  std::vector<double> hij;    // (h_i + h_j) / 2
  std::vector<double> w;      // W(r, h_ij)
  std::vector<double> dwdr;   // dW/dr(r, h_ij)
  Points<Dim> gradw;          // grad_i W(x_i - x_j, h_ij)

  Index rows() const { return offset.empty() ? 0 : Index(offset.size()) - 1; }
  Index entries() const { return Index(j.size()); }

  /// Fills dx, r, hij from the rows (offset, j) and the positions and smoothing lengths.
  void compute_geometry(const Points<Dim>& x, const Scalars& h);
  /// Fills w and gradw with `kernel` (after compute_geometry).
  void compute_kernel(const Kernel<Dim>& kernel);
};

/// Neighbour search interface: builds the rows (offset, j) for all particles.
template <int Dim>
class NeighbourSearch {
 public:
  virtual ~NeighbourSearch() = default;
  /// For every particle i in [0, x.cols()): all j != i with |x_i - x_j| < support*(h_i+h_j)/2,
  /// in ascending j. Fills out.offset and out.j only.
  virtual void build(const Points<Dim>& x, const Scalars& h, double support,
                     Neighbours<Dim>& out) = 0;
};

}  // namespace cspm
