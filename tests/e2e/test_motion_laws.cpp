// End to end on the motion laws against exact solutions (1D, gas at rest, rho = 1, p = 1,
// gamma = 1.4): a piston pushed in (Rankine-Hugoniot), withdrawn (simple wave), a free piston
// (Lagrange's ballistic problem) and an oscillating piston (its work against the gas's energy).
#include <gtest/gtest.h>

#include <algorithm>
#include <boost/property_tree/json_parser.hpp>
#include <cmath>
#include <cspm/deck.hpp>
#include <cspm/errors.hpp>
#include <cspm/simulation.hpp>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support.hpp"

namespace cspm {
namespace {

namespace pt = boost::property_tree;

constexpr double kGamma = 1.4;
const double kC0 = std::sqrt(kGamma);  // sound speed of the gas at rest

/// The method: `piston_1d.ini`'s (CSPM, viscosity, modified equations with the guard), or for
/// strong shocks `piston_1d_strong.ini`'s (the conservative approximation, mirror ghosts, the
/// density from the positions).
enum class Method { deck, strong };

/// Gas at rest on [0, 1] between two walls, `n` particles; `walls` gives their sections.
std::string column(int n, double t_end, const std::string& walls, double cfl = 0.5,
                   Method method = Method::deck) {
  const bool strong = method == Method::strong;
  return "[simulation]\ndimension = 1\nt_end = " + std::to_string(t_end) +
         "\ncfl = " + std::to_string(cfl) + "\nh_factor = 1.3\n" +
         (strong ? "mirror_ghosts = on\n[approximation]\ntype = conservative_cspm\n" : "") +
         "[scene]\ntype = shock_tube\nedges = 0 1\nrho = 1\np = 1\nparticles = " +
         std::to_string(n) + "\ncentred = true\nends = closed\n" +
         "[integrator]\ntype = ssp_rk3\n[stabilizers]\nlist = artificial_viscosity" +
         (strong ? " density_summation" : "") +
         "\n[boundaries]\nlist = "
         "modified_equations\n[boundary.modified_equations]\nzero_normal_velocity = true\n"
         "[output]\nframes = false\n" +
         walls;
}

struct Outcome {
  std::vector<double> x, rho, p;
  pt::ptree summary;
  std::string dir;
};

Outcome run(const std::string& text, const std::string& name) {
  Outcome r;
  r.dir = test::scratch_dir(name);
  RunOptions o;
  o.output_dir = r.dir;
  o.progress = false;
  o.threads = 1;
  const RunResult res = run_deck(Deck::from_ini_text(text, r.dir + "/deck.ini"), o);
  EXPECT_EQ(res.status, "completed") << res.message;
  for (const auto& row : test::csv_rows(r.dir + "/final.csv")) {  // x,vx,rho,p,...
    r.x.push_back(row[0]);
    r.rho.push_back(row[2]);
    r.p.push_back(row[3]);
  }
  pt::read_json(r.dir + "/summary.json", r.summary);
  return r;
}

/// Where p first falls through (p_lo + p_hi) / 2 going right (linear between particles).
double shock_position(const Outcome& r, double p_lo, double p_hi) {
  const double mid = 0.5 * (p_lo + p_hi);
  for (std::size_t i = 1; i < r.x.size(); ++i)
    if (r.p[i - 1] >= mid && r.p[i] < mid)
      return r.x[i - 1] + (mid - r.p[i - 1]) / (r.p[i] - r.p[i - 1]) * (r.x[i] - r.x[i - 1]);
  return NAN;
}

double mean_p(const Outcome& r, double a, double b) {
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < r.x.size(); ++i)
    if (r.x[i] > a && r.x[i] < b) {
      sum += r.p[i];
      ++n;
    }
  return n ? sum / n : NAN;
}

// A piston moving at u into gas at rest drives a shock of Mach number M with
// u / c0 = 2 / (gamma + 1) (M - 1 / M), p2 = 1 + 2 gamma / (gamma + 1) (M^2 - 1).
struct Pushed {
  double speed, p2;
};
Pushed rankine_hugoniot(double u) {
  const double b = (kGamma + 1) / 2 * u / kC0;  // M - 1/M
  const double m = 0.5 * (b + std::sqrt(b * b + 4));
  return {m * kC0, 1 + 2 * kGamma / (kGamma + 1) * (m * m - 1)};
}

class PistonPushed : public testing::TestWithParam<std::tuple<double, std::string>> {};

// The plateau's mean pressure over its middle half, and the shock speed from the shock's
// positions at two times (the front's width cancels in the difference). Tolerance 1 % (the
// issue's). At 0.5 m/s the deck's CSPM (measured: 0.03 %). At 2 m/s (a Mach 2.43 shock,
// p2 = 6.77) CSPM's plateau is clean but off, p2 3.7 % low and the shock 3.4 % fast at 400 to
// 1600 particles alike: its gradients do not conserve across a strong front. There the
// conservative approximation with the density from the positions (measured: speed and p2
// within 0.01 %; cfl 0.3, as at 0.5 it goes unstable at the impulsive start). Constant and table
// give the same bits.
TEST_P(PistonPushed, ShockSpeedAndPressureAreRankineHugoniots) {
  const auto& [u, law] = GetParam();
  const std::string walls =
      law == "constant"
          ? "[wall.left]\nvelocity = " + std::to_string(u) + "\nstart = 0\n"
          : "[wall.left]\nmotion = table\ntimes = 0 1\nvelocities = " + std::to_string(u) + " " +
                std::to_string(u) + "\n";
  const Pushed exact = rankine_hugoniot(u);
  const double t1 = 0.1, t2 = 0.6 / exact.speed;  // the shock at 0.6 m by t2
  const std::string name = "piston_" + law + "_" + std::to_string(int(u * 10));
  const bool strong = u > 1;
  const double cfl = strong ? 0.3 : 0.5;
  const Method method = strong ? Method::strong : Method::deck;
  const Outcome early = run(column(800, t1, walls, cfl, method), name + "_early");
  const Outcome late = run(column(800, t2, walls, cfl, method), name);
  const double x1 = shock_position(early, 1, exact.p2), x2 = shock_position(late, 1, exact.p2);
  const double speed = (x2 - x1) / (t2 - t1);
  const double piston = u * t2;
  const double p2 = mean_p(late, piston + 0.25 * (x2 - piston), x2 - 0.25 * (x2 - piston));
  std::printf("piston %s at %g m/s: shock speed %.5f (exact %.5f), p2 %.5f (exact %.5f)\n",
              law.c_str(), u, speed, exact.speed, p2, exact.p2);
  EXPECT_NEAR(speed / exact.speed, 1, 0.01);
  EXPECT_NEAR(p2 / exact.p2, 1, 0.01);
}

INSTANTIATE_TEST_SUITE_P(MotionLaws, PistonPushed,
                         testing::Combine(testing::Values(0.5, 2.0),
                                          testing::Values("constant", "table")));

// A piston withdrawn at w < 2 c0 / (gamma - 1) leaves a centred simple wave: for
// c0 - (gamma + 1) / 2 w <= xi = x / t <= c0 the gas has u = 2 / (gamma + 1) (xi - c0) and
// c = c0 + (gamma - 1) / 2 u; behind it the uniform state u = -w. rho = (c / c0)^(2/(gamma-1)).
// Tolerance (the issue's): mean |rho - rho_exact| over the gas within 2 % of rho0.
TEST(MotionLaws, WithdrawnPistonLeavesTheSimpleWave) {
  const double w = 0.5, t = 0.4;
  const Outcome r = run(column(800, t, "[wall.left]\nvelocity = -0.5\nstart = 0\n"), "withdrawn");
  double sum = 0;
  for (std::size_t i = 0; i < r.x.size(); ++i) {
    const double xi = r.x[i] / t;
    const double u = std::clamp(2 / (kGamma + 1) * (xi - kC0), -w, 0.0);
    const double c = kC0 + (kGamma - 1) / 2 * u;
    sum += std::abs(r.rho[i] - std::pow(c / kC0, 2 / (kGamma - 1)));
  }
  const double l1 = sum / double(r.x.size());
  std::printf("withdrawn piston at %g m/s, t = %g s: mean |rho - rho_exact| = %.5f\n", w, t, l1);
  EXPECT_LT(l1, 0.02);
}

// Lagrange's ballistic problem: a piston of mass M per unit area pushed by a column of gas at
// rest into vacuum follows M du/dt = p0 (1 - (gamma - 1) u / (2 c0))^(2 gamma / (gamma - 1))
// until the rarefaction, reflected at the far wall (x = 0), returns: after 2 L / c0 = 1.69 s.
// Its velocity at three times within 1 % (the issue's) of that ODE's (RK4, 1e4 steps).
TEST(MotionLaws, FreePistonFollowsLagrangesBallisticSolution) {
  const double mass = 1;
  const Outcome r =
      run(column(800, 0.9, "[wall.right]\nmotion = free_piston\nmass = 1\n"), "free_piston");
  const auto rhs = [&](double u) {
    return 1 / mass * std::pow(1 - (kGamma - 1) * u / (2 * kC0), 2 * kGamma / (kGamma - 1));
  };
  const auto exact = [&](double t) {
    double u = 0;
    const int n = 10000;
    const double h = t / n;
    for (int k = 0; k < n; ++k) {
      const double k1 = rhs(u), k2 = rhs(u + h / 2 * k1), k3 = rhs(u + h / 2 * k2),
                   k4 = rhs(u + h * k3);
      u += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    return u;
  };
  // The trajectory file: t, shift_1, velocity_1, p_front, p_back per step.
  const std::string csv = test::read_text(r.dir + "/free_piston_right.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t,shift_1,velocity_1,p_front,p_back") << r.dir;
  const auto rows = test::csv_rows(r.dir + "/free_piston_right.csv");
  for (const double t : {0.3, 0.6, 0.9}) {
    const auto it = std::lower_bound(rows.begin(), rows.end(), t,
                                     [](const auto& row, double v) { return row[0] < v - 1e-12; });
    ASSERT_NE(it, rows.end());
    const double u = (*it)[2], ue = exact((*it)[0]);
    std::printf("free piston at t = %.4f s: u = %.5f, exact %.5f\n", (*it)[0], u, ue);
    EXPECT_NEAR(u / ue, 1, 0.01) << "t = " << t;
  }
  const auto& walls = r.summary.get_child("walls");
  EXPECT_EQ(walls.back().second.get<std::string>("motion"), "free_piston");
  EXPECT_EQ(walls.back().second.get<std::string>("trajectory"), "free_piston_right.csv");
}

// An oscillating piston, a (1 - cos(2 pi f t)) with a = 2.5 cm into the gas and f = 0.25 Hz,
// for 10.5 periods (ending at its deepest): the run stays stable, and the energy it put in (minus
// the gas's work on it, from the live wall state) matches the gas's energy change within 1 %
// (the tolerance). Measured: 0.3 % at cfl = 0.25, 1.35 % at cfl = 0.5 (the step's
// error), 0.75 % with 800 particles at cfl = 0.5. At f = 0.5 to 1 Hz this closed 1 m tube (its
// lowest mode 0.59 Hz) rings into shocks and stays stable (runs of 30 s, 400 and 800 particles).
TEST(MotionLaws, HarmonicPistonsWorkIsTheGasEnergyChange) {
  const Outcome r =
      run(column(400, 42, "[wall.right]\nmotion = harmonic\namplitude = -0.025\nfrequency = 0.25\n",
                 0.25),
          "harmonic");
  const auto& e = r.summary.get_child("conservation.energy");
  const double change = e.get<double>("final") - e.get<double>("initial");
  const double put_in = -e.get<double>("wall_work");
  std::printf("harmonic piston: energy put in %.6f, gas energy change %.6f\n", put_in, change);
  EXPECT_GT(put_in, 0.04);  // the stroke (5 % of the column) does work at p ~ 1
  EXPECT_NEAR(change / put_in, 1, 0.01);
}

}  // namespace
}  // namespace cspm
