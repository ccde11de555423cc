// Unit tests of the dissipation plugins of issue 29: artificial conductivity (METHOD.md Eq. C1-C3),
// the reconstructed viscosity (Eq. R1-R4), the Morris-Monaghan switch (Eq. S1-S3) and the
// Riemann-solver pair pressure (Eq. G1-G5, with its HLLC solver).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cspm/approximation.hpp>
#include <cspm/exact/riemann.hpp>
#include <cspm/kernel.hpp>
#include <cspm/neighbours.hpp>
#include <cspm/stabilizer.hpp>
#include <cspm_internal/neighbour_store.hpp>
#include <random>
#include <string>

#include "../../plugins/stabilizers/hllc.hpp"
#include "support.hpp"

namespace cspm {
namespace {

/// The neighbour rows of every particle of ps with kernel gradients, and the stabilizer's rates
/// added to zero rates whose grad_v the caller may have set.
template <int Dim>
struct RateCase {
  Particles<Dim> ps;
  NeighbourStore<Dim> nb;
  Rates<Dim> out;
  std::unique_ptr<Kernel<Dim>> kernel = test::make<Kernel, Dim>("cubic_spline");
  StepContext<Dim> ctx;

  explicit RateCase(Particles<Dim> p) : ps(std::move(p)) {
    build_rows(*test::make<NeighbourSearch, Dim>("cell_list"), ps.x, ps.h, kernel->support(),
               ps.size(), nb);
    nb.compute_pairs(ps.x, ps.h, *kernel, PairData::gradients);
    out.resize(ps.size());
    ctx.kernel = kernel.get();
    ctx.dt = 1e-3;
  }
  /// grad_v and grad_p from an approximation plugin (and div_v, its trace, as the run forms it).
  void gradients(const std::string& approximation = "cspm") {
    test::make<Approximation, Dim>(approximation)->gradients(ps, nb.view(), out);
    for (Index i = 0; i < ps.n_owned; ++i) out.div_v[i] = out.grad_v[std::size_t(i)].trace();
  }
  /// Zero dv and du, then st's add_rates.
  void add(Stabilizer<Dim>& st) {
    out.dv.setZero();
    out.du.setZero();
    out.drho.setZero();
    st.add_rates(ps, nb.view(), out, ctx);
  }
  Rates<Dim> with(const std::string& name, const std::string& params = "") {
    auto st = test::make<Stabilizer, Dim>(name, params);
    add(*st);
    return out;
  }
};

// ---------------------------------------------------------------------------------------------
// artificial_conductivity (Eq. C1-C3)

template <int Dim>
void check_conductivity_conserves(const std::string& signal) {
  SCOPED_TRACE(signal);
  // Each pair's term moves m_j K_ij (u_i - u_j) from i and the same from j with the opposite
  // sign (K_ij symmetric: alpha_u, v_sig, F_ij at h_ij, rhobar_ij), so sum_i m_i du_i = 0 up to
  // round-off: 1e-14 of the sum of the magnitudes (a few ulps per term, ~50 terms per row).
  // And it is a diffusion: sum_i m_i u_i du_i = 1/2 sum_ij m_i m_j K_ij (u_i - u_j)^2 <= 0.
  RateCase<Dim> c(test::random_gas<Dim>(Dim == 1 ? 200 : Dim == 2 ? 400 : 600, 5));
  const Rates<Dim> r = c.with("artificial_conductivity", "signal = " + signal);
  double total = 0, scale = 0, variance_rate = 0;
  for (Index i = 0; i < c.ps.size(); ++i) {
    total += c.ps.m[i] * r.du[i];
    scale += std::abs(c.ps.m[i] * r.du[i]);
    variance_rate += c.ps.m[i] * c.ps.u[i] * r.du[i];
  }
  EXPECT_GT(scale, 0.0);
  EXPECT_LT(std::abs(total), 1e-14 * scale);
  EXPECT_LT(variance_rate, 0.0);
  // Energy only: no force, no density change (bitwise zero as set before the call).
  EXPECT_EQ(r.dv.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(r.drho.cwiseAbs().maxCoeff(), 0.0);
}

TEST(StabilizerArtificialConductivity, ConservesEnergyOnAnyState) {
  for (const char* signal : {"pressure", "velocity"}) {
    check_conductivity_conserves<1>(signal);
    check_conductivity_conserves<2>(signal);
    check_conductivity_conserves<3>(signal);
  }
}

TEST(StabilizerArtificialConductivity, ZeroForUniformEnergy) {
  // u_i = u_j in every pair: no term at all (bitwise 0), whatever p, rho, v do.
  RateCase<2> c(test::random_gas<2>(300, 8));
  c.ps.u.setConstant(2.5);
  for (const char* signal : {"pressure", "velocity"}) {
    const Rates<2> r = c.with("artificial_conductivity", std::string("signal = ") + signal);
    EXPECT_EQ(r.du.cwiseAbs().maxCoeff(), 0.0) << signal;
  }
}

TEST(StabilizerArtificialConductivity, PressureSignalLeavesAContactInBalanceAlone) {
  // A contact in pressure balance at rest (rho and u jump, p uniform): the pressure signal
  // sqrt(|p_i - p_j| / rhobar) is 0 in every pair, so the contact is not spread; the velocity
  // signal |v_ij . x_ij| / r is 0 at rest too, but not once the gas moves towards the contact.
  RateCase<1> c(test::lattice<1>(60, 0.01, 1.3));
  for (Index i = 0; i < c.ps.size(); ++i) {
    const bool left = c.ps.x(0, i) < 0.3;
    c.ps.rho[i] = left ? 1.0 : 0.25;
    c.ps.u[i] = left ? 2.5 : 10.0;
    c.ps.p[i] = 1.0;
  }
  EXPECT_EQ(c.with("artificial_conductivity").du.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(c.with("artificial_conductivity", "signal = velocity").du.cwiseAbs().maxCoeff(), 0.0);
  for (Index i = 0; i < c.ps.size(); ++i) c.ps.v(0, i) = c.ps.x(0, i) < 0.3 ? 0.1 : -0.1;
  EXPECT_GT(c.with("artificial_conductivity", "signal = velocity").du.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(c.with("artificial_conductivity").du.cwiseAbs().maxCoeff(), 0.0);
}

TEST(StabilizerArtificialConductivity, TwoParticlesByHand) {
  // Hot particle 0 (u = 3, p = 1.2), cold particle 1 (u = 1, p = 0.2), r = 0.1 = h, rho = 1:
  // du_0 = m alpha_u v_sig (u_0 - u_1) F / rhobar with F = dW/dr(0.1, 0.1) < 0, v_sig = 1 (p) or
  // |v_01 . x_01| / r = 0.5 (v); du_1 = -du_0 (equal masses). Closed form: 1e-15 relative.
  Particles<1> two;
  two.resize(2);
  two.x << 0.0, 0.1;
  two.v << 0.25, -0.25;
  two.m.setConstant(0.02);
  two.rho.setConstant(1.0);
  two.h.setConstant(0.1);
  two.c.setConstant(1.0);
  two.u << 3.0, 1.0;
  two.p << 1.2, 0.2;
  RateCase<1> c(two);
  const double f = c.kernel->dwdr(0.1, 0.1);
  ASSERT_LT(f, 0.0);
  struct Want {
    const char* params;
    double vsig;
  };
  for (const Want w : {Want{"alpha_u = 0.7", 1.0}, Want{"alpha_u = 0.7\nsignal = velocity", 0.5}}) {
    const Rates<1> r = c.with("artificial_conductivity", w.params);
    const double want = 0.02 * 0.7 * w.vsig * 2.0 * f / 1.0;
    EXPECT_NEAR(r.du[0], want, 1e-15 * std::abs(want)) << w.params;
    EXPECT_LT(r.du[0], 0.0);  // the hot one cools
    EXPECT_DOUBLE_EQ(r.du[1], -r.du[0]);
  }
}

TEST(StabilizerArtificialConductivity, IndependentOfThreadCount) {
  // Each particle's sum is formed by one thread in row order: bitwise the same on 1 and 3.
  RateCase<2> c(test::random_gas<2>(500, 13));
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const Scalars one = c.with("artificial_conductivity").du;
  omp_set_num_threads(3);
  const Scalars three = c.with("artificial_conductivity").du;
  omp_set_num_threads(threads);
  EXPECT_EQ(one, three);
}

// ---------------------------------------------------------------------------------------------
// reconstructed_viscosity (Eq. R1-R4)

/// A linear velocity field v = a + B^T x (uniform compression plus shear) on a jittered lattice
/// with irregular densities.
template <int Dim>
RateCase<Dim> linear_compression(double jitter) {
  auto ps = test::lattice<Dim>(Dim == 1 ? 60 : Dim == 2 ? 16 : 8, 0.1, 1.3, jitter, true, 3);
  Mat<Dim> b = -0.8 * Mat<Dim>::Identity();
  if constexpr (Dim > 1) b(0, 1) = 0.3;
  Vec<Dim> a = Vec<Dim>::Constant(0.2);
  for (Index i = 0; i < ps.size(); ++i) {
    ps.v.col(i) = a + b.transpose() * ps.x.col(i);
    ps.c[i] = 1.2;
  }
  RateCase<Dim> c(ps);
  c.gradients();  // CSPM: exact for a linear field on any layout (M_i^-1 b_i, section 4)
  return c;
}

template <int Dim>
void check_linear_field_has_no_viscosity(double jitter, const std::string& params) {
  SCOPED_TRACE(std::to_string(Dim) + "D, jitter " + std::to_string(jitter) + ", " + params);
  // With the CSPM gradient exact, q_i = q_j = v_ij . x_ij in every pair, L = q and v_ij* . x_ij
  // vanishes up to round-off: a uniform compression is no shock. The plain viscosity of the same
  // state is O(1) (checked, so the test can fail); 1e-12 of it bounds the round-off of the
  // residual jump (~1e-16 of v_ij . x_ij) through Pi, with a wide margin.
  RateCase<Dim> c = linear_compression<Dim>(jitter);
  const Rates<Dim> plain = c.with("artificial_viscosity");
  const Rates<Dim> rec = c.with("reconstructed_viscosity", params);
  const double plain_dv = plain.dv.cwiseAbs().maxCoeff(), plain_du = plain.du.cwiseAbs().maxCoeff();
  EXPECT_GT(plain_du, 1e-3);
  EXPECT_LT(rec.dv.cwiseAbs().maxCoeff(), 1e-12 * plain_dv);
  EXPECT_LT(rec.du.cwiseAbs().maxCoeff(), 1e-12 * plain_du);
}

TEST(StabilizerReconstructedViscosity, VanishesForLinearVelocityFields) {
  // Irregular layouts without the close-pair fade (eta_crit = 0), both limiters.
  for (const char* params : {"eta_crit = 0", "eta_crit = 0\nlimiter = minmod"}) {
    check_linear_field_has_no_viscosity<1>(0.3, params);
    check_linear_field_has_no_viscosity<2>(0.3, params);
    check_linear_field_has_no_viscosity<3>(0.3, params);
  }
  // A regular lattice with the defaults: no pair is closer than one local spacing, so the
  // fade does not act either.
  check_linear_field_has_no_viscosity<1>(0.0, "");
  check_linear_field_has_no_viscosity<2>(0.0, "");
}

TEST(StabilizerReconstructedViscosity, CloseParticlesGetTheViscosityBack) {
  // The same linear field on a jittered lattice with the default fade: pairs closer than one
  // spacing get part of the viscosity back (a particle overtaking another is not a linear
  // field); still less than the plain viscosity.
  RateCase<2> c = linear_compression<2>(0.3);
  const double plain = c.with("artificial_viscosity").du.sum();
  const double faded = c.with("reconstructed_viscosity").du.sum();
  EXPECT_GT(faded, 1e-6 * plain);
  EXPECT_LT(faded, plain);
}

TEST(StabilizerReconstructedViscosity, LimitedSlopesByHand) {
  // Two particles approaching, x_01 = -0.1 (x_0 = 0, x_1 = 0.1), v_01 = 2 so v_01 x_01 = -0.2;
  // slopes dv/dx = g_0, g_1 give q_k = 0.01 g_k. With h = 0.1, eta^2 = 0.01, c = rho = 1,
  // alpha = beta = 1: Pi = -phi + phi^2, phi = h (v_01 x_01 - L) / (r^2 + eta^2 h^2).
  Particles<1> two;
  two.resize(2);
  two.x << 0.0, 0.1;
  two.v << 1.0, -1.0;
  two.m.setConstant(0.01);
  two.rho.setConstant(1.0);
  two.c.setConstant(1.0);
  two.h.setConstant(0.1);
  RateCase<1> c(two);
  const double g = c.kernel->dwdr(0.1, 0.1) * -1.0;  // grad_0 W_01 (x_01 / r = -1)
  auto dv0 = [&](double jump) {
    const double phi = 0.1 * jump / (0.01 + 0.01 * 0.01);
    return -0.01 * (-phi + phi * phi) * g;
  };
  struct Want {
    double g0, g1;
    const char* limiter;
    double l;  // L(q_0, q_1)
  };
  const double q0 = 0.01 * -6.0, q1 = 0.01 * -2.0;
  for (const Want w :
       {Want{-6, -2, "van_leer", 2 * q0 * q1 / (q0 + q1)}, Want{-6, -2, "minmod", q1},
        Want{-6, 2, "van_leer", 0.0}, Want{-6, 2, "minmod", 0.0}, Want{0, -2, "van_leer", 0.0}}) {
    c.out.grad_v[0](0, 0) = w.g0;
    c.out.grad_v[1](0, 0) = w.g1;
    const Rates<1> r =
        c.with("reconstructed_viscosity", std::string("eta_crit = 0\nlimiter = ") + w.limiter);
    SCOPED_TRACE(std::string(w.limiter) + " g0 " + std::to_string(w.g0) + " g1 " +
                 std::to_string(w.g1));
    EXPECT_NEAR(r.dv(0, 0), dv0(-0.2 - w.l), 1e-13);
    EXPECT_NEAR(r.dv(0, 1), -r.dv(0, 0), 1e-15);
    EXPECT_GT(r.du[0], 0.0);
  }
  // Slopes of opposite signs or a zero one: exactly the plain viscosity of Eq. 28.
  c.out.grad_v[0](0, 0) = -6;
  c.out.grad_v[1](0, 0) = 2;
  // Same formula, same operations (at most a contraction into an FMA differs): 1e-15 relative.
  const Rates<1> rec = c.with("reconstructed_viscosity");
  const Rates<1> plain = c.with("artificial_viscosity");
  ASSERT_GT(std::abs(plain.du[0]), 0.0);
  for (Index i = 0; i < 2; ++i) {
    EXPECT_NEAR(rec.dv(0, i), plain.dv(0, i), 1e-15 * std::abs(plain.dv(0, i)));
    EXPECT_NEAR(rec.du[i], plain.du[i], 1e-15 * std::abs(plain.du[i]));
  }
}

TEST(StabilizerReconstructedViscosity, ConservesMomentumAndEnergyHeatsEveryParticle2D) {
  // Random state, random gradients (large: q ~ 30 r^2 exceeds v_ij . x_ij ~ 0.5 r, so jumps
  // are reversed by the reconstruction too): L is symmetric in (i, j), so Pi_ij = Pi_ji and
  // sum_i m_i dv_i = 0, sum_i m_i (v_i . dv_i + du_i) = 0 to round-off (1e-14 of the terms'
  // magnitudes); each pair's heating is >= 0 (both jumps approaching), so du_i >= 0 for all i.
  RateCase<2> c(test::random_gas<2>(400, 21));
  std::mt19937 gen(4);
  std::uniform_real_distribution<double> u(-30, 30);
  for (auto& g : c.out.grad_v) g << u(gen), u(gen), u(gen), u(gen);
  for (const char* params : {"", "limiter = minmod\nbeta = 2", "eta_crit = 0"}) {
    SCOPED_TRACE(params);
    const Rates<2> r = c.with("reconstructed_viscosity", params);
    Vec<2> momentum = Vec<2>::Zero();
    double momentum_scale = 0, energy = 0, energy_scale = 0;
    for (Index i = 0; i < c.ps.size(); ++i) {
      momentum += c.ps.m[i] * r.dv.col(i);
      momentum_scale += c.ps.m[i] * r.dv.col(i).norm();
      const double work = c.ps.m[i] * c.ps.v.col(i).dot(r.dv.col(i));
      energy += work + c.ps.m[i] * r.du[i];
      energy_scale += std::abs(work) + std::abs(c.ps.m[i] * r.du[i]);
      EXPECT_GE(r.du[i], 0.0) << i;
    }
    EXPECT_GT(momentum_scale, 0.0);
    EXPECT_LT(momentum.norm(), 1e-14 * momentum_scale);
    EXPECT_LT(std::abs(energy), 1e-14 * energy_scale);
  }
}

TEST(StabilizerReconstructedViscosity, GhostPairsKeepThePlainViscosity) {
  // The last 5 rows are ghosts (no gradient of their own this stage): their pairs with owned
  // particles are not reconstructed. Owned particles away from them (further than the support)
  // have the reconstruction; those next to them have at least the part of their ghost pairs.
  // The bound away from the ghosts: 1e-12 of the plain viscosity, as for the linear fields.
  RateCase<1> c = linear_compression<1>(0.0);
  c.ps.n_owned = c.ps.size() - 5;
  const Rates<1> plain = c.with("artificial_viscosity");
  const Rates<1> rec = c.with("reconstructed_viscosity");
  const Index last = c.ps.n_owned - 1;
  EXPECT_GT(rec.du[last], 0.1 * plain.du[last]);  // two ghost neighbours: their plain Pi
  EXPECT_LT(std::abs(rec.du[last - 10]), 1e-12 * plain.du[last - 10]);
}

// ---------------------------------------------------------------------------------------------
// The Morris-Monaghan switch (Eq. S1-S3), in both viscosities

TEST(ViscositySwitch, AlphaFollowsTheExactSolutionOfItsEquation) {
  // A lattice in uniform compression at div v = -D (set in the rates), c, h uniform: every alpha
  // obeys d alpha/dt = -(alpha - alpha_min) / tau + D (alpha_max - alpha) exactly over each
  // step, from alpha_max: alpha(t) = a_inf + (alpha_max - a_inf) e^(-B t), B = 1/tau + D.
  // Three steps compose to the same exponential (1e-14: round-off of three exp and products).
  for (const char* name : {"artificial_viscosity", "reconstructed_viscosity"}) {
    SCOPED_TRACE(name);
    RateCase<1> c(test::lattice<1>(30, 0.1, 1.3));
    auto st = test::make<Stabilizer, 1>(
        name, "switch = morris_monaghan\nalpha = 1.5\nalpha_min = 0.2\ndecay = 0.1");
    st->initialize(c.ps, c.ctx);
    ASSERT_EQ(c.ps.fields.count(std::string(name) + "_alpha"), 1u);
    EXPECT_EQ(c.ps.fields.at(std::string(name) + "_alpha"), Scalars::Constant(30, 1.5));
    const double tau = 0.13 / (0.1 * 1.0), d = 5.0, dt = 0.02;
    const double rate = 1 / tau + d, a_inf = (0.2 / tau + d * 1.5) / rate;
    c.ctx.dt = dt;
    for (int step = 1; step <= 3; ++step) {
      c.out.div_v.setConstant(-d);
      c.add(*st);
      st->after_step(c.ps, Neighbours<1>{}, c.ctx);
      const double want = a_inf + (1.5 - a_inf) * std::exp(-rate * dt * step);
      for (Index i = 0; i < c.ps.size(); ++i)
        EXPECT_NEAR(c.ps.fields.at(std::string(name) + "_alpha")[i], want, 1e-14) << step;
    }
    EXPECT_NEAR(st->statistics().at(std::string(name) + "_switch_mean_alpha"),
                a_inf + (1.5 - a_inf) * std::exp(-rate * dt * 3), 1e-14);
  }
}

TEST(ViscositySwitch, StaysBetweenItsBoundsForAnyStep) {
  // A step 1000 tau long: alpha lands on its equilibrium, never beyond [alpha_min, alpha_max]
  // (forward Euler would overshoot); expansion (div v > 0) is no source: it decays to alpha_min.
  RateCase<1> c(test::lattice<1>(10, 0.1, 1.3));
  auto st = test::make<Stabilizer, 1>("artificial_viscosity", "switch = morris_monaghan");
  st->initialize(c.ps, c.ctx);
  c.ctx.dt = 1000 * 0.13 / (0.1 * 1.0);
  for (const double div : {-1e4, 3.0}) {
    c.out.div_v.setConstant(div);
    c.add(*st);
    st->after_step(c.ps, Neighbours<1>{}, c.ctx);
    const Scalars& a = c.ps.fields.at("artificial_viscosity_alpha");
    EXPECT_LE(a.maxCoeff(), 1.0);
    EXPECT_GE(a.minCoeff(), 0.1);
    if (div > 0) {
      EXPECT_NEAR(a.maxCoeff(), 0.1, 1e-15);
    } else {
      EXPECT_NEAR(a.minCoeff(), (0.1 / 1.3 + 1e4) / (1 / 1.3 + 1e4), 1e-12);
    }
  }
}

TEST(ViscositySwitch, ScalesTheViscosityLikeSmallerCoefficients) {
  // alpha_i = 0.25 everywhere (alpha_max 1, beta 2): Pi is the plain viscosity's with
  // alpha = 0.25 and beta = 2 x 0.25 (the ratio kept): the same values (0.25, 0.5 exact) in the
  // same formula, up to a contraction into an FMA: 1e-14 of the largest rate.
  RateCase<2> c = linear_compression<2>(0.3);
  auto st = test::make<Stabilizer, 2>("artificial_viscosity", "switch = morris_monaghan\nbeta = 2");
  st->initialize(c.ps, c.ctx);
  c.ps.fields.at("artificial_viscosity_alpha").setConstant(0.25);
  c.add(*st);
  const Rates<2> switched = c.out;
  const Rates<2> plain = c.with("artificial_viscosity", "alpha = 0.25\nbeta = 0.5");
  EXPECT_GT(plain.du.maxCoeff(), 0.0);
  EXPECT_LE((switched.du - plain.du).cwiseAbs().maxCoeff(), 1e-14 * plain.du.cwiseAbs().maxCoeff());
  EXPECT_LE((switched.dv - plain.dv).cwiseAbs().maxCoeff(), 1e-14 * plain.dv.cwiseAbs().maxCoeff());
}

TEST(ViscositySwitch, ConservesWithParticleAlphas) {
  // Random alpha_i: alpha_ij = (alpha_i + alpha_j) / 2 is symmetric, so momentum and energy are
  // conserved as without the switch (1e-14 of the magnitudes).
  RateCase<2> c(test::random_gas<2>(400, 33));
  std::mt19937 gen(9);
  std::uniform_real_distribution<double> u(0.1, 1.0);
  for (const char* name : {"artificial_viscosity", "reconstructed_viscosity"}) {
    SCOPED_TRACE(name);
    auto st = test::make<Stabilizer, 2>(name, "switch = morris_monaghan");
    st->initialize(c.ps, c.ctx);
    for (double& a : c.ps.fields.at(std::string(name) + "_alpha")) a = u(gen);
    c.add(*st);
    Vec<2> momentum = Vec<2>::Zero();
    double momentum_scale = 0, energy = 0, energy_scale = 0;
    for (Index i = 0; i < c.ps.size(); ++i) {
      momentum += c.ps.m[i] * c.out.dv.col(i);
      momentum_scale += c.ps.m[i] * c.out.dv.col(i).norm();
      const double work = c.ps.m[i] * c.ps.v.col(i).dot(c.out.dv.col(i));
      energy += work + c.ps.m[i] * c.out.du[i];
      energy_scale += std::abs(work) + std::abs(c.ps.m[i] * c.out.du[i]);
    }
    EXPECT_GT(momentum_scale, 0.0);
    EXPECT_LT(momentum.norm(), 1e-14 * momentum_scale);
    EXPECT_LT(std::abs(energy), 1e-14 * energy_scale);
  }
}

// ---------------------------------------------------------------------------------------------
// riemann_solver (Eq. G1-G5) and its HLLC star state

TEST(HllcStar, AgainstTheExactSolverOnToroTests) {
  // Toro's five tests (Table 4.1, gamma = 1.4) and two weak jumps against the exact solver
  // (cspm::exact, Toro ch. 4). HLLC's star state is an estimate, exact only for an isolated
  // contact and (with exact wave speeds) an isolated shock: measured relative errors (p*, u*)
  // Sod-like 1: -8.3 %, -34 %; 3 and 4 (pressure ratio 1e5): -14.2 %, -17.6 %; 5 (colliding
  // shocks): -26.6 %, +11.3 %; 123 (two strong rarefactions, exact p* = 0.0019): 0, u* = 0 by
  // symmetry. A pair of particles sees a jump of one spacing, where the estimate is second order:
  // a 2 % jump in every variable gives 6e-9 and 4e-8 (compression: the shock estimate), 1.0e-4
  // and 8.8e-4 (expansion: a rarefaction taken as a discontinuity, an error of the jump squared).
  // The bounds are 1.2 x the measured, so a sign or factor error in a wave speed fails; 123's p*
  // within 0.002 absolute. Exchanging the sides and negating u gives the same p* and -u* to
  // round-off (the pair force's antisymmetry rests on it).
  struct Case {
    exact::GasState l, r;
    double p_tol, u_tol;
  };
  const Case cases[] = {{{1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 0.10, 0.41},
                        {{1.0, -2.0, 0.4}, {1.0, 2.0, 0.4}, 0.002, 0.0},
                        {{1.0, 0.0, 1000.0}, {1.0, 0.0, 0.01}, 0.17, 0.21},
                        {{1.0, 0.0, 0.01}, {1.0, 0.0, 100.0}, 0.17, 0.21},
                        {{5.99924, 19.5975, 460.894}, {5.99242, -6.19633, 46.0950}, 0.32, 0.14},
                        {{1.0, 0.1, 1.0}, {0.98, 0.08, 0.98}, 1e-8, 5e-8},
                        {{1.0, 0.08, 1.0}, {0.98, 0.1, 0.98}, 1.2e-4, 1.1e-3}};
  const double gamma = 1.4;
  for (const Case& k : cases) {
    const exact::RiemannSolver ex(k.l, k.r, gamma);
    const auto side = [gamma](const exact::GasState& g) {
      return RiemannSide{g.rho, g.v, g.p, std::sqrt(gamma * g.p / g.rho), gamma};
    };
    const RiemannStar s = hllc_star(side(k.l), side(k.r));
    SCOPED_TRACE("left p " + std::to_string(k.l.p) + ", right p " + std::to_string(k.r.p));
    std::printf("HLLC p* %.6g (exact %.6g, %.2g), u* %.6g (exact %.6g, %.2g)\n", s.p, ex.star().p,
                s.p / ex.star().p - 1, s.u, ex.star().v,
                ex.star().v != 0 ? s.u / ex.star().v - 1 : 0.0);
    if (k.u_tol > 0) {
      EXPECT_NEAR(s.p, ex.star().p, k.p_tol * ex.star().p);
      EXPECT_NEAR(s.u, ex.star().v, k.u_tol * std::abs(ex.star().v));
    } else {  // the symmetric 123 problem: u* = 0 exactly, p* near vacuum
      EXPECT_NEAR(s.p, ex.star().p, k.p_tol);
      EXPECT_EQ(s.u, 0.0);
    }
    RiemannSide l = side(k.r), r = side(k.l);
    l.u = -l.u;
    r.u = -r.u;
    const RiemannStar m = hllc_star(l, r);
    EXPECT_NEAR(m.p, s.p, 1e-14 * s.p + 1e-300);
    EXPECT_NEAR(m.u, -s.u, 1e-14 * (std::abs(s.u) + std::abs(k.l.v) + std::abs(k.r.v)));
  }
}

/// |sum_i m_i dv_i| and |sum_i m_i (v_i . dv_i + du_i)|, each over the sum of its terms' sizes.
template <int Dim>
std::pair<double, double> imbalance(const Particles<Dim>& ps, const Rates<Dim>& r) {
  Vec<Dim> momentum = Vec<Dim>::Zero();
  double momentum_scale = 0, energy = 0, energy_scale = 0;
  for (Index i = 0; i < ps.n_owned; ++i) {
    momentum += ps.m[i] * r.dv.col(i);
    momentum_scale += ps.m[i] * r.dv.col(i).norm();
    const double work = ps.m[i] * ps.v.col(i).dot(r.dv.col(i));
    energy += work + ps.m[i] * r.du[i];
    energy_scale += std::abs(work) + std::abs(ps.m[i] * r.du[i]);
  }
  EXPECT_GT(momentum_scale, 0.0);
  return {momentum.norm() / momentum_scale, std::abs(energy) / energy_scale};
}

/// A random gas with random gradients (large, so the limiter takes every branch: slopes of
/// either sign, smaller and larger than the pair's differences).
template <int Dim>
RateCase<Dim> random_riemann_case(unsigned seed) {
  RateCase<Dim> c(test::random_gas<Dim>(Dim == 1 ? 200 : Dim == 2 ? 400 : 600, seed));
  std::mt19937 gen(seed + 1);
  std::uniform_real_distribution<double> u(-30, 30);
  for (auto& g : c.out.grad_v)
    for (int k = 0; k < Dim * Dim; ++k) g.data()[k] = u(gen);
  for (Index i = 0; i < c.ps.size(); ++i)
    for (int d = 0; d < Dim; ++d) c.out.grad_p(d, i) = u(gen);
  return c;
}

template <int Dim>
void check_riemann_conserves() {
  SCOPED_TRACE(std::to_string(Dim) + "D");
  // p*_ij = p*_ji (the same problem seen from the other side), so the pair forces are
  // antisymmetric and the heating balances their work (METHOD.md Eq. G5): momentum and energy
  // to round-off, 1e-13 of the terms' magnitudes (a few ulps per term through HLLC, ~50 terms
  // per row). First order, the default and every pair reconstructed.
  RateCase<Dim> c = random_riemann_case<Dim>(31);
  for (const char* params : {"", "slope_ratio = 0", "slope_ratio = 2\nreconstruct = all"}) {
    SCOPED_TRACE(params);
    const auto [momentum, energy] = imbalance(c.ps, c.with("riemann_solver", params));
    EXPECT_LT(momentum, 1e-13);
    EXPECT_LT(energy, 1e-13);
  }
}

TEST(StabilizerRiemannSolver, ConservesMomentumAndEnergyOnAnyState) {
  check_riemann_conserves<1>();
  check_riemann_conserves<2>();
  check_riemann_conserves<3>();
}

TEST(StabilizerRiemannSolver, GalileanInvariant) {
  // A uniform velocity added to every particle changes no pair's differences, so p* and the
  // pair terms stay (HLLC's u* moves with the boost, and only differences of velocities enter
  // p*): dv, du to round-off relative to the boost (1e-12 of the rates' scale, the velocities
  // being ~10 x larger).
  RateCase<2> c = random_riemann_case<2>(8);
  const Rates<2> at_rest = c.with("riemann_solver");
  const Vec<2> boost(7.0, -4.0);
  for (Index i = 0; i < c.ps.size(); ++i) c.ps.v.col(i) += boost;
  const Rates<2> moving = c.with("riemann_solver");
  const double dv_scale = at_rest.dv.cwiseAbs().maxCoeff(),
               du_scale = at_rest.du.cwiseAbs().maxCoeff();
  ASSERT_GT(du_scale, 0.0);
  EXPECT_LT((moving.dv - at_rest.dv).cwiseAbs().maxCoeff(), 1e-12 * dv_scale);
  EXPECT_LT((moving.du - at_rest.du).cwiseAbs().maxCoeff(), 1e-12 * du_scale);
}

TEST(StabilizerRiemannSolver, UniformStateIsSteady) {
  // Uniform rho, p, c and a uniform velocity on a jittered lattice (gradients from CSPM: all
  // differences 0): every pair's problem has equal sides, and HLLC gives p* = p and u* = v.e
  // exactly for them, so no force and no heating, bitwise.
  auto ps = test::lattice<2>(16, 0.1, 1.3, 0.2, false, 9);
  for (Index i = 0; i < ps.size(); ++i) {
    ps.v.col(i) = Vec<2>(1.5, -0.5);
    ps.p[i] = 2.0;
    ps.c[i] = std::sqrt(1.4 * 2.0);
  }
  RateCase<2> c(ps);
  c.gradients();
  const Rates<2> r = c.with("riemann_solver");
  EXPECT_EQ(r.dv.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(r.du.cwiseAbs().maxCoeff(), 0.0);
}

template <int Dim>
void check_linear_field_is_not_dissipated(double jitter) {
  SCOPED_TRACE(std::to_string(Dim) + "D, jitter " + std::to_string(jitter));
  // A linear v (compression plus shear) and p with CSPM's exact gradients: each side's
  // reconstruction reaches the midpoint value of the pair (the slope equals the difference,
  // within the limiter's bound), so both sides are equal, p* = (p_i + p_j)/2, and the plugin
  // adds nothing: to round-off, 1e-10 of the first-order (slope_ratio = 0) rates, which are
  // O(1) (checked: the test can fail). Every pair approaches, so the default (separating pairs
  // reconstructed) is the first-order solver itself there, bitwise; the same field reversed
  // (an expansion) has every pair separating, and the default adds nothing to it.
  RateCase<Dim> c = linear_compression<Dim>(jitter);
  for (Index i = 0; i < c.ps.size(); ++i) {
    c.ps.p[i] = 2.0 + 0.5 * c.ps.x(0, i);
    c.ps.c[i] = std::sqrt(1.4 * c.ps.p[i] / c.ps.rho[i]);
  }
  c.gradients();
  const Rates<Dim> first = c.with("riemann_solver", "slope_ratio = 0");
  const Rates<Dim> second = c.with("riemann_solver", "reconstruct = all");
  const double dv = first.dv.cwiseAbs().maxCoeff(), du = first.du.cwiseAbs().maxCoeff();
  EXPECT_GT(du, 1e-2);
  EXPECT_LT(second.dv.cwiseAbs().maxCoeff(), 1e-10 * dv);
  EXPECT_LT(second.du.cwiseAbs().maxCoeff(), 1e-10 * du);
  const Rates<Dim> by_default = c.with("riemann_solver");
  EXPECT_EQ((by_default.dv - first.dv).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((by_default.du - first.du).cwiseAbs().maxCoeff(), 0.0);
  c.ps.v = -c.ps.v;
  c.gradients();
  const Rates<Dim> expansion = c.with("riemann_solver");
  EXPECT_LT(expansion.dv.cwiseAbs().maxCoeff(), 1e-10 * dv);
  EXPECT_LT(expansion.du.cwiseAbs().maxCoeff(), 1e-10 * du);
}

TEST(StabilizerRiemannSolver, NoDissipationForLinearFields) {
  check_linear_field_is_not_dissipated<1>(0.0);
  check_linear_field_is_not_dissipated<1>(0.3);
  check_linear_field_is_not_dissipated<2>(0.3);
  check_linear_field_is_not_dissipated<3>(0.2);
}

TEST(StabilizerRiemannSolver, GhostPairsAreFirstOrder) {
  // A linear expansion (every pair separating, so reconstructed) in 1D whose last 5 rows are
  // ghosts: their gradients are not read (garbage there changes no rate, bitwise) and their
  // pairs keep the first-order solver's dissipation, at least a tenth of the first-order rate
  // of the last owned particle (it has two ghost neighbours of its four), while a particle two
  // supports away has none (1e-10 of the first-order rate, as for the linear fields).
  RateCase<1> c = linear_compression<1>(0.0);
  for (Index i = 0; i < c.ps.size(); ++i) {
    c.ps.v.col(i) = -c.ps.v.col(i);
    c.ps.p[i] = 2.0;
    c.ps.c[i] = std::sqrt(1.4 * 2.0 / c.ps.rho[i]);
  }
  c.gradients();
  c.ps.n_owned = c.ps.size() - 5;
  const Index last = c.ps.n_owned - 1;
  const Rates<1> first = c.with("riemann_solver", "slope_ratio = 0");
  const Rates<1> rec = c.with("riemann_solver");
  EXPECT_GT(rec.du[last], 0.1 * first.du[last]);
  EXPECT_LT(std::abs(rec.du[last - 10]), 1e-10 * first.du[last - 10]);
  for (Index g = c.ps.n_owned; g < c.ps.size(); ++g) {
    c.out.grad_v[std::size_t(g)](0, 0) = 1e3;
    c.out.grad_p(0, g) = -1e3;
  }
  const Rates<1> garbage = c.with("riemann_solver");
  for (Index i = 0; i < c.ps.n_owned; ++i) {
    EXPECT_EQ(garbage.dv(0, i), rec.dv(0, i));
    EXPECT_EQ(garbage.du[i], rec.du[i]);
  }
}

TEST(StabilizerRiemannSolver, LimitedStatesByHand) {
  // Two particles at x = 0 and 0.1 approaching (v = 1, -1), p = 1 and 0.5, rho = 1, c =
  // sqrt(1.4 p): the pair's differences are du = -2, dp = -0.5 over r = 0.1. Particle 0's
  // force is -2 w (p* - pbar) e / rho with w = V_1 e . grad_0 W_01 and e = +x, p* from HLLC
  // between the reconstructed sides u_0 + L(s_0, du)/2, u_1 - L(s_1, du)/2 (p alike), s_k =
  // 0.1 x the slope.
  Particles<1> two;
  two.resize(2);
  two.x << 0.0, 0.1;
  two.v << 1.0, -1.0;
  two.m.setConstant(0.1);
  two.rho.setConstant(1.0);
  two.p << 1.0, 0.5;
  for (Index i = 0; i < 2; ++i) two.c[i] = std::sqrt(1.4 * two.p[i]);
  two.h.setConstant(0.1);
  RateCase<1> c(two);
  const double w = 0.1 * -c.kernel->dwdr(0.1, 0.1);  // V_1 |dW/dr|
  auto force = [&](double s_u0, double s_u1, double s_p0, double s_p1) {
    const RiemannStar st = hllc_star({1.0, 1.0 + s_u0 / 2, 1.0 + s_p0 / 2, two.c[0], 1.4},
                                     {1.0, -1.0 - s_u1 / 2, 0.5 - s_p1 / 2, two.c[1], 1.4});
    return -2 * w * (st.p - 0.75);
  };
  auto set = [&](double gu0, double gu1, double gp0, double gp1) {
    c.out.grad_v[0](0, 0) = gu0;
    c.out.grad_v[1](0, 0) = gu1;
    c.out.grad_p(0, 0) = gp0;
    c.out.grad_p(0, 1) = gp1;
  };
  const double first = c.with("riemann_solver", "slope_ratio = 0").dv(0, 0);
  EXPECT_NEAR(first, force(0, 0, 0, 0), 1e-14 * std::abs(first));
  EXPECT_LT(first, 0.0);  // the compression pushes particle 0 back
  // Slopes of the differences' sign and smaller (|s| < |d|): taken as they are, for an
  // approaching pair only with reconstruct = all (the default keeps it first order).
  set(-5, -15, -2, -4);
  EXPECT_EQ(c.with("riemann_solver").dv(0, 0), first);
  const std::string all = "reconstruct = all";
  EXPECT_NEAR(c.with("riemann_solver", all).dv(0, 0), force(-0.5, -1.5, -0.2, -0.4), 1e-13);
  // Larger than theta |d|: cut to theta d, both sides at the pair's mean with theta = 1 (no
  // force: the sides are equal), a quarter of the difference apart with theta = 0.5.
  set(-50, -30, -20, -9);
  EXPECT_NEAR(c.with("riemann_solver", all).dv(0, 0), 0.0, 1e-13);
  EXPECT_NEAR(c.with("riemann_solver", all + "\nslope_ratio = 0.5").dv(0, 0),
              force(-1.0, -1.0, -0.25, -0.25), 1e-13);
  // An extremum at either particle (its slope against the pair's difference): that side stays
  // first order; at both, the first-order force exactly.
  set(5, -15, 2, -4);
  EXPECT_NEAR(c.with("riemann_solver", all).dv(0, 0), force(0, -1.5, 0, -0.4), 1e-13);
  set(5, 15, 2, 4);
  EXPECT_EQ(c.with("riemann_solver", all).dv(0, 0), first);
}

}  // namespace
}  // namespace cspm
