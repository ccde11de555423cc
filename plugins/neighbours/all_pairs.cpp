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

  void prepare(const cspm::Points<Dim>& x, const cspm::Scalars& h, double support,
               cspm::Index) override {
    x_ = &x;
    h_ = &h;
    support_ = support;
  }

  void row(cspm::Index i, cspm::RowWriter& out) const override {
    const double* xs = x_->data();
    const double* hs = h_->data();
    const double* xi = xs + Dim * i;
    for (cspm::Index k = 0; k < x_->cols(); ++k)
      if (k != i && cspm::neighbours::within_support<Dim>(xi, xs + Dim * k, hs[i], hs[k], support_))
        out.push(cspm::NeighbourIndex(k));
  }

 private:
  const cspm::Points<Dim>* x_ = nullptr;  // the points of the build (valid during it)
  const cspm::Scalars* h_ = nullptr;
  double support_ = 0;
};

}  // namespace

CSPM_REGISTER_PLUGIN(NeighbourSearch, AllPairs, "all_pairs",
                     "Reference O(N^2) search over all pairs (for tests and tiny runs)", 1, 2, 3);
