// Tests of the radial Euler reference solver (cspm/exact/radial_euler.hpp): the planar limit
// against the exact Riemann solution, grid convergence, the geometric source balance, conservation,
// the cylindrical explosion of METHOD.md sec. 7.5 (shock radius at 0.3 s and 0.5 s), and the
// spherical one of the 3D deck (self-convergence).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>
#include <vector>

#include "cspm/exact/radial_euler.hpp"
#include "cspm/exact/riemann.hpp"

namespace {

using cspm::exact::GasState;
using cspm::exact::RadialProblem;
using cspm::exact::RadialProfile;
using cspm::exact::RiemannSolver;
using cspm::exact::sample;
using cspm::exact::shock_radius;
using cspm::exact::solve_radial;

constexpr double kGamma = 1.4;
constexpr double kPAmbient = 0.1795;

// The tube of METHOD.md sec. 7 as a planar problem on [0, 1.2], discontinuity at 0.6.
RadialProblem planar_tube(int cells) {
  RadialProblem pb;
  pb.geometry = 0;
  pb.r_max = 1.2;
  pb.r0 = 0.6;
  pb.cells = cells;
  return pb;
}

// Mean absolute density error (the L1 norm divided by the domain length) against the exact
// Riemann solution centred at x0.
double l1_density_error(const RadialProfile& prof, const RiemannSolver& exact, double x0) {
  double sum = 0.0;
  for (size_t i = 0; i < prof.r.size(); ++i) {
    sum += std::abs(prof.rho[i] - exact.sample((prof.r[i] - x0) / prof.t).rho);
  }
  return sum / static_cast<double>(prof.r.size());
}

// Cell faces from the (uniform) cell centres.
double face_below(const RadialProfile& prof, size_t i) {
  const double dr = prof.r[1] - prof.r[0];
  return prof.r[i] - 0.5 * dr;
}

// Total mass and energy per radian^a: sum over cells of (rho, E) times the exact cell volume
// (r_hi^(a+1) - r_lo^(a+1))/(a+1), i.e. the annulus area / (2 pi) for a = 1.
std::pair<double, double> totals(const RadialProfile& prof, int geometry) {
  const double dr = prof.r[1] - prof.r[0];
  double mass = 0.0, energy = 0.0;
  for (size_t i = 0; i < prof.r.size(); ++i) {
    const double lo = face_below(prof, i), hi = lo + dr;
    const double vol = (std::pow(hi, geometry + 1) - std::pow(lo, geometry + 1)) / (geometry + 1);
    mass += prof.rho[i] * vol;
    energy += (prof.p[i] / (kGamma - 1.0) + 0.5 * prof.rho[i] * prof.v[i] * prof.v[i]) * vol;
  }
  return {mass, energy};
}

TEST(RadialEuler, PlanarLimitMatchesExactRiemannSolution) {
  const RadialProblem pb = planar_tube(4000);
  const double t = 0.2;
  const RadialProfile prof = solve_radial(pb, {t}).front();
  const RiemannSolver exact(pb.inner, pb.outer, kGamma);
  const double dr = pb.r_max / pb.cells;

  // Measured 1.4e-4 (MUSCL-Hancock); a first-order Godunov scheme gives 1.1e-3 here, so 4e-4
  // checks second-order behaviour with a factor ~3 margin. The error is dominated by the smeared
  // contact and shock (a few cells each), not by the smooth parts.
  const double err = l1_density_error(prof, exact, pb.r0);
  std::printf("planar tube, 4000 cells, t = 0.2: mean |rho - rho_exact| = %.3e\n", err);
  EXPECT_LT(err, 4e-4);

  // Shock position: conservation puts the smeared shock across the exact position; the half-jump
  // crossing is within 2 cells (measured: 0.1 cell).
  const double xs_exact = pb.r0 + exact.right_shock_speed() * t;
  const double xs = shock_radius(prof, pb.outer.p);
  std::printf("planar tube: shock at %.6f (exact %.6f, dr = %.1e)\n", xs, xs_exact, dr);
  EXPECT_NEAR(xs, xs_exact, 2.0 * dr);

  // Star-region plateau between the contact and the shock (0.3 of the way from u* t to the shock
  // front is well away from both smeared discontinuities): p and v to 1e-3 relative.
  const double x_star =
      pb.r0 + t * (exact.star().v + 0.5 * (exact.right_shock_speed() - exact.star().v));
  const GasState s = sample(prof, x_star);
  EXPECT_NEAR(s.p, exact.star().p, 1e-3 * exact.star().p);
  EXPECT_NEAR(s.v, exact.star().v, 1e-3 * exact.star().v);
  EXPECT_NEAR(s.rho, exact.star().rho_right, 1e-3 * exact.star().rho_right);
}

TEST(RadialEuler, PlanarGridConvergence) {
  const double t = 0.2;
  const RiemannSolver exact(planar_tube(1).inner, planar_tube(1).outer, kGamma);
  const double e1 = l1_density_error(solve_radial(planar_tube(1000), {t}).front(), exact, 0.6);
  const double e4 = l1_density_error(solve_radial(planar_tube(4000), {t}).front(), exact, 0.6);
  const double order = std::log2(e1 / e4) / 2.0;
  std::printf("planar tube: L1 %.3e (1000 cells), %.3e (4000 cells), order %.2f\n", e1, e4, order);
  // With discontinuities the L1 order is limited to about 1 (shocks: 1, contacts: < 1); measured
  // 0.94. 0.6 leaves room while still excluding a non-converging or badly diffusive scheme.
  EXPECT_GT(order, 0.6);
}

TEST(RadialEuler, StateAtRestStaysAtRest) {
  for (int geometry : {1, 2}) {
    // (a) A uniform state at rest: nothing may move.
    RadialProblem pb;
    pb.geometry = geometry;
    pb.cells = 250;
    pb.inner = pb.outer = {0.7, 0.0, 2.3};
    for (const RadialProfile& prof : solve_radial(pb, {0.5, 2.0})) {
      for (size_t i = 0; i < prof.r.size(); ++i) {
        ASSERT_EQ(prof.v[i], 0.0) << "geometry " << geometry << " cell " << i;
        ASSERT_EQ(prof.p[i], 2.3) << "geometry " << geometry << " cell " << i;
        ASSERT_EQ(prof.rho[i], 0.7) << "geometry " << geometry << " cell " << i;
      }
    }
    // (b) A stationary contact (uniform pressure, density jump at r0 = 0.6, on a cell face for
    // 250 cells on [0, 1.5]): an exact steady solution. The cells around the contact are really
    // computed (non-zero density slopes), so this exercises the balance of the flux difference
    // against the geometric source p (A+ - A-), which the solver writes as A+ (F+ - p) - A- (F- -
    // p) with HLLC's momentum flux exactly p here: exact, not just round-off.
    pb.inner = {1.0, 0.0, 1.0};
    pb.outer = {0.25, 0.0, 1.0};
    const RadialProfile prof = solve_radial(pb, {1.0}).front();
    for (size_t i = 0; i < prof.r.size(); ++i) {
      ASSERT_EQ(prof.v[i], 0.0) << "geometry " << geometry << " cell " << i;
      ASSERT_EQ(prof.p[i], 1.0) << "geometry " << geometry << " cell " << i;
      ASSERT_EQ(prof.rho[i], prof.r[i] < pb.r0 ? 1.0 : 0.25) << "geometry " << geometry;
    }
  }
}

TEST(RadialEuler, ConservesMassAndEnergyWithReflectiveWalls) {
  for (int geometry : {0, 1, 2}) {
    RadialProblem pb;
    pb.geometry = geometry;
    pb.cells = 500;
    pb.r0 = 0.6007;  // not on a cell face: the straddling cell gets a volume-weighted mixture
    // t = 1.5: the shock has reflected from the outer wall (~0.65 s) and the waves from the axis.
    const std::vector<RadialProfile> profs = solve_radial(pb, {0.0, 1.5});
    const auto [m0, e0] = totals(profs[0], geometry);
    const auto [m1, e1] = totals(profs[1], geometry);
    // Initial mass from the problem: the disk and the ring, exactly.
    const double a1 = geometry + 1.0;
    const double m_exact = (pb.inner.rho * std::pow(pb.r0, a1) +
                            pb.outer.rho * (std::pow(pb.r_max, a1) - std::pow(pb.r0, a1))) /
                           a1;
    std::printf("geometry %d: mass %.15f -> %.15f, energy %.15f -> %.15f\n", geometry, m0, m1, e0,
                e1);
    // Round-off: ~1000 steps, each a telescoping sum of 500 face fluxes (zero flux through the
    // walls); the sums above add their own ~1e-16 relative. 1e-12 relative is generous.
    EXPECT_NEAR(m0, m_exact, 1e-12 * m_exact);
    EXPECT_NEAR(m1, m0, 1e-12 * m0) << "geometry " << geometry;
    EXPECT_NEAR(e1, e0, 1e-12 * e0) << "geometry " << geometry;
  }
}

TEST(RadialEuler, CylindricalExplosionShockRadius) {
  const RadialProblem pb;  // METHOD.md sec. 7.5 defaults: r0 = 0.6, r_max = 1.5, 4000 cells
  ASSERT_EQ(pb.geometry, 1);
  const std::vector<RadialProfile> profs = solve_radial(pb, {0.5, 0.3});  // returned sorted
  ASSERT_EQ(profs.size(), 2u);
  ASSERT_EQ(profs[0].t, 0.3);
  ASSERT_EQ(profs[1].t, 0.5);
  const double rs03 = shock_radius(profs[0], kPAmbient);
  const double rs05 = shock_radius(profs[1], kPAmbient);
  std::printf("cylindrical explosion, 4000 cells: shock radius %.4f m at 0.3 s, %.4f m at 0.5 s\n",
              rs03, rs05);
  for (const RadialProfile& prof : profs) {
    for (double r : {0.0, 0.3, 0.6, 0.9}) {
      const GasState s = sample(prof, r);
      std::printf("  t = %.1f s  r = %.1f m: p = %.5f  rho = %.5f  v = %.5f\n", prof.t, r, s.p,
                  s.rho, s.v);
    }
  }
  // The user's issue quotes r ~ 1.31 m at 0.5 s (read off a plot); 0.03 m is about one particle
  // spacing of the 2D run (~0.031 m). Measured: 1.3026.
  EXPECT_NEAR(rs05, 1.31, 0.03);
  // Physical bounds: the cylindrical shock is slower than the planar one (divergence weakens it)
  // and faster than sound in the ambient gas.
  const RiemannSolver planar(pb.inner, pb.outer, kGamma);
  const double c0 = std::sqrt(kGamma * pb.outer.p / pb.outer.rho);
  for (const RadialProfile& prof : profs) {
    const double rs = shock_radius(prof, kPAmbient);
    EXPECT_LT(rs, pb.r0 + planar.right_shock_speed() * prof.t);
    EXPECT_GT(rs, pb.r0 + c0 * prof.t);
  }
  // The rarefaction head travels inward at the inner sound speed (1.183 m/s) and reaches the axis
  // only at 0.507 s: the centre is still (to the numerical smearing of the head) undisturbed.
  EXPECT_NEAR(sample(profs[1], 0.0).p, 1.0, 1e-3);
  // Resolution: the radius at 2000 cells agrees to within 2 cells of the coarse grid (measured:
  // 1e-4 m = 0.15 cell).
  const RadialProblem coarse = [&] {
    RadialProblem c = pb;
    c.cells = 2000;
    return c;
  }();
  const RadialProfile prof2 = solve_radial(coarse, {0.5}).front();
  EXPECT_NEAR(shock_radius(prof2, kPAmbient), rs05, 2.0 * coarse.r_max / coarse.cells);
}

// The shock_radius postprocessor solves the reference on 32 cells per particle spacing: 1549
// cells for the 2D decks (spacing 0.031 m). Its own error there must be small beside the
// particles' (mean relative p error along x 2-6.4 % at 0.1-0.5 s, shock radius 0.7-1 spacing
// behind): at most 1/20 of them, against 4 times the cells (the error is first order at the
// shock, so the finer grid is a fair stand-in for the converged one; measured against 16 000
// cells: 7.9e-4 and 1.4e-4 m).
TEST(RadialEuler, CylindricalReferenceAtTheProbesResolution) {
  const std::vector<double> times = {0.1, 0.2, 0.3, 0.4, 0.5};
  const double spacing = 0.031;
  RadialProblem pb;
  pb.cells = int(std::ceil(32 * pb.r_max / spacing));
  ASSERT_EQ(pb.cells, 1549);
  const std::vector<RadialProfile> probe = solve_radial(pb, times);
  pb.cells *= 4;
  const std::vector<RadialProfile> fine = solve_radial(pb, times);
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double rs = shock_radius(fine[k], kPAmbient);
    double sum = 0;
    int n = 0;
    for (double r = 0.005; r < pb.r_max; r += 0.005) {
      if (std::abs(r - rs) < 0.12) continue;  // the probe skips 3 h = 0.12 m about the shock
      const double pf = sample(fine[k], r).p;
      sum += std::abs(sample(probe[k], r).p - pf) / pf;
      ++n;
    }
    const double dr = std::abs(shock_radius(probe[k], kPAmbient) - rs);
    std::printf("t = %.1f s: 1549 against 6196 cells: mean rel p diff %.2e, shock radius %.2e m\n",
                times[k], sum / n, dr);
    EXPECT_LT(sum / n, 0.02 / 20) << "t = " << times[k];
    EXPECT_LT(dr, 0.7 * spacing / 20) << "t = " << times[k];
  }
}

