// Unit tests of the stabilizers: velocity field smoothing (METHOD.md Eq. 31), initial smoothing
// (Eq. 32, Monaghan 1997; Eq. I1-I2), the Monaghan-Gingold artificial viscosity (Eq. 28-29) and
// the density summation (Eq. D1).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cspm/errors.hpp>
#include <cspm/kernel.hpp>
#include <cspm/neighbours.hpp>
#include <cspm/stabilizer.hpp>
#include <cspm_internal/neighbour_store.hpp>
#include <cstdio>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "support.hpp"

namespace cspm {
namespace {

/// "key = value" with the value printed exactly.
std::string param(const std::string& key, double value) {
  std::ostringstream s;
  s.precision(17);
  s << key << " = " << value;
  return s.str();
}

/// Kernel, neighbour search and a step context pointing at them.
template <int Dim>
struct Tools {
  std::unique_ptr<Kernel<Dim>> kernel = test::make<Kernel, Dim>("cubic_spline");
  std::unique_ptr<NeighbourSearch<Dim>> search = test::make<NeighbourSearch, Dim>("cell_list");
  StepContext<Dim> ctx;
  Tools() { ctx.kernel = kernel.get(); }
};

/// Applies velocity_smoothing with h_factor `calls` times (same plugin object).
template <int Dim>
void smooth(Particles<Dim>& ps, double h_factor, int calls = 1) {
  Tools<Dim> t;
  auto st = test::make<Stabilizer, Dim>("velocity_smoothing", param("h_factor", h_factor));
  for (int k = 0; k < calls; ++k) test::after_step(*st, ps, *t.search, t.ctx);
}

/// Whether every lattice coordinate of particle i is at least `reach` from the lattice's edges:
/// then the whole kernel support of i lies inside the lattice.
template <int Dim>
bool interior(const Particles<Dim>& ps, Index i, double x_max, double reach) {
  for (int d = 0; d < Dim; ++d)
    if (ps.x(d, i) < reach - 1e-12 || ps.x(d, i) > x_max - reach + 1e-12) return false;
  return true;
}

// ---------------------------------------------------------------------------------------------
// velocity_smoothing (Eq. 31)

template <int Dim>
void check_uniform_field(int per_axis) {
  // Jittered lattice, irregular volumes: a Shepard average reproduces a constant exactly up to
  // round-off (sum c W V / sum W V = c): ~10-50 terms of O(1) give a few 1e-16.
  auto ps = test::lattice<Dim>(per_axis, 0.1, 1.3, 0.3, true);
  Vec<Dim> v0;
  for (int d = 0; d < Dim; ++d) v0[d] = 0.3 - 0.7 * d;
  for (Index i = 0; i < ps.size(); ++i) ps.v.col(i) = v0;
  smooth(ps, 1.0);
  for (Index i = 0; i < ps.size(); ++i) EXPECT_LT((ps.v.col(i) - v0).norm(), 1e-14) << i;
}

TEST(StabilizerVelocitySmoothing, UniformFieldExact1D) {
  check_uniform_field<1>(60);
}
TEST(StabilizerVelocitySmoothing, UniformFieldExact2D) {
  check_uniform_field<2>(15);
}

template <int Dim>
void check_linear_field(int per_axis, double h_factor) {
  // Regular lattice, uniform volumes and h: where the whole support of W' lies inside the
  // lattice, the first moment sum_j W'_ij V_j (x_j - x_i) vanishes by symmetry, so the Shepard
  // average reproduces a linear field. Tolerance 1e-12: round-off of sums of ~10-50 terms of
  // O(1) (a few 1e-16) and of the nearly-but-not-bitwise symmetric distances i*dx - j*dx, with a
  // wide margin, yet far below the O(1e-2) error next to a free end (also checked).
  const double dx = 0.1, h = 1.3 * dx;
  auto ps = test::lattice<Dim>(per_axis, dx, h / dx);
  Vec<Dim> a;
  Mat<Dim> b;
  for (int d = 0; d < Dim; ++d) a[d] = 0.2 + d;
  b = Mat<Dim>::Identity() * 0.5;
  b(0, Dim - 1) += 0.25;
  auto field = [&](const Vec<Dim>& x) -> Vec<Dim> { return a + b.transpose() * x; };
  for (Index i = 0; i < ps.size(); ++i) ps.v.col(i) = field(ps.x.col(i));
  smooth(ps, h_factor);
  const double x_max = (per_axis - 1) * dx, reach = 2.0 * h_factor * h;  // cubic: support 2h'
  double interior_error = 0, edge_error = 0;
  Index interior_count = 0;
  for (Index i = 0; i < ps.size(); ++i) {
    const double err = (ps.v.col(i) - field(ps.x.col(i))).norm();
    if (interior(ps, i, x_max, reach)) {
      interior_error = std::max(interior_error, err);
      ++interior_count;
    } else {
      edge_error = std::max(edge_error, err);
    }
  }
  EXPECT_GT(interior_count, 0);
  EXPECT_LT(interior_error, 1e-12);
  EXPECT_GT(edge_error, 1e-3);  // a free end biases the average: why only the interior is exact
}

TEST(StabilizerVelocitySmoothing, LinearFieldExactInInterior1D) {
  check_linear_field<1>(60, 1.0);
  check_linear_field<1>(60, 1.5);
}
TEST(StabilizerVelocitySmoothing, LinearFieldExactInInterior2D) {
  check_linear_field<2>(20, 1.0);
  check_linear_field<2>(20, 1.5);
}

TEST(StabilizerVelocitySmoothing, DampsZigZagMode1D) {
  // 1D regular lattice, spacing 1, h = 1, v_i = (-1)^i. With W(q) ~ 1 - 3/2 q^2 + 3/4 q^3 (q < 1),
  // (2 - q)^3 / 4 (1 <= q < 2) and q = k / h' at the lattice distances k, an interior particle
  // gets v_new / v_old = sum_k (-1)^k W(k/h') / sum_k W(k/h') (the normalisation cancels):
  //   h' = 0.5: no neighbour inside r < 2h' = 1            -> 1        (no damping)
  //   h' = 1:   W = 1, 1/4 (k = +-1)                        -> (1 - 1/2) / (1 + 1/2) = 1/3
  //   h' = 1.5: W = 1, 5/9 (k = +-1), 2/27 (k = +-2)        -> (1/27) / (61/27) = 1/61
  struct Case {
    double h_factor, factor, bound;
  };
  for (const Case c :
       {Case{0.5, 1.0, 1.0}, Case{1.0, 1.0 / 3.0, 0.34}, Case{1.5, 1.0 / 61, 0.02}}) {
    auto ps = test::lattice<1>(41, 1.0, 1.0);
    for (Index i = 0; i < ps.size(); ++i) ps.v(0, i) = (i % 2 ? -1.0 : 1.0);
    const Scalars v0 = ps.v.row(0).transpose();
    smooth(ps, c.h_factor);
    for (Index i = 3; i < ps.size() - 3; ++i) {
      const double ratio = ps.v(0, i) / v0[i];
      EXPECT_NEAR(ratio, c.factor, 1e-14) << "h_factor " << c.h_factor << " particle " << i;
      EXPECT_LE(std::abs(ratio), c.bound);
    }
  }
}

TEST(StabilizerVelocitySmoothing, ReusedBuffersRepeatTheDamping) {
  // A second call on the same object (buffers reused at the same size) damps by 1/3 again.
  auto ps = test::lattice<1>(41, 1.0, 1.0);
  for (Index i = 0; i < ps.size(); ++i) ps.v(0, i) = (i % 2 ? -1.0 : 1.0);
  Tools<1> t;
  auto st = test::make<Stabilizer, 1>("velocity_smoothing", "h_factor = 1");
  test::after_step(*st, ps, *t.search, t.ctx);
  test::after_step(*st, ps, *t.search, t.ctx);
  for (Index i = 4; i < ps.size() - 4; ++i)
    EXPECT_NEAR(ps.v(0, i), (i % 2 ? -1.0 : 1.0) / 9.0, 1e-14) << i;
  // Rows: 2 neighbours (r < 2h' = 2) inside, 1 at either end, 2 calls.
  const auto stats = st->statistics();
  EXPECT_EQ(stats.at("velocity_smoothing_calls"), 2.0);
  EXPECT_DOUBLE_EQ(stats.at("velocity_smoothing_mean_neighbours"), 80.0 / 41.0);
  EXPECT_DOUBLE_EQ(stats.at("velocity_smoothing_max_velocity_change"), 2.0 / 3.0);
}

TEST(StabilizerVelocitySmoothing, DampsCheckerboard2D) {
  // v_x = (-1)^(kx + ky) on a 2D lattice, h = 1.3 dx: the interior amplitude is reduced by the
  // same factor everywhere, below 1/2 for h_factor = 1.
  const int per_axis = 20;
  auto ps = test::lattice<2>(per_axis, 1.0, 1.3);
  auto sign = [&](Index i) {
    return (test::lattice_index<2>(i, per_axis, 0) + test::lattice_index<2>(i, per_axis, 1)) % 2
               ? -1.0
               : 1.0;
  };
  for (Index i = 0; i < ps.size(); ++i) ps.v(0, i) = sign(i);
  smooth(ps, 1.0);
  double lo = INFINITY, hi = -INFINITY;
  for (Index i = 0; i < ps.size(); ++i) {
    if (!interior(ps, i, per_axis - 1.0, 2.6)) continue;
    EXPECT_EQ(ps.v(1, i), 0.0);
    lo = std::min(lo, ps.v(0, i) * sign(i));
    hi = std::max(hi, ps.v(0, i) * sign(i));
  }
  EXPECT_LT(hi - lo, 1e-14);
  EXPECT_LT(std::abs(hi), 0.5);
}

TEST(StabilizerVelocitySmoothing, IndependentOfParticleOrderAndThreads) {
  auto ps = test::lattice<2>(15, 0.1, 1.3, 0.3, true);
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (Index i = 0; i < ps.size(); ++i) ps.v.col(i) = Vec<2>(u(gen), u(gen));
  const Index n = ps.size();
  std::vector<Index> perm(static_cast<std::size_t>(n));
  std::iota(perm.begin(), perm.end(), Index(0));
  std::shuffle(perm.begin(), perm.end(), gen);
  Particles<2> q;  // q's particle k is ps's particle perm[k]
  q.resize(n);
  for (Index k = 0; k < n; ++k) {
    const Index i = perm[std::size_t(k)];
    q.x.col(k) = ps.x.col(i);
    q.v.col(k) = ps.v.col(i);
    q.m[k] = ps.m[i];
    q.rho[k] = ps.rho[i];
    q.h[k] = ps.h[i];
  }
  Particles<2> one = ps;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  smooth(one, 1.0);
  omp_set_num_threads(std::max(threads, 3));
  smooth(ps, 1.0);
  smooth(q, 1.0);
  omp_set_num_threads(threads);
  EXPECT_EQ(ps.v, one.v);  // bitwise: each particle's sum is formed by one thread, in row order
  for (Index k = 0; k < n; ++k)  // only the summation order differs: round-off
    EXPECT_LT((q.v.col(k) - ps.v.col(perm[std::size_t(k)])).norm(), 1e-15) << k;
}

TEST(StabilizerVelocitySmoothing, LargerHFactorDampsMore) {
  // A random field on a 2D lattice: the interior variance about the mean falls with h'.
  const int per_axis = 30;
  auto base = test::lattice<2>(per_axis, 1.0, 1.3);
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (Index i = 0; i < base.size(); ++i) base.v.col(i) = Vec<2>(u(gen), u(gen));
  auto variance = [&](const Particles<2>& ps) {
    Vec<2> mean = Vec<2>::Zero();
    double sum2 = 0;
    Index count = 0;
    for (int pass = 0; pass < 2; ++pass)
      for (Index i = 0; i < ps.size(); ++i) {
        if (!interior(ps, i, per_axis - 1.0, 4.0)) continue;
        if (pass == 0) {
          mean += ps.v.col(i);
          ++count;
        } else {
          sum2 += (ps.v.col(i) - mean / double(count)).squaredNorm();
        }
      }
    return sum2 / double(count);
  };
  double previous = variance(base);
  for (double h_factor : {0.5, 1.0, 1.5}) {
    auto ps = base;
    smooth(ps, h_factor);
    const double var = variance(ps);
    EXPECT_LT(var, previous) << "h_factor " << h_factor;
    previous = var;
  }
}

TEST(StabilizerVelocitySmoothing, ActsOnOwnedParticlesOnly) {
  // Ghosts [n_owned, size) are neighbours but keep their velocities.
  auto ps = test::lattice<1>(30, 1.0, 1.0);
  for (Index i = 0; i < ps.size(); ++i) ps.v(0, i) = (i % 2 ? -1.0 : 1.0);
  ps.n_owned = ps.size() - 5;
  smooth(ps, 1.0);
  for (Index i = ps.n_owned; i < ps.size(); ++i) EXPECT_EQ(ps.v(0, i), (i % 2 ? -1.0 : 1.0));
  const Index last = ps.n_owned - 1;  // its ghost neighbour counted: damped by 1/3 as inside
  EXPECT_NEAR(ps.v(0, last), (last % 2 ? -1.0 : 1.0) / 3.0, 1e-14);
}

// ---------------------------------------------------------------------------------------------
// initial_smoothing (Eq. 32)

/// Eq. 32 literally. The plugin evaluates it in an equivalent form (see initial_smoothing.cpp):
/// they agree to a few ulps, hence the 4e-15 tolerances below (values are O(1)).
double blend(double f_in, double f_out, double s) {
  return (f_in + f_out * std::exp(s)) / (1.0 + std::exp(s));
}

/// Expects `f` to throw an InputError whose message contains `what`.
template <class F>
void expect_input_error(F f, const std::string& what) {
  try {
    f();
    ADD_FAILURE() << "no InputError; expected one containing '" << what << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(StabilizerInitialSmoothing, TwoRegions1D) {
  // Left x in [-2, 0] spacing 0.01 (rho 1, u 2.5), right (0, 2] spacing 0.04 (rho 0.25, u 1.795):
  // d = 0.5 * 0.04 = 0.02.
  const double dl = 0.01, dr = 0.04, d = 0.02;
  Discontinuity<1> jump{[](const Vec<1>& y) { return y[0]; }, 1.0, 2.5, 0.25, 1.795, dl, dr};
  Particles<1> ps;
  ps.resize(201 + 50);
  for (Index i = 0; i < ps.size(); ++i) {
    const bool left = i <= 200;
    ps.x(0, i) = left ? -double(200 - i) * dl : double(i - 200) * dr;
    ps.rho[i] = left ? jump.rho_in : jump.rho_out;
    ps.u[i] = left ? jump.u_in : jump.u_out;
    ps.m[i] = ps.rho[i] * (left ? dl : dr);
    ps.v(0, i) = 0.1 * double(i);
    ps.h[i] = 1.3 * (left ? dl : dr);
  }
  const Particles<1> before = ps;
  std::vector<Discontinuity<1>> jumps{jump};
  StepContext<1> ctx;
  ctx.discontinuities = &jumps;
  auto st = test::make<Stabilizer, 1>("initial_smoothing");
  st->initialize(ps, ctx);

  EXPECT_EQ(ps.m, before.m);
  EXPECT_EQ(ps.v, before.v);
  for (Index i = 0; i < ps.size(); ++i) {
    const double x = ps.x(0, i);
    // Everywhere Eq. 32; beyond 30 d it differs from the side state by < e^-30 ~ 1e-13.
    EXPECT_NEAR(ps.rho[i], blend(1.0, 0.25, x / d), 4e-15) << x;
    EXPECT_NEAR(ps.u[i], blend(2.5, 1.795, x / d), 4e-15) << x;
    if (std::abs(x) >= 30 * d) {
      EXPECT_NEAR(ps.rho[i], before.rho[i], 1e-12) << x;
      EXPECT_NEAR(ps.u[i], before.u[i], 1e-12) << x;
    }
    if (i > 0) {  // monotone across the jump (x ascending), strictly so within 10 d
      EXPECT_LE(ps.rho[i], ps.rho[i - 1]) << x;
      EXPECT_LE(ps.u[i], ps.u[i - 1]) << x;
      if (std::abs(x) < 10 * d) {
        EXPECT_LT(ps.rho[i], ps.rho[i - 1]) << x;
        EXPECT_LT(ps.u[i], ps.u[i - 1]) << x;
      }
    }
  }
  // At the jump, the mean; one right spacing out (x = 2d), (f_in + f_out e^2) / (1 + e^2).
  EXPECT_DOUBLE_EQ(ps.rho[200], 0.625);
  EXPECT_DOUBLE_EQ(ps.u[200], 0.5 * (2.5 + 1.795));
  const double e2 = std::exp(2.0);
  EXPECT_NEAR(ps.rho[201], (1.0 + 0.25 * e2) / (1.0 + e2), 4e-15);
  EXPECT_GT(st->statistics().at("initial_smoothing_particles"), 0.0);

  // width = 2 doubles d: one right spacing out is x = d.
  Particles<1> wide = before;
  test::make<Stabilizer, 1>("initial_smoothing", "width = 2")->initialize(wide, ctx);
  EXPECT_NEAR(wide.rho[201], blend(1.0, 0.25, 1.0), 4e-15);
  EXPECT_GT(wide.rho[201], ps.rho[201]);
}

TEST(StabilizerInitialSmoothing, IsentropicOnOwnSpacing1D) {
  // The tube's states (ideal gas, gamma 1.4) on left spacing 0.01 and right 0.04, spacing = own
  // (Eq. I1: d = 0.005 on the left, 0.02 on the right, width 1) and isentropic = true (Eq. I2):
  // p is Eq. 32's blend, each particle stays on its own side's isentrope p / rho^gamma, and the
  // k-th particle on either side takes the same fraction of the other side's pressure.
  const double dl = 0.01, dr = 0.04, g = 1.4;
  Discontinuity<1> jump{[](const Vec<1>& y) { return y[0]; }, 1.0, 2.5, 0.25, 1.795, dl, dr};
  const double pl = (g - 1) * 1.0 * 2.5, pr = (g - 1) * 0.25 * 1.795;
  Particles<1> ps;
  ps.resize(200 + 50);
  for (Index i = 0; i < ps.size(); ++i) {
    const bool left = i < 200;  // centred layout: no particle on the jump
    ps.x(0, i) = left ? -(double(199 - i) + 0.5) * dl : (double(i - 200) + 0.5) * dr;
    ps.rho[i] = left ? jump.rho_in : jump.rho_out;
    ps.u[i] = left ? jump.u_in : jump.u_out;
    ps.p[i] = (g - 1) * ps.rho[i] * ps.u[i];
    ps.c[i] = std::sqrt(g * ps.p[i] / ps.rho[i]);
    ps.m[i] = ps.rho[i] * (left ? dl : dr);
    ps.v(0, i) = 0.1 * double(i);
  }
  const Particles<1> before = ps;
  std::vector<Discontinuity<1>> jumps{jump};
  StepContext<1> ctx;
  ctx.discontinuities = &jumps;
  test::make<Stabilizer, 1>("initial_smoothing", "width = 1\nspacing = own\nisentropic = true")
      ->initialize(ps, ctx);
  EXPECT_EQ(ps.m, before.m);
  EXPECT_EQ(ps.v, before.v);
  std::vector<double> far(ps.size());  // the fraction of the far side's p each particle took
  for (Index i = 0; i < ps.size(); ++i) {
    const double x = ps.x(0, i), p = (g - 1) * ps.rho[i] * ps.u[i];
    const bool left = x < 0;
    EXPECT_NEAR(p, blend(pl, pr, x / (left ? 0.5 * dl : 0.5 * dr)), 1e-14) << x;
    const double entropy = p / std::pow(ps.rho[i], g);
    const double own = left ? pl / std::pow(1.0, g) : pr / std::pow(0.25, g);
    EXPECT_NEAR(entropy / own, 1.0, 1e-13) << x;
    far[std::size_t(i)] = left ? (pl - p) / (pl - pr) : (p - pr) / (pl - pr);
  }
  for (int k = 0; k < 50; ++k)
    EXPECT_NEAR(far[std::size_t(199 - k)], far[std::size_t(200 + k)], 1e-14) << k;
  EXPECT_NEAR(far[199], 1.0 / (1.0 + std::exp(1.0)), 1e-14);  // half a spacing out: x/d = 1
  EXPECT_LT(ps.rho[199], 1.0);                                // the left side expands
  EXPECT_GT(ps.rho[200], 0.25);                               // the right is compressed

  // Without the isentrope, Eq. 32 on rho and u at the same d: the blended particles' entropy
  // is not their side's (what isentropic = true avoids).
  Particles<1> plain = before;
  test::make<Stabilizer, 1>("initial_smoothing", "width = 1\nspacing = own")
      ->initialize(plain, ctx);
  EXPECT_NEAR(plain.rho[200], blend(1.0, 0.25, 1.0), 4e-15);
  EXPECT_GT(
      std::abs((g - 1) * plain.u[200] * std::pow(plain.rho[200], 1 - g) / (pr / std::pow(0.25, g)) -
               1),
      0.05);

  // A state without pressure has no gamma to follow: an input error naming the way out.
  Particles<1> cold = before;
  cold.p.setZero();
  expect_input_error(
      [&] {
        test::make<Stabilizer, 1>("initial_smoothing", "isentropic = true")->initialize(cold, ctx);
      },
      "use isentropic = false");
}

TEST(StabilizerInitialSmoothing, NearestOfSeveralDiscontinuities1D) {
  // Three regions: rho 1 | 0.25 | 0.5 with jumps at x = 0 and x = 1, spacing 0.01 (d = 0.005).
  const double s = 0.01;
  std::vector<Discontinuity<1>> jumps{
      {[](const Vec<1>& y) { return y[0]; }, 1.0, 3.0, 0.25, 2.0, s, s},
      {[](const Vec<1>& y) { return y[0] - 1.0; }, 0.25, 2.0, 0.5, 1.0, s, s}};
  Particles<1> ps;
  ps.resize(301);
  for (Index i = 0; i < ps.size(); ++i) {
    const double x = -1.0 + double(i) * s;
    ps.x(0, i) = x;
    const int region = i < 100 ? 0 : i < 200 ? 1 : 2;  // at the jumps: the inner state
    ps.rho[i] = region == 0 ? 1.0 : region == 1 ? 0.25 : 0.5;
    ps.u[i] = region == 0 ? 3.0 : region == 1 ? 2.0 : 1.0;
    ps.m[i] = ps.rho[i] * s;
  }
  StepContext<1> ctx;
  ctx.discontinuities = &jumps;
  const Particles<1> before = ps;
  test::make<Stabilizer, 1>("initial_smoothing")->initialize(ps, ctx);
  EXPECT_NEAR(ps.rho[100], 0.625, 1e-13);  // x = 0 (-1 + 100 * 0.01 up to round-off)
  EXPECT_NEAR(ps.u[100], 2.5, 1e-13);
  EXPECT_NEAR(ps.rho[200], 0.375, 1e-13);  // x = 1 (-1 + 200 * 0.01 up to round-off)
  EXPECT_NEAR(ps.u[200], 1.5, 1e-13);
  EXPECT_NEAR(ps.rho[150], 0.25, 1e-12);  // midway, 50 d from both
  for (Index i : {0, 60, 140, 160, 240, 300}) {
    EXPECT_NEAR(ps.rho[i], before.rho[i], 1e-12) << i;
    EXPECT_NEAR(ps.u[i], before.u[i], 1e-12) << i;
  }
  EXPECT_GT(ps.rho[199], 0.25);  // region 1 side of the second jump rises towards 0.5
  EXPECT_LT(ps.rho[199], 0.375);
}

TEST(StabilizerInitialSmoothing, CircularDiscontinuity2D) {
  // Lattice of spacing 1/64 on [-1, 1]^2, a circle R = 0.5 (32 spacings): d = 1/128.
  const int per_axis = 129;
  const double s = 1.0 / 64, R = 0.5, d = 0.5 * s;
  Discontinuity<2> circle{
      [R](const Vec<2>& y) { return y.norm() - R; }, 1.0, 2.5, 0.125, 2.0, s, s};
  auto ps = test::lattice<2>(per_axis, s, 1.3);
  for (Index i = 0; i < ps.size(); ++i) {
    ps.x.col(i) -= Vec<2>(1.0, 1.0);
    const bool inside = ps.x.col(i).norm() <= R;
    ps.rho[i] = inside ? 1.0 : 0.125;
    ps.u[i] = inside ? 2.5 : 2.0;
    ps.m[i] = ps.rho[i] * s * s;
  }
  const Particles<2> before = ps;
  std::vector<Discontinuity<2>> jumps{circle};
  StepContext<2> ctx;
  ctx.discontinuities = &jumps;
  test::make<Stabilizer, 2>("initial_smoothing")->initialize(ps, ctx);

  std::vector<Index> by_radius(std::size_t(ps.size()));
  std::iota(by_radius.begin(), by_radius.end(), Index(0));
  std::stable_sort(by_radius.begin(), by_radius.end(),
                   [&](Index a, Index b) { return ps.x.col(a).norm() < ps.x.col(b).norm(); });
  for (std::size_t k = 0; k < by_radius.size(); ++k) {
    const Index i = by_radius[k];
    const double x = ps.x.col(i).norm() - R;
    EXPECT_NEAR(ps.rho[i], blend(1.0, 0.125, x / d), 4e-15) << i;
    EXPECT_NEAR(ps.u[i], blend(2.5, 2.0, x / d), 4e-15) << i;
    if (std::abs(x) >= 30 * d) {
      EXPECT_NEAR(ps.rho[i], before.rho[i], 1e-12) << i;
      EXPECT_NEAR(ps.u[i], before.u[i], 1e-12) << i;
    }
    if (k > 0) {
      EXPECT_LE(ps.rho[i], ps.rho[by_radius[k - 1]]) << i;  // monotone in radius
    }
  }
  const Index on_circle = 64 + 96 * 129;  // (0, 0.5): lattice point (64, 96)
  EXPECT_DOUBLE_EQ(ps.x(1, on_circle), 0.5);
  EXPECT_DOUBLE_EQ(ps.rho[on_circle], 0.5625);
  EXPECT_DOUBLE_EQ(ps.u[on_circle], 2.25);
  EXPECT_EQ(ps.m, before.m);
}

TEST(StabilizerInitialSmoothing, ErrorWithoutDiscontinuity) {
  auto ps = test::lattice<1>(10, 0.1, 1.3);
  auto st = test::make<Stabilizer, 1>("initial_smoothing");
  StepContext<1> ctx;  // discontinuities == nullptr
  expect_input_error([&] { st->initialize(ps, ctx); }, "the scene poses no initial discontinuity");
  std::vector<Discontinuity<1>> none;
  ctx.discontinuities = &none;
  expect_input_error([&] { st->initialize(ps, ctx); }, "the scene poses no initial discontinuity");
  std::vector<Discontinuity<1>> no_spacing{{[](const Vec<1>& y) { return y[0]; }, 1, 1, 2, 2}};
  ctx.discontinuities = &no_spacing;
  expect_input_error([&] { st->initialize(ps, ctx); }, "has no particle spacing");
}

// ---------------------------------------------------------------------------------------------
// artificial_viscosity (Eq. 28-29)

struct ViscosityCase {
  Particles<2> ps;
  NeighbourStore<2> nb;
  Rates<2> out;

  explicit ViscosityCase(Particles<2> p) : ps(std::move(p)) {}

  void evaluate(const std::string& params = "") {
    Tools<2> t;
    build_rows(*t.search, ps.x, ps.h, t.kernel->support(), ps.size(), nb);
    nb.compute_pairs(ps.x, ps.h, *t.kernel, PairData::gradients);
    out.resize(ps.size());
    test::make<Stabilizer, 2>("artificial_viscosity", params)->add_rates(ps, nb, out, t.ctx);
  }
};

TEST(StabilizerArtificialViscosity, ZeroForRecedingPairs) {
  // Uniform expansion v = 0.5 x: v_ij . x_ij = 0.5 |x_ij|^2 > 0 for every pair.
  ViscosityCase c(test::lattice<2>(10, 0.1, 1.3, 0.3, true));
  c.ps.v = 0.5 * c.ps.x;
  c.evaluate();
  EXPECT_GT(c.nb.entries(), 0);
  EXPECT_EQ(c.out.dv.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(c.out.du.cwiseAbs().maxCoeff(), 0.0);
}

TEST(StabilizerArtificialViscosity, HeatsApproachingPairs) {
  // Uniform compression v = -0.5 x: every particle with neighbours is heated.
  ViscosityCase c(test::lattice<2>(10, 0.1, 1.3, 0.3, true));
  c.ps.v = -0.5 * c.ps.x;
  c.evaluate();
  for (Index i = 0; i < c.ps.size(); ++i) EXPECT_GT(c.out.du[i], 0.0) << i;

  // Two particles head-on: Eq. 28-29 by hand (alpha = beta = 1, eta^2 = 0.01, c = rho = 1).
  Particles<2> two;
  two.resize(2);
  two.x << 0.0, 0.1, 0.0, 0.0;
  two.v << 1.0, -1.0, 0.0, 0.0;
  two.m.setConstant(0.01);
  two.rho.setConstant(1.0);
  two.c.setConstant(1.0);
  two.h.setConstant(0.1);
  ViscosityCase p(two);
  p.evaluate();
  const double h = 0.1, r = 0.1, vx = -0.2;  // v_01 . x_01 = 2 * (-0.1)
  const double phi = h * vx / (r * r + 0.01 * h * h);
  const double pi01 = -phi + phi * phi;
  const double g = test::make<Kernel, 2>("cubic_spline")->dwdr(r, h) * (-1.0);  // x_01 / r = -1
  EXPECT_NEAR(p.out.dv(0, 0), -0.01 * pi01 * g, 1e-12);
  EXPECT_LT(p.out.dv(0, 0), 0.0);  // particle 0 (moving +x) decelerates
  EXPECT_NEAR(p.out.dv(0, 1), -p.out.dv(0, 0), 1e-12);
  EXPECT_NEAR(p.out.du[0], 0.5 * 0.01 * pi01 * 2.0 * g, 1e-12);
  EXPECT_GT(p.out.du[0], 0.0);
  EXPECT_DOUBLE_EQ(p.out.du[0], p.out.du[1]);
}

TEST(StabilizerArtificialViscosity, ConservesMomentumAndEnergy2D) {
  // Random layout, masses, sound speeds and velocities. Pi_ij is symmetric and grad_i W_ij
  // antisymmetric, so sum_i m_i dv_i = 0 and sum_i m_i (v_i . dv_i + du_i) = 0 up to round-off,
  // measured against the sum of the magnitudes of the terms.
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> u(0, 1);
  Particles<2> ps;
  ps.resize(400);
  for (Index i = 0; i < ps.size(); ++i) {
    ps.x.col(i) = Vec<2>(u(gen), u(gen));
    ps.v.col(i) = Vec<2>(u(gen) - 0.5, u(gen) - 0.5);
    ps.rho[i] = 0.5 + u(gen);
    ps.m[i] = ps.rho[i] * 0.0025 * (0.8 + 0.4 * u(gen));
    ps.c[i] = 0.5 + u(gen);
    ps.h[i] = 0.05 * (1.0 + 0.5 * u(gen));
  }
  ViscosityCase c(ps);
  c.evaluate("alpha = 1\nbeta = 2");
  Vec<2> momentum = Vec<2>::Zero();
  double momentum_scale = 0, energy = 0, energy_scale = 0;
  for (Index i = 0; i < ps.size(); ++i) {
    momentum += ps.m[i] * c.out.dv.col(i);
    momentum_scale += ps.m[i] * c.out.dv.col(i).norm();
    const double de = ps.m[i] * (ps.v.col(i).dot(c.out.dv.col(i)) + c.out.du[i]);
    energy += de;
    energy_scale +=
        std::abs(ps.m[i] * ps.v.col(i).dot(c.out.dv.col(i))) + std::abs(ps.m[i] * c.out.du[i]);
  }
  EXPECT_GT(momentum_scale, 0.0);
  EXPECT_LT(momentum.norm(), 1e-14 * momentum_scale);
  EXPECT_LT(std::abs(energy), 1e-14 * energy_scale);
}

// ---------------------------------------------------------------------------------------------
// density_summation (METHOD.md section 8.6, Eq. D1-D2)

/// The kernel sum S_i of Eq. D1 over every pair within the support, formed here with the kernel
/// itself (h_ij = (h_i + h_j) / 2, the self term with h_i).
template <int Dim>
std::vector<double> kernel_sums(const Particles<Dim>& ps, const Kernel<Dim>& kernel) {
  std::vector<double> s(std::size_t(ps.size()));
  for (Index i = 0; i < ps.size(); ++i) {
    double sum = ps.m[i] * kernel.w(0.0, ps.h[i]);
    for (Index j = 0; j < ps.size(); ++j) {
      const double r = (ps.x.col(i) - ps.x.col(j)).norm();
      const double hij = 0.5 * (ps.h[i] + ps.h[j]);
      if (j != i && r < kernel.support() * hij) sum += ps.m[j] * kernel.w(r, hij);
    }
    s[std::size_t(i)] = sum;
  }
  return s;
}

/// Moves every particle by `f(x)` (the same smoothing lengths).
template <int Dim, class F>
void displace(Particles<Dim>& ps, F f) {
  for (Index i = 0; i < ps.size(); ++i) ps.x.col(i) = f(Vec<Dim>(ps.x.col(i)));
}

// Eq. D1-D2 on a random gas: the first call calibrates k_i = rho_i / S_i and leaves rho; after
// the particles move, rho_i = k_i S_i, against the sums formed here by brute force. Only the
// summation order differs: round-off, 1e-13 of the density. u and v are kept.
template <int Dim>
void check_direct_sum() {
  auto ps = test::random_gas<Dim>(Dim == 1 ? 60 : 200, 3);
  const Tools<Dim> t;
  auto st = test::make<Stabilizer, Dim>("density_summation");
  st->initialize(ps, t.ctx);
  const Particles<Dim> start = ps;
  const std::vector<double> s0 = kernel_sums(ps, *t.kernel);
  test::after_step(*st, ps, *t.search, t.ctx);
  for (Index i = 0; i < ps.size(); ++i) {
    EXPECT_NEAR(ps.rho[i], start.rho[i], 1e-15 * start.rho[i]) << i;
    EXPECT_NEAR(ps.fields.at("density_summation_k")[i], start.rho[i] / s0[std::size_t(i)],
                1e-13 * start.rho[i] / s0[std::size_t(i)])
        << i;
  }
  displace(ps, [](const Vec<Dim>& x) {  // a smooth, non-uniform squeeze
    Vec<Dim> y = x;
    y[0] = x[0] + 0.05 * std::sin(3 * x[0]);
    return y;
  });
  const Particles<Dim> moved = ps;
  const std::vector<double> s1 = kernel_sums(ps, *t.kernel);
  test::after_step(*st, ps, *t.search, t.ctx);
  for (Index i = 0; i < ps.size(); ++i) {
    const double expected = start.rho[i] / s0[std::size_t(i)] * s1[std::size_t(i)];
    EXPECT_NEAR(ps.rho[i], expected, 1e-13 * expected) << i;
    EXPECT_EQ(ps.u[i], moved.u[i]) << i;  // u is kept: the internal energy m u does not change
    EXPECT_EQ(ps.v.col(i), moved.v.col(i)) << i;
  }
}
TEST(StabilizerDensitySummation, IsTheCalibratedKernelSum1D) {
  check_direct_sum<1>();
}
TEST(StabilizerDensitySummation, IsTheCalibratedKernelSum2D) {
  check_direct_sum<2>();
}

// A uniform compression by s (positions and smoothing lengths scaled, as h follows the density
// in a run) multiplies every kernel sum by s^-Dim exactly, the particles at the free edges too:
// the density is then rho / s^Dim whatever the density field said (set wrong here, as the
// continuity equation leaves it behind a strong shock), to round-off (1e-13).
template <int Dim>
void check_compression() {
  const int per_axis = Dim == 1 ? 41 : 15;
  auto ps = test::lattice<Dim>(per_axis, 0.1, 1.3, 0.2, true);
  const Tools<Dim> t;
  auto st = test::make<Stabilizer, Dim>("density_summation");
  st->initialize(ps, t.ctx);
  test::after_step(*st, ps, *t.search, t.ctx);  // calibrates
  const Particles<Dim> start = ps;
  const double s = 0.8, scale = std::pow(s, -Dim);
  displace(ps, [s](const Vec<Dim>& x) { return Vec<Dim>(s * x); });
  ps.h *= s;
  for (Index i = 0; i < ps.size(); ++i) ps.rho[i] = 2.5;
  test::after_step(*st, ps, *t.search, t.ctx);
  for (Index i = 0; i < ps.size(); ++i)
    EXPECT_NEAR(ps.rho[i], start.rho[i] * scale, 1e-13 * start.rho[i] * scale) << i;
}
TEST(StabilizerDensitySummation, FollowsAUniformCompression1D) {
  check_compression<1>();
}
TEST(StabilizerDensitySummation, FollowsAUniformCompression2D) {
  check_compression<2>();
}

// every = 3: the first summation (the calibration) is at the third call, the next at the sixth,
// which alone changes the density; the statistics count both.
TEST(StabilizerDensitySummation, EveryNthStep) {
  auto ps = test::lattice<1>(21, 0.1, 1.3, 0.0, false);
  Tools<1> t;
  auto st = test::make<Stabilizer, 1>("density_summation", "every = 3");
  st->initialize(ps, t.ctx);
  const Particles<1> before = ps;
  for (int k = 0; k < 5; ++k) {
    for (Index i = 0; i < ps.size(); ++i) ps.rho[i] = 2.5;
    test::after_step(*st, ps, *t.search, t.ctx);
    if (k == 2) {  // the calibration: k_i = 2.5 / S_i, rho kept
      for (Index i = 0; i < ps.size(); ++i) EXPECT_NEAR(ps.rho[i], 2.5, 1e-15) << i;
    } else {
      for (Index i = 0; i < ps.size(); ++i) EXPECT_EQ(ps.rho[i], 2.5) << i;
    }
  }
  for (Index i = 0; i < ps.size(); ++i) ps.rho[i] = 1.0;  // the field drifted; the layout did not
  test::after_step(*st, ps, *t.search, t.ctx);
  double largest = 0;
  for (Index i = 0; i < ps.size(); ++i) {
    EXPECT_NEAR(ps.rho[i], 2.5, 1e-14) << i;
    largest = std::max(largest, std::abs(ps.rho[i] - 1));
  }
  const auto stats = st->statistics();
  EXPECT_EQ(stats.at("density_summation_calls"), 2.0);
  EXPECT_EQ(stats.at("density_summation_max_relative_change"), largest);
  EXPECT_EQ(ps.x, before.x);
}

// start = 3 (Eq. D3): the first two calls change nothing while the particles move (the
// continuity equation's density, here a field the summation would not give, stays bitwise); the
// third calibrates k_i on the layout it finds, not on the initial one: a uniform compression by
// s after it gives rho_start / s^Dim, against the direct sums (round-off, 1e-13), where the
// default start calibrated on the initial layout gives another density. u is kept at every
// call, so the internal energy sum m u is the same bits.
TEST(StabilizerDensitySummation, CalibratesAtTheStartStep) {
  auto ps = test::random_gas<1>(60, 5);
  const Tools<1> t;
  auto late = test::make<Stabilizer, 1>("density_summation", "start = 3");
  auto first = test::make<Stabilizer, 1>("density_summation");
  late->initialize(ps, t.ctx);
  auto other = ps;
  first->initialize(other, t.ctx);
  test::after_step(*first, other, *t.search, t.ctx);  // calibrated on the initial layout
  const auto squeeze = [](const Vec<1>& x) {
    return Vec<1>(x + 0.04 * Vec<1>(std::sin(5 * x[0])));
  };
  for (int k = 0; k < 2; ++k) {
    displace(ps, squeeze);
    const Particles<1> before = ps;
    test::after_step(*late, ps, *t.search, t.ctx);
    EXPECT_EQ(ps.rho, before.rho) << k;
    EXPECT_EQ(ps.u, before.u) << k;
  }
  const std::vector<double> s_start = kernel_sums(ps, *t.kernel);
  const Particles<1> at_start = ps;
  test::after_step(*late, ps, *t.search, t.ctx);  // calibrates: k_i = rho_i / S_i, rho kept
  for (Index i = 0; i < ps.size(); ++i)
    EXPECT_NEAR(ps.fields.at("density_summation_k")[i], at_start.rho[i] / s_start[std::size_t(i)],
                1e-13 * at_start.rho[i] / s_start[std::size_t(i)])
        << i;
  const double s = 0.8;
  displace(ps, [s](const Vec<1>& x) { return Vec<1>(s * x); });
  ps.h *= s;
  displace(other, [&](const Vec<1>& x) { return Vec<1>(s * squeeze(squeeze(x))); });
  other.h *= s;
  test::after_step(*late, ps, *t.search, t.ctx);
  test::after_step(*first, other, *t.search, t.ctx);
  double apart = 0;
  for (Index i = 0; i < ps.size(); ++i) {
    EXPECT_NEAR(ps.rho[i], at_start.rho[i] / s, 1e-13 * at_start.rho[i] / s) << i;
    EXPECT_EQ(ps.u[i], at_start.u[i]) << i;
    apart = std::max(apart, std::abs(other.rho[i] / ps.rho[i] - 1));
  }
  EXPECT_GT(apart, 1e-3);  // the default's k_i, made on the initial layout, gives another field
}

}  // namespace
}  // namespace cspm
