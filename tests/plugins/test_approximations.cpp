// Unit tests of the approximations: CSPM (Eq. 24-27) reproduces constant and linear fields
// to round-off on irregular layouts and next to a free end, where standard SPH does not.
#include <gtest/gtest.h>

#include <cspm/approximation.hpp>
#include <cspm/kernel.hpp>
#include <cspm/neighbours.hpp>
#include <cspm_internal/neighbour_store.hpp>
#include <random>

#include "support.hpp"

namespace cspm {
namespace {

template <int Dim>
struct Fixture {
  Particles<Dim> ps;
  NeighbourStore<Dim> nb;
  Rates<Dim> rates;
  Vec<Dim> a;  // linear field coefficients
  Mat<Dim> b;

  Fixture(int per_axis, double jitter)
      : ps(test::lattice<Dim>(per_axis, 0.1, 1.3, jitter, true, 42)) {
    auto kernel = test::make<Kernel, Dim>("cubic_spline");
    auto search = test::make<NeighbourSearch, Dim>("all_pairs");
    build_rows(*search, ps.x, ps.h, kernel->support(), ps.size(), nb);
    nb.compute_pairs(ps.x, ps.h, *kernel, PairData::gradients);
    for (int d = 0; d < Dim; ++d) a[d] = 0.7 + d;
    b = Mat<Dim>::Identity() * 0.5;
    b(0, Dim - 1) += 0.25;
    for (Index i = 0; i < ps.size(); ++i) {
      ps.p[i] = 3.0 + a.dot(ps.x.col(i));         // p = 3 + a.x
      ps.v.col(i) = b.transpose() * ps.x.col(i);  // v_k = sum_l b(l,k) x_l: grad v = b
    }
  }

  /// Largest error of grad p and grad v over all particles.
  std::pair<double, double> errors(const std::string& approximation) {
    auto approx = test::make<Approximation, Dim>(approximation);
    rates.resize(ps.size());
    approx->gradients(ps, nb, rates);
    double ep = 0, ev = 0;
    for (Index i = 0; i < ps.size(); ++i) {
      ep = std::max(ep, (rates.grad_p.col(i) - a).norm());
      ev = std::max(ev, (rates.grad_v[std::size_t(i)] - b).norm());
    }
    return {ep, ev};
  }
};

// Round-off: the sums have ~10-50 terms of O(1); 1e-12 leaves a wide margin over 1e-15 and
// is far below the O(1) errors of SPH at a free end.
constexpr double kRoundOff = 1e-12;

TEST(Approximation, CspmLinearExact1D) {
  Fixture<1> f(40, 0.3);
  const auto [ep, ev] = f.errors("cspm");
  EXPECT_LT(ep, kRoundOff);
  EXPECT_LT(ev, kRoundOff);
}

TEST(Approximation, CspmLinearExact2D) {
  Fixture<2> f(15, 0.3);
  const auto [ep, ev] = f.errors("cspm");
  EXPECT_LT(ep, kRoundOff);
  EXPECT_LT(ev, kRoundOff);
}

TEST(Approximation, CspmLinearExact3D) {
  Fixture<3> f(7, 0.2);
  const auto [ep, ev] = f.errors("cspm");
  EXPECT_LT(ep, kRoundOff);
  EXPECT_LT(ev, kRoundOff);
}

TEST(Approximation, SphIsNotExactAtFreeEnds) {
  Fixture<1> f(40, 0.3);
  const auto [ep, ev] = f.errors("sph");
  // At a free end the SPH sums lose half the kernel: O(1) errors, not round-off.
  EXPECT_GT(ep, 0.1);
  EXPECT_GT(ev, 0.1);
}

TEST(Approximation, CspmConstantFieldGivesZeroGradient) {
  Fixture<2> f(12, 0.3);
  for (Index i = 0; i < f.ps.size(); ++i) {
    f.ps.p[i] = 2.5;
    f.ps.v.col(i) = Vec<2>(0.3, -0.1);
  }
  f.a.setZero();
  f.b.setZero();
  const auto [ep, ev] = f.errors("cspm");
  EXPECT_LT(ep, kRoundOff);
  EXPECT_LT(ev, kRoundOff);
}

TEST(Approximation, CspmCountsFallbackForIsolatedParticle) {
  Particles<2> ps;
  ps.resize(3);
  ps.x << 0, 0.05, 10, 0, 0, 10;  // two close particles on a line (rank-1 M), one isolated
  ps.m.setConstant(0.01);
  ps.rho.setConstant(1);
  ps.h.setConstant(0.1);
  ps.p << 1, 2, 3;
  NeighbourStore<2> nb;
  auto kernel = test::make<Kernel, 2>("cubic_spline");
  build_rows(*test::make<NeighbourSearch, 2>("all_pairs"), ps.x, ps.h, kernel->support(), ps.size(),
             nb);
  nb.compute_pairs(ps.x, ps.h, *kernel, PairData::gradients);
  auto approx = test::make<Approximation, 2>("cspm");
  Rates<2> r;
  r.resize(3);
  approx->gradients(ps, nb, r);
  EXPECT_EQ(approx->statistics().at("cspm_fallbacks_total"), 3.0);
  EXPECT_TRUE(r.grad_p.allFinite());
}

}  // namespace
}  // namespace cspm
