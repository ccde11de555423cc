// End to end with issue 29's plugins (METHOD.md section 8) on the 1D tube: the shipped conductivity
// and conservative decks' accuracy and energy balance (the latter with the Riemann-solver pair
// pressure too, and its own deck at 400 and 3200 particles), the recommended deck, a breakdown
// inside a stabilizer as an instability, thread independence of the dissipation.
#include <gtest/gtest.h>

#include <boost/property_tree/json_parser.hpp>
#include <string>
#include <utility>

#include "support.hpp"

namespace cspm {
namespace {

namespace pt = boost::property_tree;
const std::string kDecks = std::string(CSPM_SOURCE_DIR) + "/share/decks/";

int run(const std::string& deck, const std::string& dir, const std::string& args = "") {
  return test::run_command(std::string(CSPM_PROGRAM) + " run " + kDecks + deck + " -o " + dir +
                           " --no-progress -q " + args);
}

pt::ptree summary(const std::string& dir) {
  pt::ptree t;
  pt::read_json(dir + "/summary.json", t);
  return t;
}

/// The tube's figures in dir/summary.json, of a run that must have completed.
struct TubeFigures {
  double error;  // mean |rho - rho_exact| over the window
  double drift;  // relative energy drift
};
TubeFigures completed_tube(const std::string& dir) {
  const auto s = summary(dir);
  EXPECT_EQ(s.get<std::string>("status"), "completed") << dir;
  return {s.get<double>("exact_riemann.mean_abs_error.rho"),
          s.get<double>("conservation.energy.relative_drift")};
}

TEST(DissipationDecks, ConductivityDeckMatchesItsValidation) {
  // docs/validation/accuracy_tube.md: 5.47e-3 at 400 particles with the deck's dt (the
  // recommended deck: 5.39e-3). Bound 5.7e-3: 4 % above, so a change that spreads the contact
  // (the pressure signal gives 6.0e-3) fails; the energy drift stays that of the viscosity
  // alone (|drift| 1.7e-5 there), the conductivity conserving it pairwise: bound 1e-4.
  const std::string dir = test::scratch_dir("tube_conductivity");
  ASSERT_EQ(run("shock_tube_1d_conductivity.ini", dir), 0);
  const auto [e, drift] = completed_tube(dir);
  std::printf("cspm + av + conductivity: mean |rho - rho_exact| over |x| <= 0.35 = %.4g\n", e);
  EXPECT_LE(e, 5.7e-3);
  EXPECT_LT(std::abs(drift), 1e-4);
}

TEST(DissipationDecks, FixedWallConductivityDeckKeepsTheReflectedPressure) {
  // docs/validation/accuracy_tube.md: at 1600 particles (cfl 0.2) p2/p1 = 2.1611 against the
  // exact 2.1610 (the viscosity alone: 2.1673) and an energy drift of 6e-6 (alone: 1.2e-3).
  // Bounds 1.5e-3 and 4e-4: several times the measured, below what the viscosity alone gives.
  const std::string dir = test::scratch_dir("fixed_wall_conductivity");
  ASSERT_EQ(run("shock_tube_1d_fixed_wall_conductivity.ini", dir,
                "--set simulation.dt= --set simulation.cfl=0.2 --set 'scene.particles=1280 320' "
                "--set output.times="),
            0);
  const auto s = summary(dir);
  EXPECT_EQ(s.get<std::string>("status"), "completed");
  const double ratio = s.get<double>("reflection_probe.p2_over_p1_measured");
  std::printf("fixed wall, av + conductivity, 1600 particles: p2/p1 = %.5f (exact 2.16104)\n",
              ratio);
  EXPECT_NEAR(ratio, 2.16104, 1.5e-3);
  EXPECT_LT(std::abs(s.get<double>("conservation.energy.relative_drift")), 4e-4);
}

TEST(DissipationDecks, ConservativeDeckConservesEnergy) {
  // The bound for the conservative approximation is an energy drift <= 1e-4 on the
  // tube; the semi-discrete equations conserve it exactly (METHOD.md Eq. K4), so what is left is
  // SSP-RK3's error: 1.7e-7 measured. Bound 1e-6: 6 x that, and 17 x below CSPM's 1.7e-5 on the
  // same deck. Accuracy: 5.68e-3 measured (docs/validation/accuracy_tube.md), bound 4 % above.
  const std::string dir = test::scratch_dir("tube_conservative");
  ASSERT_EQ(run("shock_tube_1d_conservative.ini", dir), 0);
  const auto [e, drift] = completed_tube(dir);
  std::printf("conservative_cspm + av: energy drift %.3g, mean |rho - rho_exact| %.4g\n", drift, e);
  EXPECT_LT(std::abs(drift), 1e-6);
  EXPECT_LE(e, 5.9e-3);
  EXPECT_EQ(summary(dir).get<double>("statistics.conservative_cspm_fallbacks_total"), 0.0);
}

TEST(DissipationDecks, RecommendedDeckBeatsThePapersAtItsStep) {
  // share/decks/shock_tube_1d_recommended.ini (docs/validation/accuracy_tube.md, "The measured
  // front"): at 400 particles 4.571e-3 measured in 72 steps at cfl 2 (the paper's deck: 5.39e-3
  // in 400 steps). Bound 4.75e-3, 4 % above, below the same configuration at h = 1.3
  // (5.67e-3); the energy drift is SSP-RK3's at a large step (-4.0e-5 measured): bound 1e-4,
  // the issue's, which CSPM's drift does not meet at larger resolutions. The step count bounds
  // the step choice: cfl 0.3 takes 473 steps.
  const std::string dir = test::scratch_dir("tube_recommended");
  ASSERT_EQ(run("shock_tube_1d_recommended.ini", dir, "--set output.times="), 0);
  const auto [e, drift] = completed_tube(dir);
  std::printf("the recommended deck: mean |rho - rho_exact| %.4g, energy drift %.3g\n", e, drift);
  EXPECT_LE(e, 4.75e-3);
  EXPECT_LT(std::abs(drift), 1e-4);
  EXPECT_LE(summary(dir).get<double>("steps"), 80);
}

TEST(DissipationDecks, RiemannSolverOnTheConservativeTubeMatchesItsValidation) {
  // The conservative deck with the Riemann-solver pair pressure in place of the viscosity
  // (METHOD.md section 8.5): 5.449e-3 measured at 400 particles (docs/validation/
  // accuracy_tube.md; every pair reconstructed: 5.94e-3, first order: 9.65e-3). Bound 5.7e-3,
  // 4.6 % above, below both of those; the energy drift is the integrator's (4.4e-8; the pair
  // terms conserve, Eq. G5): bound 1e-6 as for the viscosity.
  const std::string dir = test::scratch_dir("tube_riemann");
  ASSERT_EQ(run("shock_tube_1d_conservative.ini", dir,
                "--set 'stabilizers.list=initial_smoothing riemann_solver' --set output.times="),
            0);
  const auto [e, drift] = completed_tube(dir);
  std::printf(
      "conservative_cspm + riemann_solver: energy drift %.3g, mean |rho - rho_exact| %.4g\n", drift,
      e);
  EXPECT_LE(e, 5.7e-3);
  EXPECT_LT(std::abs(drift), 1e-6);
}

/// The Riemann deck with `sets` at 400 and 3200 particles: its mean density error against the
/// exact solution within `bound_400` and `bound_3200`, and an energy drift that is the
/// integrator's (6e-8 to 2e-7 measured; bound 1e-6 as for the other conservative decks).
void expect_riemann_deck(const std::string& label, const std::string& sets, double bound_400,
                         double bound_3200) {
  for (const auto& [particles, bound] :
       {std::pair<std::string, double>{"320 80", bound_400}, {"2560 640", bound_3200}}) {
    const std::string dir = test::scratch_dir("tube_riemann_deck");
    ASSERT_EQ(run("shock_tube_1d_riemann.ini", dir,
                  "--set 'scene.particles=" + particles + "' " + sets +
                      " --set output.times= --set output.frames=false"),
              0);
    const auto [e, drift] = completed_tube(dir);
    std::printf("%s, %s particles: mean |rho - rho_exact| %.4g, energy drift %.3g\n", label.c_str(),
                particles.c_str(), e, drift);
    EXPECT_LE(e, bound) << label << ", " << particles;
    EXPECT_LT(std::abs(drift), 1e-6) << label << ", " << particles;
  }
}

TEST(DissipationDecks, RiemannDeckMatchesItsValidationAt400And3200) {
  // share/decks/shock_tube_1d_riemann.ini (docs/validation/accuracy_tube.md, "The start-up at
  // the jump"): 4.41e-3 at 400 particles and 5.55e-4 at 3200 measured. Bounds 4.6e-3 and
  // 5.8e-4, 4 % above: below the same scheme at the other decks' h = 1.3 spacings (5.30e-3,
  // 6.71e-4) and below the recommended shock_tube_1d.ini (5.39e-3, 8.88e-4), so a change that
  // widens the start-up again fails.
  expect_riemann_deck("riemann deck", "", 4.6e-3, 5.8e-4);
}

TEST(DissipationDecks, IsentropicStartOnTheRiemannDeckAt400And3200) {
  // The Riemann deck with its initial smoothing on each side's own spacing and along each side's
  // isentrope (METHOD.md 8.8, Eq. I1-I2; accuracy_tube.md, "The start-up, particle by
  // particle"): 4.114e-3 at 400 particles and 5.259e-4 at 3200 measured, the contact's part
  // halved. Bounds 4.3e-3 and 5.45e-4, 4.5 % and 3.6 % above: below the deck's own 4.41e-3 and
  // 5.55e-4, so the test fails if the start no longer gains.
  expect_riemann_deck("riemann deck, isentropic start",
                      "--set stabilizer.initial_smoothing.spacing=own"
                      " --set stabilizer.initial_smoothing.isentropic=true",
                      4.3e-3, 5.45e-4);
}

TEST(DissipationDecks, LateSummationStartOnTheRiemannDeckAt400And3200) {
  // The Riemann deck with the first density summation, and so its calibration, at step 26
  // (METHOD.md 8.6, Eq. D3; accuracy_tube.md, "A later calibration of the summation"): 4.026e-3
  // at 400 particles and 5.068e-4 at 3200 measured, the contact's part halved, u kept (the drift
  // the integrator's). Bounds 4.2e-3 and 5.3e-4, 4.3 % and 4.6 % above: below the deck's own
  // 4.41e-3 and 5.55e-4, so the test fails if the later calibration no longer gains.
  expect_riemann_deck("riemann deck, summation from step 26",
                      "--set stabilizer.density_summation.start=26", 4.2e-3, 5.3e-4);
}

TEST(DissipationDecks, BreakdownInAStabilizersSearchIsAnInstability) {
  // The Riemann deck with free ends (a free surface to the pairwise pressure: accuracy_tube.md's
  // stability map) breaks down in step 249, where density_summation searches its own
  // neighbours. That is the run going unstable (exit 3, the last good state written), not an
  // internal error, and no postprocessor's complaint about the broken state replaces it.
  const std::string dir = test::scratch_dir("tube_riemann_free_ends");
  EXPECT_EQ(run("shock_tube_1d_riemann.ini", dir,
                "--set scene.ends=free --set simulation.cfl=0.2 --set output.frames=false"),
            3);
  const auto s = summary(dir);
  EXPECT_EQ(s.get<std::string>("status"), "unstable");
  EXPECT_NE(s.get<std::string>("message").find("non-finite"), std::string::npos)
      << s.get<std::string>("message");
}

TEST(DissipationDecks, OneAndTwoThreadsGiveTheSameFile) {
  // The reconstructed viscosity with its switch and the conductivity: each particle's sums are
  // formed by one thread in row order and the switch's statistics by reduce, so final.csv is
  // the same byte for byte.
  const std::string a = test::scratch_dir("dissipation_t1"),
                    b = test::scratch_dir("dissipation_t2");
  const std::string set =
      "--set 'stabilizers.list=initial_smoothing reconstructed_viscosity artificial_conductivity' "
      "--set stabilizer.reconstructed_viscosity.switch=morris_monaghan ";
  ASSERT_EQ(run("shock_tube_1d.ini", a, set + "--threads 1"), 0);
  ASSERT_EQ(run("shock_tube_1d.ini", b, set + "--threads 2"), 0);
  const std::string csv = test::read_text(a + "/final.csv");
  ASSERT_GT(csv.size(), 1000u);
  EXPECT_EQ(csv, test::read_text(b + "/final.csv"));
  const auto sa = summary(a), sb = summary(b);
  EXPECT_EQ(sa.get<double>("statistics.reconstructed_viscosity_switch_mean_alpha"),
            sb.get<double>("statistics.reconstructed_viscosity_switch_mean_alpha"));
  EXPECT_GT(sa.get<double>("statistics.reconstructed_viscosity_switch_max_alpha"), 0.1);
  // The conservative approximation's two passes likewise.
  const std::string c = test::scratch_dir("conservative_t1"),
                    d = test::scratch_dir("conservative_t2");
  ASSERT_EQ(run("shock_tube_1d_conservative.ini", c, "--threads 1"), 0);
  ASSERT_EQ(run("shock_tube_1d_conservative.ini", d, "--threads 2"), 0);
  EXPECT_EQ(test::read_text(c + "/final.csv"), test::read_text(d + "/final.csv"));
}

}  // namespace
}  // namespace cspm