// The spherical explosion (the 3D deck, share/decks/explosion_3d_free.ini) has no independent
// reference: the solver is checked against its own convergence (grids of 1000 to 8000 cells) and
// against the bounds that the planar and cylindrical problems put on it.
TEST(RadialEuler, SphericalExplosionConverges) {
  const std::vector<double> times = {0.2, 0.4};
  const auto solve = [&](int geometry, int cells) {
    RadialProblem pb;  // r0 = 0.6, r_max = 1.5, the tube's states
    pb.geometry = geometry;
    pb.cells = cells;
    return solve_radial(pb, times);
  };
  const std::vector<int> grids = {1000, 2000, 4000, 8000};
  std::vector<std::vector<RadialProfile>> sph;
  for (int cells : grids) sph.push_back(solve(2, cells));
  const std::vector<RadialProfile> cyl = solve(1, 4000);
  const RadialProblem pb;
  const RiemannSolver planar(pb.inner, pb.outer, kGamma);
  const double c0 = std::sqrt(kGamma * pb.outer.p / pb.outer.rho);
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double t = times[k];
    std::vector<double> rs;
    for (const auto& profs : sph) rs.push_back(shock_radius(profs[k], kPAmbient));
    // The shock radius converges: the later doublings of the grid move it less than the first
    // (measured 6e-5, 2e-5, 2e-5 m at 0.2 s), and the 4000-cell radius is within one of its
    // cells (3.75e-4 m) of the 8000-cell one. The 3D decks' probe uses 1000 cells (32 per
    // spacing of 0.075-0.1 m, at least 1000): within 1/100 of that spacing of the 8000-cell one.
    const double d1 = std::abs(rs[0] - rs[1]), d2 = std::abs(rs[1] - rs[2]);
    const double d3 = std::abs(rs[2] - rs[3]);
    std::printf(
        "spherical explosion, t = %.1f s: shock radius %.5f %.5f %.5f %.5f m "
        "(1000 ... 8000 cells)\n",
        t, rs[0], rs[1], rs[2], rs[3]);
    EXPECT_LT(d3, 1.5 / 4000) << "t = " << t;
    EXPECT_LT(std::abs(rs[0] - rs[3]), 0.075 / 100) << "t = " << t;
    EXPECT_LT(d3, d1) << "t = " << t;
    EXPECT_LE(d2, d1) << "t = " << t;
    // Mean |rho_N - rho_8000| over the domain (the coarse grid's centres): first order or better
    // with discontinuities (the planar test's measured 0.94), 0.6 as there.
    std::vector<double> e;
    for (std::size_t g = 0; g + 1 < grids.size(); ++g) {
      const RadialProfile& c = sph[g][k];
      double sum = 0.0;
      for (std::size_t i = 0; i < c.r.size(); ++i)
        sum += std::abs(c.rho[i] - sample(sph.back()[k], c.r[i]).rho);
      e.push_back(sum / double(c.r.size()));
    }
    const double order = std::log2(e[0] / e[1]);
    std::printf("  mean |rho_N - rho_8000|: %.3e %.3e %.3e (N = 1000, 2000, 4000), order %.2f\n",
                e[0], e[1], e[2], order);
    EXPECT_GT(order, 0.6) << "t = " << t;
    EXPECT_LT(e[2], e[1]) << "t = " << t;
    // Divergence weakens the shock: slower than the cylindrical one, itself slower than the
    // planar one, and faster than sound in the ambient gas.
    const double r_cyl = shock_radius(cyl[k], kPAmbient);
    EXPECT_LT(rs[2], r_cyl) << "t = " << t;
    EXPECT_LT(r_cyl, pb.r0 + planar.right_shock_speed() * t) << "t = " << t;
    EXPECT_GT(rs[2], pb.r0 + c0 * t) << "t = " << t;
    // The rarefaction head reaches the centre only at r0 / c_in = 0.507 s, in any geometry.
    EXPECT_NEAR(sample(sph[2][k], 0.0).p, 1.0, 1e-3) << "t = " << t;
  }
}

