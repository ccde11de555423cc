// Tests of the exact Riemann solver (cspm/exact/riemann.hpp): Toro's Table 4.3 star states, the
// project's tube (METHOD.md sec. 2 and 7), sampling of all wave patterns, input validation.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cspm/exact/riemann.hpp"

namespace {

using cspm::exact::GasState;
using cspm::exact::RiemannSolver;
using cspm::exact::WaveKind;

constexpr double kGamma = 1.4;

double sound_speed(const GasState& s, double g) {
  return std::sqrt(g * s.p / s.rho);
}

// Toro's pressure function written out again here, independently of the solver's code, to check
// that the returned p* is its root.
double pressure_function(double p, const GasState& l, const GasState& r, double g) {
  auto side = [&](const GasState& s) {
    if (p > s.p) {
      return (p - s.p) * std::sqrt((2.0 / ((g + 1.0) * s.rho)) / (p + (g - 1.0) / (g + 1.0) * s.p));
    }
    return 2.0 * sound_speed(s, g) / (g - 1.0) * (std::pow(p / s.p, (g - 1.0) / (2.0 * g)) - 1.0);
  };
  return side(l) + side(r) + (r.v - l.v);
}

struct ToroCase {
  const char* name;
  GasState left, right;
  double p, v, rho_left, rho_right;  // Toro Table 4.3
  double rel_tol;
};

// Toro's Tests 1-5 (Table 4.1 data, Table 4.3 star values, gamma = 1.4). Tests 1 and 2 are
// printed to 5 decimals: absolute tolerance 1e-5 (rel_tol = 0). Tests 3-5 are printed to 6
// significant figures: one unit of the last digit, taken relative (1e-5). Test 5's inputs are
// themselves the 6-figure star states of Tests 3 and 4, so its star values carry that rounding too
// (our p* = 1691.647 vs printed 1691.64: 4e-6 relative); 1e-5 relative covers it.
const std::vector<ToroCase>& toro_cases() {
  static const std::vector<ToroCase> cases = {
      {"Test1", {1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 0.30313, 0.92745, 0.42632, 0.26557, 0.0},
      {"Test2", {1.0, -2.0, 0.4}, {1.0, 2.0, 0.4}, 0.00189, 0.00000, 0.02185, 0.02185, 0.0},
      {"Test3", {1.0, 0.0, 1000.0}, {1.0, 0.0, 0.01}, 460.894, 19.5975, 0.57506, 5.99924, 1e-5},
      {"Test4", {1.0, 0.0, 0.01}, {1.0, 0.0, 100.0}, 46.0950, -6.19633, 5.99242, 0.57511, 1e-5},
      {"Test5",
       {5.99924, 19.5975, 460.894},
       {5.99242, -6.19633, 46.0950},
       1691.64,
       8.68975,
       14.2823,
       31.0426,
       1e-5},
  };
  return cases;
}

double tolerance(const ToroCase& c, double value) {
  return c.rel_tol > 0.0 ? c.rel_tol * std::abs(value) : 1e-5;
}

TEST(RiemannSolver, ToroTest1SodStarState) {
  // Toro Table 4.3, published to 5 decimals: 1e-5 absolute.
  const RiemannSolver s({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, kGamma);
  EXPECT_NEAR(s.star().p, 0.30313, 1e-5);
  EXPECT_NEAR(s.star().v, 0.92745, 1e-5);
  EXPECT_NEAR(s.star().rho_left, 0.42632, 1e-5);
  EXPECT_NEAR(s.star().rho_right, 0.26557, 1e-5);
  EXPECT_EQ(s.left_wave(), WaveKind::Rarefaction);
  EXPECT_EQ(s.right_wave(), WaveKind::Shock);
  EXPECT_TRUE(std::isnan(s.left_shock_speed()));
  EXPECT_FALSE(std::isnan(s.right_shock_speed()));
  EXPECT_DOUBLE_EQ(s.gamma(), kGamma);
}

TEST(RiemannSolver, ToroTests1To5StarStates) {
  for (const ToroCase& c : toro_cases()) {
    SCOPED_TRACE(c.name);
    const RiemannSolver s(c.left, c.right, kGamma);
    EXPECT_NEAR(s.star().p, c.p, tolerance(c, c.p));
    EXPECT_NEAR(s.star().v, c.v, tolerance(c, c.v));
    EXPECT_NEAR(s.star().rho_left, c.rho_left, tolerance(c, c.rho_left));
    EXPECT_NEAR(s.star().rho_right, c.rho_right, tolerance(c, c.rho_right));
    // p* is the root of the pressure function to near round-off (the iteration stops at relative
    // change 1e-12; f is O(velocity) so its residual is scaled by the sound speeds).
    const double scale = sound_speed(c.left, kGamma) + sound_speed(c.right, kGamma);
    EXPECT_NEAR(pressure_function(s.star().p, c.left, c.right, kGamma), 0.0, 1e-11 * scale);
    EXPECT_LT(s.iterations(), 20);
  }
}

TEST(RiemannSolver, ToroWavePatterns) {
  // Test 2: two rarefactions; Test 3: left rarefaction, right shock; Test 4: left shock, right
  // rarefaction; Test 5: two shocks.
  const auto& c = toro_cases();
  const RiemannSolver t2(c[1].left, c[1].right, kGamma);
  EXPECT_EQ(t2.left_wave(), WaveKind::Rarefaction);
  EXPECT_EQ(t2.right_wave(), WaveKind::Rarefaction);
  const RiemannSolver t3(c[2].left, c[2].right, kGamma);
  EXPECT_EQ(t3.left_wave(), WaveKind::Rarefaction);
  EXPECT_EQ(t3.right_wave(), WaveKind::Shock);
  const RiemannSolver t4(c[3].left, c[3].right, kGamma);
  EXPECT_EQ(t4.left_wave(), WaveKind::Shock);
  EXPECT_EQ(t4.right_wave(), WaveKind::Rarefaction);
  EXPECT_LT(t4.left_shock_speed(), 0.0);
  EXPECT_TRUE(std::isnan(t4.right_shock_speed()));
  const RiemannSolver t5(c[4].left, c[4].right, kGamma);
  EXPECT_EQ(t5.left_wave(), WaveKind::Shock);
  EXPECT_EQ(t5.right_wave(), WaveKind::Shock);
  EXPECT_DOUBLE_EQ(t5.leftmost_speed(), t5.left_shock_speed());
  EXPECT_DOUBLE_EQ(t5.rightmost_speed(), t5.right_shock_speed());
}

TEST(RiemannSolver, ProjectTube) {
  // METHOD.md sec. 2/7: p* = 0.42935, u* = 0.67310 (5 decimals published: 1e-5), incident shock
  // speed 1.4847 and arrival at x = 0.6 at t = 0.4041 (4 decimals: 1e-4).
  const RiemannSolver s({1.0, 0.0, 1.0}, {0.25, 0.0, 0.1795}, kGamma);
  EXPECT_NEAR(s.star().p, 0.42935, 1e-5);
  EXPECT_NEAR(s.star().v, 0.67310, 1e-5);
  EXPECT_EQ(s.left_wave(), WaveKind::Rarefaction);
  EXPECT_EQ(s.right_wave(), WaveKind::Shock);
  EXPECT_NEAR(s.right_shock_speed(), 1.4847, 1e-4);
  EXPECT_DOUBLE_EQ(s.rightmost_speed(), s.right_shock_speed());
  EXPECT_NEAR(0.6 / s.right_shock_speed(), 0.4041, 1e-4);
  // Left rarefaction head moves at -c_L = -sqrt(1.4).
  EXPECT_NEAR(s.leftmost_speed(), -std::sqrt(1.4), 1e-14);
  // Internal energies of sec. 7's initial states: u = 2.5 and 1.795 (round-off only).
  EXPECT_NEAR(s.internal_energy(s.sample(-10.0)), 2.5, 1e-14);
  EXPECT_NEAR(s.internal_energy(s.sample(10.0)), 1.795, 1e-14);
}

// All Toro cases plus the tube, and the mirror image of Sod (right-facing rarefaction).
std::vector<std::pair<GasState, GasState>> all_problems() {
  std::vector<std::pair<GasState, GasState>> out;
  for (const ToroCase& c : toro_cases()) out.emplace_back(c.left, c.right);
  out.emplace_back(GasState{1.0, 0.0, 1.0}, GasState{0.25, 0.0, 0.1795});
  out.emplace_back(GasState{0.125, 0.0, 0.1}, GasState{1.0, 0.0, 1.0});
  return out;
}

void expect_same_state(const GasState& a, const GasState& b) {
  EXPECT_EQ(a.rho, b.rho);
  EXPECT_EQ(a.v, b.v);
  EXPECT_EQ(a.p, b.p);
}

TEST(RiemannSolver, SampleFarFieldEqualsInputs) {
  // Outside the outermost wave fronts the inputs are returned exactly (no arithmetic on them).
  for (const auto& [l, r] : all_problems()) {
    const RiemannSolver s(l, r, kGamma);
    expect_same_state(s.sample(s.leftmost_speed() - 1e-9), l);
    expect_same_state(s.sample(-1e300), l);
    expect_same_state(s.sample(-INFINITY), l);
    expect_same_state(s.sample(s.rightmost_speed() + 1e-9), r);
    expect_same_state(s.sample(1e300), r);
    expect_same_state(s.sample(INFINITY), r);
  }
}

TEST(RiemannSolver, ContinuityAcrossContact) {
  // p and v are continuous across the contact (both sides are the star values exactly); the
  // density jumps from rho*_L to rho*_R.
  for (const auto& [l, r] : all_problems()) {
    const RiemannSolver s(l, r, kGamma);
    const double u = s.star().v;
    const double eps = 1e-9 * (1.0 + std::abs(u));
    const GasState a = s.sample(u - eps);
    const GasState b = s.sample(u + eps);
    EXPECT_DOUBLE_EQ(a.p, b.p);
    EXPECT_DOUBLE_EQ(a.v, b.v);
    EXPECT_DOUBLE_EQ(a.p, s.star().p);
    EXPECT_DOUBLE_EQ(a.v, u);
    EXPECT_DOUBLE_EQ(a.rho, s.star().rho_left);
    EXPECT_DOUBLE_EQ(b.rho, s.star().rho_right);
    EXPECT_DOUBLE_EQ(s.sample(u).rho, s.star().rho_left);  // on the contact: left side
  }
}

// Samples n points strictly inside the fan [head, tail] and checks the Riemann invariant carried
// through it (sign +1: left fan, v + 2c/(g-1); -1: right fan, v - 2c/(g-1)), isentropy and the
// self-similar characteristic condition xi = v -+ c. Continuous at both edges.
void check_fan(const RiemannSolver& s, const GasState& outer, double head, double tail,
               double sign) {
  const double g = s.gamma();
  const double invariant = outer.v + sign * 2.0 * sound_speed(outer, g) / (g - 1.0);
  const double entropy = outer.p / std::pow(outer.rho, g);
  const double scale = std::abs(outer.v) + sound_speed(outer, g);
  const int n = 50;
  for (int i = 1; i < n; ++i) {
    const double xi = head + (tail - head) * i / n;
    const GasState st = s.sample(xi);
    const double c = sound_speed(st, g);
    // Closed-form fan: exact up to round-off of pow() and the sums (relative 1e-12).
    EXPECT_NEAR(st.v + sign * 2.0 * c / (g - 1.0), invariant, 1e-12 * scale);
    EXPECT_NEAR(st.p / std::pow(st.rho, g), entropy, 1e-12 * entropy);
    EXPECT_NEAR(st.v - sign * c, xi, 1e-12 * scale);
  }
  // Edges: the fan matches the outer state at its head and the star state at its tail.
  const double d = 1e-10 * scale;
  const double in = tail > head ? 1.0 : -1.0;  // direction from head to tail
  const GasState h = s.sample(head + in * d);
  EXPECT_NEAR(h.p, outer.p, 1e-8 * outer.p);
  EXPECT_NEAR(h.rho, outer.rho, 1e-8 * outer.rho);
  const GasState t = s.sample(tail - in * d);
  EXPECT_NEAR(t.p, s.star().p, 1e-8 * outer.p);
  EXPECT_NEAR(t.v, s.star().v, 1e-8 * scale);
}

TEST(RiemannSolver, RiemannInvariantInsideRarefactions) {
  const double g = kGamma;
  for (const auto& [l, r] : all_problems()) {
    const RiemannSolver s(l, r, g);
    const double z = (g - 1.0) / (2.0 * g);
    if (s.left_wave() == WaveKind::Rarefaction) {
      const double head = l.v - sound_speed(l, g);
      const double tail = s.star().v - sound_speed(l, g) * std::pow(s.star().p / l.p, z);
      ASSERT_LT(head, tail);
      EXPECT_DOUBLE_EQ(s.leftmost_speed(), head);
      check_fan(s, l, head, tail, +1.0);
    }
    if (s.right_wave() == WaveKind::Rarefaction) {
      const double head = r.v + sound_speed(r, g);
      const double tail = s.star().v + sound_speed(r, g) * std::pow(s.star().p / r.p, z);
      ASSERT_GT(head, tail);
      EXPECT_DOUBLE_EQ(s.rightmost_speed(), head);
      check_fan(s, r, head, tail, -1.0);
    }
  }
}

TEST(RiemannSolver, ShocksSatisfyRankineHugoniot) {
  // Mass, momentum and energy fluxes through each shock, in its own frame, agree to round-off
  // (relative 1e-10: the star state is converged to 1e-12 and the fluxes are O(1) sums).
  const double g = kGamma;
  auto check = [g](const GasState& a, const GasState& b, double speed) {
    const double wa = a.v - speed, wb = b.v - speed;
    const double mass = a.rho * wa;
    const double mom = a.p + a.rho * wa * wa;
    const double ha = g / (g - 1.0) * a.p / a.rho + 0.5 * wa * wa;
    EXPECT_NEAR(b.rho * wb, mass, 1e-10 * std::abs(mass));
    EXPECT_NEAR(b.p + b.rho * wb * wb, mom, 1e-10 * mom);
    EXPECT_NEAR(g / (g - 1.0) * b.p / b.rho + 0.5 * wb * wb, ha, 1e-10 * ha);
  };
  for (const auto& [l, r] : all_problems()) {
    const RiemannSolver s(l, r, g);
    if (s.left_wave() == WaveKind::Shock) {
      check(l, {s.star().rho_left, s.star().v, s.star().p}, s.left_shock_speed());
      // Sampling either side of the shock gives the two states.
      const double d = 1e-9 * (1.0 + std::abs(s.left_shock_speed()));
      EXPECT_EQ(s.sample(s.left_shock_speed() - d).rho, l.rho);
      EXPECT_EQ(s.sample(s.left_shock_speed() + d).rho, s.star().rho_left);
    }
    if (s.right_wave() == WaveKind::Shock) {
      check(r, {s.star().rho_right, s.star().v, s.star().p}, s.right_shock_speed());
      const double d = 1e-9 * (1.0 + std::abs(s.right_shock_speed()));
      EXPECT_EQ(s.sample(s.right_shock_speed() + d).rho, r.rho);
      EXPECT_EQ(s.sample(s.right_shock_speed() - d).rho, s.star().rho_right);
    }
  }
}

TEST(RiemannSolver, MirrorSymmetry) {
  // Swapping the states and reversing velocities mirrors the solution: p*(mirror) = p*,
  // u*(mirror) = -u*, sample_mirror(-xi) = mirror of sample(xi). Exercises the right-going
  // branches of the code with the left-going data and vice versa (agreement to round-off).
  for (const auto& [l, r] : all_problems()) {
    const RiemannSolver s(l, r, kGamma);
    const RiemannSolver m({r.rho, -r.v, r.p}, {l.rho, -l.v, l.p}, kGamma);
    EXPECT_NEAR(m.star().p, s.star().p, 1e-12 * s.star().p);
    EXPECT_NEAR(m.star().v, -s.star().v, 1e-12 * (1.0 + std::abs(s.star().v)));
    EXPECT_EQ(m.left_wave(), s.right_wave());
    EXPECT_EQ(m.right_wave(), s.left_wave());
    EXPECT_NEAR(m.leftmost_speed(), -s.rightmost_speed(), 1e-12 * (1.0 + s.rightmost_speed()));
    const double lo = s.leftmost_speed(), hi = s.rightmost_speed();
    for (int i = 0; i <= 40; ++i) {
      const double xi = lo - 0.1 + (hi - lo + 0.2) * (i + 0.37) / 40.0;  // avoid hitting a front
      const GasState a = s.sample(xi);
      const GasState b = m.sample(-xi);
      EXPECT_NEAR(b.rho, a.rho, 1e-10 * a.rho);
      EXPECT_NEAR(b.v, -a.v, 1e-10 * (1.0 + std::abs(a.v)));
      EXPECT_NEAR(b.p, a.p, 1e-10 * a.p);
    }
  }
}

TEST(RiemannSolver, GalileanInvariance) {
  // Adding a uniform velocity U shifts u* and every wave speed by U and leaves p*, rho* unchanged.
  const double u0 = 3.7;
  const RiemannSolver s({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, kGamma);
  const RiemannSolver t({1.0, u0, 1.0}, {0.125, u0, 0.1}, kGamma);
  EXPECT_NEAR(t.star().p, s.star().p, 1e-12);
  EXPECT_NEAR(t.star().v, s.star().v + u0, 1e-12);
  EXPECT_NEAR(t.star().rho_left, s.star().rho_left, 1e-12);
  EXPECT_NEAR(t.right_shock_speed(), s.right_shock_speed() + u0, 1e-12);
  EXPECT_NEAR(t.leftmost_speed(), s.leftmost_speed() + u0, 1e-12);
}

TEST(RiemannSolver, IdenticalStatesGiveNoWaves) {
  const GasState g0{0.7, 0.3, 2.0};
  const RiemannSolver s(g0, g0, kGamma);
  EXPECT_NEAR(s.star().p, g0.p, 1e-12);
  EXPECT_NEAR(s.star().v, g0.v, 1e-12);
  for (double xi : {-5.0, 0.0, 0.3, 5.0}) {
    const GasState st = s.sample(xi);
    EXPECT_NEAR(st.rho, g0.rho, 1e-12);
    EXPECT_NEAR(st.v, g0.v, 1e-12);
    EXPECT_NEAR(st.p, g0.p, 1e-12);
  }
}

TEST(RiemannSolver, OtherGamma) {
  // gamma = 5/3: the star state still zeroes the (independent) pressure function.
  const GasState l{1.0, 0.5, 2.0}, r{0.3, -0.2, 0.05};
  const RiemannSolver s(l, r, 5.0 / 3.0);
  EXPECT_NEAR(pressure_function(s.star().p, l, r, 5.0 / 3.0), 0.0, 1e-12);
}

void expect_invalid(const GasState& l, const GasState& r, double g, const std::string& words) {
  try {
    const RiemannSolver s(l, r, g);
    ADD_FAILURE() << "no exception for condition '" << words << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(RiemannSolver, InvalidInputThrows) {
  const GasState ok{1.0, 0.0, 1.0};
  expect_invalid({0.0, 0.0, 1.0}, ok, kGamma, "left density");
  expect_invalid({-1.0, 0.0, 1.0}, ok, kGamma, "left density");
  expect_invalid(ok, {1.0, 0.0, 0.0}, kGamma, "right pressure");
  expect_invalid(ok, {1.0, 0.0, -0.1}, kGamma, "right pressure");
  expect_invalid({1.0, NAN, 1.0}, ok, kGamma, "left velocity");
  expect_invalid(ok, {INFINITY, 0.0, 1.0}, kGamma, "right density");
  expect_invalid(ok, ok, 1.0, "gamma");
  expect_invalid(ok, ok, 0.5, "gamma");
  expect_invalid(ok, ok, NAN, "gamma");
  // Vacuum: 2 (c_L + c_R)/(gamma - 1) = 10 sqrt(1.4) = 11.83 <= v_R - v_L = 20.
  expect_invalid({1.0, -10.0, 1.0}, {1.0, 10.0, 1.0}, kGamma, "positivity");
  // Just below the vacuum threshold it is solvable, with a tiny p*.
  const double crit = 10.0 * std::sqrt(1.4);
  const RiemannSolver near_vacuum({1.0, -0.499 * crit, 1.0}, {1.0, 0.499 * crit, 1.0}, kGamma);
  EXPECT_GT(near_vacuum.star().p, 0.0);
  EXPECT_LT(near_vacuum.star().p, 1e-10);
  EXPECT_THROW(near_vacuum.sample(NAN), std::invalid_argument);
}

}  // namespace
