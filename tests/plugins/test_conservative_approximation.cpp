// Unit tests of the conservative corrected approximation (METHOD.md section 8.4, Eq. K1-K4): exact
// momentum and energy balance on any state, and the accuracy of its antisymmetrized gradients.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cspm/approximation.hpp>
#include <cspm/kernel.hpp>
#include <cspm/neighbours.hpp>
#include <cspm_internal/neighbour_store.hpp>
#include <random>
#include <string>

#include "support.hpp"

namespace cspm {
namespace {

/// Particles with their neighbour rows (kernel gradients) and an approximation's rates, with
/// Eq. 1-3 formed from them as the run does: Dv/Dt = -grad p / rho, Du/Dt = -(p / rho) div v.
template <int Dim>
struct Scene {
  Particles<Dim> ps;
  NeighbourStore<Dim> nb;
  Rates<Dim> r;

  explicit Scene(Particles<Dim> p) : ps(std::move(p)) {
    const auto kernel = test::make<Kernel, Dim>("cubic_spline");
    build_rows(*test::make<NeighbourSearch, Dim>("cell_list"), ps.x, ps.h, kernel->support(),
               ps.size(), nb);
    nb.compute_pairs(ps.x, ps.h, *kernel, PairData::gradients);
  }
  void rates(const std::string& name, const std::string& params = "") {
    r.resize(ps.size());
    test::make<Approximation, Dim>(name, params)->gradients(ps, nb.view(), r);
    for (Index i = 0; i < ps.n_owned; ++i) {
      r.dv.col(i) = -r.grad_p.col(i) / ps.rho[i];
      r.du[i] = -ps.p[i] / ps.rho[i] * r.grad_v[std::size_t(i)].trace();
    }
  }
};

template <int Dim>
void check_conserves(const std::string& params) {
  SCOPED_TRACE(std::to_string(Dim) + "D " + params);
  // G_ij = -G_ji for every pair, so sum_i m_i Dv_i/Dt = -sum_ij V_i V_j (p_i + p_j) G_ij = 0 and
  // sum_i m_i (v_i . Dv_i/Dt + Du_i/Dt) = 0 (METHOD.md section 8.4), on any state: 1e-13 of the
  // sum of the terms' magnitudes (each a few ulps, ~50 per row, and a Dim x Dim inverse). CSPM
  // itself leaves both at O(1) of that scale, which is checked too: the test can fail.
  Scene<Dim> s(test::random_gas<Dim>(Dim == 1 ? 200 : Dim == 2 ? 400 : 700, 17));
  auto balance = [&] {
    Vec<Dim> momentum = Vec<Dim>::Zero();
    double momentum_scale = 0, energy = 0, energy_scale = 0;
    for (Index i = 0; i < s.ps.size(); ++i) {
      momentum += s.ps.m[i] * s.r.dv.col(i);
      momentum_scale += s.ps.m[i] * s.r.dv.col(i).norm();
      const double work = s.ps.m[i] * s.ps.v.col(i).dot(s.r.dv.col(i));
      energy += work + s.ps.m[i] * s.r.du[i];
      energy_scale += std::abs(work) + std::abs(s.ps.m[i] * s.r.du[i]);
    }
    return std::pair{momentum.norm() / momentum_scale, std::abs(energy) / energy_scale};
  };
  s.rates("conservative_cspm", params);
  const auto [momentum, energy] = balance();
  EXPECT_LT(momentum, 1e-13);
  EXPECT_LT(energy, 1e-13);
  s.rates("cspm");
  const auto [cspm_momentum, cspm_energy] = balance();
  EXPECT_GT(cspm_momentum, 1e-3);
  EXPECT_GT(cspm_energy, 1e-3);
}

TEST(ConservativeCspm, ConservesMomentumAndEnergyOnAnyState) {
  for (const char* params : {"", "zeroth = false"}) {
    check_conserves<1>(params);
    check_conserves<2>(params);
    check_conserves<3>(params);
  }
}

/// Largest |grad p - a| / |a| and |grad v - b| / |b| over the particles whose support lies inside
/// a jittered lattice with irregular densities, for p = 3 + a.x, v = b^T x.
template <int Dim>
std::pair<double, double> interior_errors(const std::string& name, const std::string& params,
                                          double jitter, bool constant, bool irregular = true) {
  const int per_axis = Dim == 1 ? 60 : Dim == 2 ? 20 : 10;
  Scene<Dim> s(test::lattice<Dim>(per_axis, 0.1, 1.3, jitter, irregular, 5));
  Vec<Dim> a = Vec<Dim>::Zero();
  Mat<Dim> b = Mat<Dim>::Zero();
  if (!constant) {
    for (int d = 0; d < Dim; ++d) a[d] = 0.7 + d;
    b = 0.5 * Mat<Dim>::Identity();
    b(0, Dim - 1) += 0.25;
  }
  for (Index i = 0; i < s.ps.size(); ++i) {
    s.ps.p[i] = 3.0 + a.dot(s.ps.x.col(i));
    s.ps.v.col(i) = b.transpose() * s.ps.x.col(i);
  }
  s.rates(name, params);
  const double reach = 4 * 0.13 + 0.2 * jitter, top = (per_axis - 1) * 0.1 - reach;
  double ep = 0, ev = 0;
  for (Index i = 0; i < s.ps.size(); ++i) {
    bool inside = true;
    for (int d = 0; d < Dim; ++d) inside = inside && s.ps.x(d, i) > reach && s.ps.x(d, i) < top;
    if (!inside) continue;
    ep = std::max(ep, (s.r.grad_p.col(i) - a).norm() / std::max(1.0, a.norm()));
    ev = std::max(ev, (s.r.grad_v[std::size_t(i)] - b).norm() / std::max(1.0, b.norm()));
  }
  return {ep, ev};
}

TEST(ConservativeCspm, ExactOnARegularLattice) {
  // Uniform spacing and volumes: the corrections are the same for i and j, G_ij = ghat_ij, and
  // with sum_j V_j G_ij = 0 the pressure sum is CSPM's: exact for linear fields to round-off
  // (1e-12: ~10-60 terms of O(1) and a Dim x Dim inverse).
  for (const char* params : {"", "zeroth = false"}) {
    const auto [p1, v1] = interior_errors<1>("conservative_cspm", params, 0.0, false);
    const auto [p2, v2] = interior_errors<2>("conservative_cspm", params, 0.0, false);
    EXPECT_LT(std::max({p1, v1, p2, v2}), 1e-12) << params;
  }
}

TEST(ConservativeCspm, FirstOrderOnIrregularLayouts) {
  // A jittered lattice (5 % and 10 % of a spacing), interior two supports deep: the pairwise
  // pressure sum p_i + p_j gives up CSPM's exactness (grad p of a constant p = 3 is ~40 x the
  // jitter, the zeroth-order error every conservative particle method has), but the
  // corrections keep it and the linear grad v error below SPH's, correcting the zeroth moment
  // halves the pressure error, and the error is first order in the disorder. Measured ratios:
  // 0.59 (p, to SPH), 0.52-0.61 (v, to SPH), 0.52 (zeroth / none), 1.97 (jitter doubled);
  // the bounds allow +-20 % around them.
  double previous = 0;
  for (const double jitter : {0.05, 0.1}) {
    SCOPED_TRACE(jitter);
    const auto [pc, vc_const] = interior_errors<2>("conservative_cspm", "", jitter, true, false);
    const auto [p0, v0_const] =
        interior_errors<2>("conservative_cspm", "zeroth = false", jitter, true, false);
    const auto [ps, vs_const] = interior_errors<2>("sph", "", jitter, true, false);
    const auto [pl, vl] = interior_errors<2>("conservative_cspm", "", jitter, false, false);
    const auto [psl, vsl] = interior_errors<2>("sph", "", jitter, false, false);
    std::printf(
        "2D jitter %.2f: constant p: grad p error %.3g (zeroth), %.3g (none), %.3g (sph); "
        "linear v: grad v error %.3g, %.3g (sph)\n",
        jitter, pc, p0, ps, vl, vsl);
    EXPECT_EQ(vc_const, 0.0);  // a constant v: every v_j - v_i is 0
    EXPECT_LT(pc, 0.72 * ps);
    EXPECT_LT(pl, 0.72 * psl);
    EXPECT_LT(vl, 0.75 * vsl);
    EXPECT_LT(pc, 0.63 * p0);
    if (previous > 0) {
      EXPECT_GT(pc / previous, 1.6);
      EXPECT_LT(pc / previous, 2.4);
    }
    previous = pc;
  }
}

}  // namespace
}  // namespace cspm
