// Neighbour search "all_pairs": the O(N^2) reference that tests every pair (any dimension).
// Rows as in neighbours.hpp: every j != i with |x_i - x_j| < support * (h_i + h_j) / 2, ascending.
#include <cspm/neighbours.hpp>
#include <cspm/plugin.hpp>

#include "pair_criterion.hpp"

namespace {

template <int Dim>
class AllPairs : public cspm::NeighbourSearch<Dim> {
 public:
  explicit AllPairs(const cspm::Params&) {}

  void build(const cspm::Points<Dim>& x, const cspm::Scalars& h, double support, cspm::Index rows,
             cspm::Neighbours<Dim>& out) override {
    using cspm::Index;
    const Index n = x.cols();
    const double* xs = x.data();
    const double* hs = h.data();
    cspm::check_neighbour_points(n, "all_pairs");
    out.offset.resize(std::size_t(rows) + 1);
    out.j.clear();  // keeps its capacity
    out.offset[0] = 0;
    for (Index i = 0; i < rows; ++i) {
      const double* xi = xs + Dim * i;
      for (Index k = 0; k < n; ++k) {
        if (k != i &&
            cspm::neighbours::within_support<Dim>(xi, xs + Dim * k, hs[i], hs[k], support))
          out.j.push_back(cspm::NeighbourIndex(k));
      }
      out.offset[std::size_t(i) + 1] = Index(out.j.size());
    }
  }
};

}  // namespace

CSPM_REGISTER_PLUGIN(NeighbourSearch, AllPairs, "all_pairs",
                     "Reference O(N^2) search over all pairs (for tests and tiny runs)", 1, 2, 3);