TEST(RadialEuler, TimesAreSortedAndZeroGivesInitialState) {
  RadialProblem pb;
  pb.cells = 100;
  const std::vector<RadialProfile> profs = solve_radial(pb, {0.2, 0.0, 0.1});
  ASSERT_EQ(profs.size(), 3u);
  EXPECT_EQ(profs[0].t, 0.0);
  EXPECT_EQ(profs[1].t, 0.1);
  EXPECT_EQ(profs[2].t, 0.2);
  ASSERT_EQ(profs[0].r.size(), 100u);
  EXPECT_DOUBLE_EQ(profs[0].r.front(), 0.0075);  // cell centres: (i + 1/2) dr, dr = 0.015
  EXPECT_DOUBLE_EQ(profs[0].r.back(), 1.4925);
  EXPECT_EQ(profs[0].rho.front(), 1.0);
  EXPECT_EQ(profs[0].p.back(), kPAmbient);
  EXPECT_TRUE(solve_radial(pb, {}).empty());
}

TEST(RadialEuler, ShockRadiusAndSampleOnASyntheticProfile) {
  RadialProfile prof;
  prof.t = 1.0;
  prof.r = {0.5, 1.5, 2.5, 3.5, 4.5};
  prof.rho = {2.0, 2.0, 2.0, 1.0, 1.0};
  prof.v = {0.0, 0.5, 1.0, 0.0, 0.0};
  prof.p = {2.0, 3.0, 3.0, 1.0, 1.0};  // peak 3 behind a jump from ambient 1 between 2.5 and 3.5
  // Half-jump level 2: crossing at 2.5 + (3 - 2)/(3 - 1) = 3.0.
  EXPECT_DOUBLE_EQ(shock_radius(prof, 1.0), 3.0);
  // Nothing above ambient: no shock.
  EXPECT_TRUE(std::isnan(shock_radius(prof, 5.0)));

  const GasState mid = sample(prof, 1.0);
  EXPECT_DOUBLE_EQ(mid.p, 2.5);
  EXPECT_DOUBLE_EQ(mid.v, 0.25);
  EXPECT_DOUBLE_EQ(mid.rho, 2.0);
  EXPECT_DOUBLE_EQ(sample(prof, 3.0).p, 2.0);
  EXPECT_DOUBLE_EQ(sample(prof, 0.0).p, 2.0);   // clamped to the first centre
  EXPECT_DOUBLE_EQ(sample(prof, 10.0).p, 1.0);  // clamped to the last centre
  EXPECT_DOUBLE_EQ(sample(prof, 4.5).p, 1.0);
  EXPECT_THROW(sample(prof, std::nan("")), std::invalid_argument);
  EXPECT_THROW(sample(RadialProfile{}, 1.0), std::invalid_argument);
  EXPECT_THROW(shock_radius(RadialProfile{}, 1.0), std::invalid_argument);
}

