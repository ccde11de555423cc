// Tests of the exact shock reflection from a fixed or moving wall (cspm/exact/reflected_shock.hpp):
// METHOD.md sec. 2 Eq. 6 and Eq. 7, moving walls, Rankine-Hugoniot checks, input validation.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "cspm/exact/reflected_shock.hpp"
#include "cspm/exact/riemann.hpp"

namespace {

using cspm::exact::fixed_wall_pressure_ratio;
using cspm::exact::gas_velocity_behind_shock;
using cspm::exact::GasState;
using cspm::exact::reflect_from_wall;
using cspm::exact::ReflectedShock;
using cspm::exact::RiemannSolver;
using cspm::exact::WaveKind;

constexpr double kGamma = 1.4;
const GasState kTubeLeft{1.0, 0.0, 1.0};
const GasState kTubeRight{0.25, 0.0, 0.1795};  // p0, ahead of the incident shock

// The tube's post-shock state (p1 = p*, rho1 = rho*_R, v1 = u*).
GasState tube_behind() {
  const RiemannSolver s(kTubeLeft, kTubeRight, kGamma);
  return {s.star().rho_right, s.star().v, s.star().p};
}

// Independent check of a reflected shock: mass, momentum and energy conservation in the shock's
// frame between `behind` and the returned state, to 1e-10 relative (round-off of O(1) sums).
void expect_rankine_hugoniot(const GasState& a, const ReflectedShock& r, double g) {
  ASSERT_TRUE(r.exists);
  const double wa = a.v - r.speed, wb = r.v - r.speed;
  const double mass = a.rho * wa;
  const double mom = a.p + a.rho * wa * wa;
  const double h = g / (g - 1.0) * a.p / a.rho + 0.5 * wa * wa;
  EXPECT_NEAR(r.rho * wb, mass, 1e-10 * std::abs(mass));
  EXPECT_NEAR(r.p + r.rho * wb * wb, mom, 1e-10 * mom);
  EXPECT_NEAR(g / (g - 1.0) * r.p / r.rho + 0.5 * wb * wb, h, 1e-10 * h);
  // Entropy increases across a (compressive) shock.
  EXPECT_GT(r.p / std::pow(r.rho, g), a.p / std::pow(a.rho, g));
}

// Independent check by the (iterative) Riemann solver: in the wall's frame the wall is a mirror,
// so the wall problem is the symmetric Riemann problem (rho1, w, p1) | (rho1, -w, p1) with
// w = v1 - V; its p* must equal the wall pressure and its u* is 0. Agreement to 1e-10 relative
// (the solver's Newton iteration stops at a relative change 1e-12).
void expect_matches_mirror_problem(const GasState& a, double wall, const ReflectedShock& r,
                                   double g) {
  const double w = a.v - wall;
  const RiemannSolver m({a.rho, w, a.p}, {a.rho, -w, a.p}, g);
  EXPECT_NEAR(m.star().p, r.p, 1e-10 * a.p);
  EXPECT_NEAR(m.star().v, 0.0, 1e-10 * (1.0 + std::abs(w)));
  EXPECT_NEAR(m.star().rho_left, r.rho, 1e-10 * a.rho);
  if (r.exists) {
    EXPECT_EQ(m.left_wave(), WaveKind::Shock);
    EXPECT_NEAR(m.left_shock_speed() + wall, r.speed, 1e-10 * (1.0 + std::abs(r.speed)));
  } else {
    EXPECT_EQ(m.left_wave(), WaveKind::Rarefaction);
  }
}

TEST(ReflectedShock, FixedWallTubeMatchesEq7) {
  const GasState b = tube_behind();
  const ReflectedShock r = reflect_from_wall(b, 0.0, kGamma);
  ASSERT_TRUE(r.exists);
  EXPECT_EQ(r.v, 0.0);
  EXPECT_LT(r.speed, 0.0);  // travels back to the left
  // Eq. 7 and the shock relation are two exact forms of the same physics: round-off only.
  const double eq7 = fixed_wall_pressure_ratio(b.p / kTubeRight.p, kGamma);
  EXPECT_NEAR(r.p / b.p, eq7, 1e-12 * eq7);
  // METHOD.md sec. 2 publishes 2.1610 (4 decimals): 1e-4.
  EXPECT_NEAR(r.p / b.p, 2.1610, 1e-4);
  expect_rankine_hugoniot(b, r, kGamma);
  expect_matches_mirror_problem(b, 0.0, r, kGamma);
}

TEST(ReflectedShock, Eq7Limits) {
  // Zero-strength incident shock: nothing to reflect (exact).
  EXPECT_DOUBLE_EQ(fixed_wall_pressure_ratio(1.0, kGamma), 1.0);
  // Strong-shock limit p1/p0 -> infinity: p2/p1 -> (3g-1)/(g-1) = 8 for g = 1.4. At p1/p0 = 1e12
  // the remainder is O(1e-11).
  EXPECT_NEAR(fixed_wall_pressure_ratio(1e12, kGamma), 8.0, 1e-9);
  // Eq. 7 agrees with reflect_from_wall for an arbitrary incident shock into gas at rest (state
  // behind it built from the Riemann solver of a strong tube, gamma = 5/3).
  const double g = 5.0 / 3.0;
  const GasState ahead{0.5, 0.0, 0.2};
  const RiemannSolver s({2.0, 0.0, 30.0}, ahead, g);
  ASSERT_EQ(s.right_wave(), WaveKind::Shock);
  const GasState b{s.star().rho_right, s.star().v, s.star().p};
  const ReflectedShock r = reflect_from_wall(b, 0.0, g);
  EXPECT_NEAR(r.p / b.p, fixed_wall_pressure_ratio(b.p / ahead.p, g), 1e-11 * r.p / b.p);
}

TEST(ReflectedShock, RecedingWallAtPointTwo) {
  const GasState b = tube_behind();
  const ReflectedShock r = reflect_from_wall(b, 0.2, kGamma);
  ASSERT_TRUE(r.exists);
  EXPECT_EQ(r.v, 0.2);
  // Weaker than the fixed-wall reflection; this solver gives p2/p1 = 1.73823 (the paper reports
  // ~1.72 from its simulation). The exactness is checked independently below, so only a coarse
  // bracket here.
  EXPECT_GT(r.p / b.p, 1.70);
  EXPECT_LT(r.p / b.p, 1.76);
  EXPECT_LT(r.p / b.p, fixed_wall_pressure_ratio(b.p / kTubeRight.p, kGamma));
  EXPECT_LT(r.speed, 0.0);
  expect_rankine_hugoniot(b, r, kGamma);
  expect_matches_mirror_problem(b, 0.2, r, kGamma);
  // The pressure satisfies the shock branch of Toro's f_K: v1 - V = (p2 - p1) sqrt(A/(p2 + B)).
  const double a = 2.0 / ((kGamma + 1.0) * b.rho), bb = (kGamma - 1.0) / (kGamma + 1.0) * b.p;
  EXPECT_NEAR((r.p - b.p) * std::sqrt(a / (r.p + bb)), b.v - 0.2, 1e-12);
}

TEST(ReflectedShock, RangeOfWallVelocities) {
  // Advancing (V < 0), fixed and receding walls up to just below u*: all exact (RH + mirror).
  const GasState b = tube_behind();
  double previous = INFINITY;
  for (double wall : {-0.5, -0.1, 0.0, 0.1, 0.2, 0.4, 0.6, 0.67, b.v - 1e-6}) {
    SCOPED_TRACE(wall);
    const ReflectedShock r = reflect_from_wall(b, wall, kGamma);
    ASSERT_TRUE(r.exists);
    EXPECT_GT(r.p, b.p);
    EXPECT_LT(r.p, previous);  // monotone: a faster-receding wall reflects a weaker shock
    previous = r.p;
    expect_rankine_hugoniot(b, r, kGamma);
    expect_matches_mirror_problem(b, wall, r, kGamma);
  }
}

TEST(ReflectedShock, NoReflectedShockWhenWallRecedesFastEnough) {
  const GasState b = tube_behind();
  // V == u*: the gas simply follows the wall, state unchanged.
  const ReflectedShock same = reflect_from_wall(b, b.v, kGamma);
  EXPECT_FALSE(same.exists);
  EXPECT_TRUE(std::isnan(same.speed));
  EXPECT_EQ(same.p, b.p);
  EXPECT_EQ(same.rho, b.rho);
  EXPECT_EQ(same.v, b.v);
  // V = 0.7 > u*: a rarefaction; the gas at the wall moves with it at lower, isentropic pressure.
  const ReflectedShock r = reflect_from_wall(b, 0.7, kGamma);
  EXPECT_FALSE(r.exists);
  EXPECT_TRUE(std::isnan(r.speed));
  EXPECT_EQ(r.v, 0.7);
  EXPECT_LT(r.p, b.p);
  EXPECT_NEAR(r.p / std::pow(r.rho, kGamma), b.p / std::pow(b.rho, kGamma), 1e-12);
  // Riemann invariant v + 2c/(g-1) carried from the behind state to the wall (round-off).
  auto c = [](const GasState& s) { return std::sqrt(kGamma * s.p / s.rho); };
  EXPECT_NEAR(r.v + 5.0 * std::sqrt(kGamma * r.p / r.rho), b.v + 5.0 * c(b), 1e-12);
  expect_matches_mirror_problem(b, 0.7, r, kGamma);
  // The wall outruns the escape speed v1 + 2 c1/(g-1): vacuum at the wall.
  const ReflectedShock vac = reflect_from_wall(b, b.v + 5.0 * c(b) + 1.0, kGamma);
  EXPECT_FALSE(vac.exists);
  EXPECT_EQ(vac.p, 0.0);
  EXPECT_EQ(vac.rho, 0.0);
  EXPECT_NEAR(vac.v, b.v + 5.0 * c(b), 1e-12);
}

TEST(ReflectedShock, Eq6ReproducesTubeVelocity) {
  const RiemannSolver s(kTubeLeft, kTubeRight, kGamma);
  const double x = (s.star().p - kTubeRight.p) / kTubeRight.p;
  const double c0 = std::sqrt(kGamma * kTubeRight.p / kTubeRight.rho);
  const double us = gas_velocity_behind_shock(x, c0, kGamma);
  // Eq. 6 is Toro's shock relation for gas at rest: equal to round-off.
  EXPECT_NEAR(us, s.star().v, 1e-12);
  EXPECT_NEAR(us, 0.67310, 1e-5);  // METHOD.md sec. 2, 5 decimals
  EXPECT_EQ(gas_velocity_behind_shock(0.0, c0, kGamma), 0.0);
}

TEST(ReflectedShock, InvalidInputThrows) {
  const GasState b = tube_behind();
  EXPECT_THROW(reflect_from_wall({0.0, 0.5, 1.0}, 0.0, kGamma), std::invalid_argument);
  EXPECT_THROW(reflect_from_wall({1.0, 0.5, -1.0}, 0.0, kGamma), std::invalid_argument);
  EXPECT_THROW(reflect_from_wall({1.0, NAN, 1.0}, 0.0, kGamma), std::invalid_argument);
  EXPECT_THROW(reflect_from_wall(b, INFINITY, kGamma), std::invalid_argument);
  EXPECT_THROW(reflect_from_wall(b, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(fixed_wall_pressure_ratio(0.5, kGamma), std::invalid_argument);
  EXPECT_THROW(fixed_wall_pressure_ratio(NAN, kGamma), std::invalid_argument);
  EXPECT_THROW(fixed_wall_pressure_ratio(2.0, 0.9), std::invalid_argument);
  EXPECT_THROW(gas_velocity_behind_shock(-0.1, 1.0, kGamma), std::invalid_argument);
  EXPECT_THROW(gas_velocity_behind_shock(1.0, 0.0, kGamma), std::invalid_argument);
  EXPECT_THROW(gas_velocity_behind_shock(1.0, 1.0, 1.0), std::invalid_argument);
}

}  // namespace