// Particle-like data (radial_probe applies shock_radius to particles along a ray): a centre at far
// higher pressure than the shock (as at 0.3 s), a post-shock dip, a ramp over 3 samples, and
// +-1% noise ahead of the shock. The centre must not be taken as the peak, nor noise as the foot.
TEST(RadialEuler, ShockRadiusIgnoresCentreAndNoise) {
  RadialProfile prof;
  prof.t = 0.3;
  const double dr = 0.03, p0 = kPAmbient;
  for (int i = 0; i < 60; ++i) {
    const double r = (i + 0.5) * dr;                             // 0.015 ... 1.785
    double p = p0 * (1.0 + 0.01 * ((i * 7919) % 13 - 6) / 6.0);  // deterministic +-1% "noise"
    if (r < 0.3) {
      p = 1.0;
    } else if (r < 0.6) {
      p = 1.0 + (0.33 - 1.0) * (r - 0.3) / 0.3;
    } else if (r < 0.98) {
      p = 0.33 + 0.04 * (r - 0.6) / 0.38 + (i % 2 ? 0.004 : -0.004);  // rising, noisy
    } else if (r < 1.07) {
      p = 0.37 + (p0 - 0.37) * (r - 0.98) / 0.09;  // ramp 0.995, 1.025, 1.055
    }
    prof.r.push_back(r);
    prof.p.push_back(p);
    prof.rho.push_back(1.0);
    prof.v.push_back(0.0);
  }
  // Samples at 0.975 (0.366), 1.005 (0.317), 1.035 (0.254), 1.065 (0.190). Peak: the largest p
  // of the noisy rise next to the ramp, 0.370 at r = 0.945; half level 0.275, which the linear
  // ramp reaches at r = 1.0249. Bracketed by the samples at 1.005 and 1.035; +-0.004 of noise in
  // the peak moves the level by 0.002, i.e. r by 0.001.
  const double rs = shock_radius(prof, p0);
  std::printf("synthetic noisy profile: shock at %.4f\n", rs);
  EXPECT_NEAR(rs, 1.0249, 2e-3);
}

TEST(RadialEuler, RejectsInvalidInput) {
  const auto bad = [](auto edit) {
    RadialProblem pb;
    pb.cells = 100;
    edit(pb);
    return pb;
  };
  EXPECT_THROW(solve_radial(bad([](RadialProblem& p) { p.r_max = 0.0; }), {0.1}),
               std::invalid_argument);
  EXPECT_THROW(solve_radial(bad([](RadialProblem& p) { p.r0 = 1.5; }), {0.1}),
               std::invalid_argument);
  EXPECT_THROW(solve_radial(bad([](RadialProblem& p) { p.cells = 3; }), {0.1}),
               std::invalid_argument);
  EXPECT_THROW(solve_radial(bad([](RadialProblem& p) { p.cfl = 1.5; }), {0.1}),
               std::invalid_argument);
  EXPECT_THROW(solve_radial(bad([](RadialProblem& p) { p.gamma = 1.0; }), {0.1}),
               std::invalid_argument);
  EXPECT_THROW(solve_radial(bad([](RadialProblem& p) { p.geometry = 3; }), {0.1}),
               std::invalid_argument);
  EXPECT_THROW(solve_radial(bad([](RadialProblem& p) { p.inner.p = -1.0; }), {0.1}),
               std::invalid_argument);
  EXPECT_THROW(solve_radial(bad([](RadialProblem& p) { p.outer.rho = 0.0; }), {0.1}),
               std::invalid_argument);
  EXPECT_THROW(solve_radial(bad([](RadialProblem&) {}), {-0.1}), std::invalid_argument);
  EXPECT_THROW(solve_radial(bad([](RadialProblem&) {}), {std::nan("")}), std::invalid_argument);
}

}  // namespace
