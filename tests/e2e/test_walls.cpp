// End to end on the wall decks (share/decks/shock_tube_1d_*wall*.ini, _no_stabilizer): shock
// reflection from fixed and receding walls against the exact reflected states, conservation,
// no particle through a wall, and detection of the unstable run.
#include <gtest/gtest.h>
#include <vtkNew.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/xml_parser.hpp>
#include <filesystem>

#include "support.hpp"

namespace cspm {
namespace {

namespace pt = boost::property_tree;

/// Runs the deck into test::scratch_dir(name) (its path goes to *dir if given).
pt::ptree run(const std::string& deck, const std::string& name, const std::string& args,
              int expected_exit = 0, std::string* out_dir = nullptr) {
  const std::string dir = test::scratch_dir(name);
  if (out_dir) *out_dir = dir;
  std::string out;
  const int code =
      test::run_command(std::string(CSPM_PROGRAM) + " run " + CSPM_SOURCE_DIR "/share/decks/" +
                            deck + " -o " + dir + " --no-progress -q " + args,
                        &out);
  EXPECT_EQ(code, expected_exit) << out;
  pt::ptree t;
  pt::read_json(dir + "/summary.json", t);
  return t;
}

struct Case {
  std::string boundary, stabilizers, extra = "";
};
void PrintTo(const Case& c, std::ostream* os) {
  *os << c.boundary << " + " << c.stabilizers << " " << c.extra;
}

// Velocity smoothing as the only stabilizer holds a wall only with the mirror ghosts (a
// one-sided Shepard average leaves the wall layer free to ring) and only in a narrow band of h'
// (docs/validation/shock_tube_1d_fixed_wall.md): 0.68 h goes unstable with zero_normal_velocity,
// 0.70 h is 2.7 % low.
const std::string kSmoothingAlone =
    "--set stabilizer.velocity_smoothing.h_factor=0.69 --set simulation.mirror_ghosts=on";

class FixedWall : public testing::TestWithParam<Case> {};

// p2/p1 within 2 % of the exact 2.1610 (Eq. 7); the paper measured 2.08 and 2.12. Measured as
// the reflection probe says (mean over the middle of the exact plateau, averaged in time).
TEST_P(FixedWall, ReflectedPressureRatioWithinTwoPercent) {
  const Case c = GetParam();
  const auto s = run("shock_tube_1d_fixed_wall.ini", "wall_" + c.boundary,
                     "--set boundaries.list=" + c.boundary +
                         " --set \"stabilizers.list=" + c.stabilizers + "\" " + c.extra);
  ASSERT_EQ(s.get<std::string>("status"), "completed");  // so no particle crossed a wall
  const double exact = s.get<double>("reflection_probe.p2_over_p1_exact");
  const double measured = s.get<double>("reflection_probe.p2_over_p1_measured");
  EXPECT_NEAR(exact, 2.1610, 1e-4);
  EXPECT_NEAR(s.get<double>("reflection_probe.p1_measured"), 0.42935, 0.01 * 0.42935);
  EXPECT_NEAR(measured / exact, 1.0, 0.02) << c.boundary << " + " << c.stabilizers;
  EXPECT_EQ(s.get<double>("conservation.mass.relative_drift"), 0.0);
  // Energy: CSPM's non-conservative gradients, the wall treatments and the smoothing each move
  // total energy a little; measured drifts are 3e-5 .. 3e-3 over 1000 steps with artificial
  // viscosity, and -7.3e-3 .. -7.8e-3 with velocity smoothing alone (Eq. 31 removes kinetic
  // energy and heats nothing), so 1 % would flag a real leak (a particle through the wall, a
  // wall doing work) without flaking.
  EXPECT_LT(std::abs(s.get<double>("conservation.energy.relative_drift")), 0.01);
  std::printf("%s + %s: p2/p1 = %.4f (exact %.4f), energy drift %.2e\n", c.boundary.c_str(),
              c.stabilizers.c_str(), measured, exact,
              s.get<double>("conservation.energy.relative_drift"));
}

INSTANTIATE_TEST_SUITE_P(
    Treatments, FixedWall,
    testing::Values(
        Case{"modified_equations", "initial_smoothing artificial_viscosity"},
        Case{"zero_normal_velocity", "initial_smoothing artificial_viscosity"},
        Case{"elastic_impact", "initial_smoothing artificial_viscosity"},
        Case{"modified_equations", "initial_smoothing artificial_viscosity velocity_smoothing"},
        Case{"zero_normal_velocity", "initial_smoothing artificial_viscosity velocity_smoothing"},
        Case{"elastic_impact", "initial_smoothing artificial_viscosity velocity_smoothing"},
        Case{"modified_equations", "initial_smoothing velocity_smoothing", kSmoothingAlone},
        Case{"zero_normal_velocity", "initial_smoothing velocity_smoothing", kSmoothingAlone},
        Case{"elastic_impact", "initial_smoothing velocity_smoothing", kSmoothingAlone}),
    [](const auto& info) {
      const std::string& st = info.param.stabilizers;
      return info.param.boundary + (st.find("velocity") == std::string::npos     ? "_av"
                                    : st.find("artificial") == std::string::npos ? "_vs"
                                                                                 : "_av_vs");
    });

TEST(MovingWall, RecedingAt0p2WithinThreePercent) {
  const auto s = run("shock_tube_1d_moving_wall_0p2.ini", "wall_0p2", "");
  ASSERT_EQ(s.get<std::string>("status"), "completed");
  const double exact = s.get<double>("reflection_probe.p2_over_p1_exact");
  EXPECT_NEAR(exact, 1.7382, 1e-4);  // reflect_from_wall; the paper reports about 1.72
  EXPECT_NEAR(s.get<double>("reflection_probe.p2_over_p1_measured") / exact, 1.0, 0.03);
  // The wall starts when the shock arrives (exactly at 0.4041 s; the smeared front triggers a
  // few steps early).
  const double start = s.get_child("walls").back().second.get<double>("start_time");
  EXPECT_NEAR(start, s.get<double>("reflection_probe.t_arrival_exact"), 0.015);
  // Energy: the gas works on the receding wall (1.6 % of the total by t = 0.6 s); net of that
  // work the drift is 0.2 %. The work is estimated from the pressure of the particle next to
  // the wall, half a spacing off the face, hence a bound of 0.5 % rather than round-off.
  EXPECT_GT(s.get<double>("conservation.energy.wall_work"), 0.01);
  EXPECT_LT(std::abs(s.get<double>("conservation.energy.relative_drift_net_of_wall_work")), 0.005);
}

TEST(MovingWall, RecedingAt0p7HasNoReflectedShock) {
  const auto s = run("shock_tube_1d_moving_wall_0p7.ini", "wall_0p7", "");
  ASSERT_EQ(s.get<std::string>("status"), "completed");
  EXPECT_FALSE(s.get<bool>("reflection_probe.reflected_shock_exists"));
  EXPECT_LE(s.get<double>("reflection_probe.p_wall_max_over_p1"), 1.05);
}

TEST(MovingWall, WallsFileHasTheWallAtEveryFrame) {
  std::string dir;
  run("shock_tube_1d_moving_wall_0p7.ini", "wall_0p7_vtu", "--set simulation.t_end=0.5", 0, &dir);
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  const std::string file = dir + "/walls.vtu";
  reader->SetFileName(file.c_str());
  reader->Update();
  // Two walls at the 5 frame times (t = 0, 0.3, 0.4, 0.45, 0.5), one vertex each in 1D.
  EXPECT_EQ(reader->GetOutput()->GetNumberOfPoints(), 10);
}

TEST(Unstable, NoStabilizerIsDetectedBeforePointOneSecond) {
  std::string dir;
  const auto s = run("shock_tube_1d_no_stabilizer.ini", "no_stabilizer", "", 3, &dir);
  EXPECT_EQ(s.get<std::string>("status"), "unstable");
  EXPECT_LT(s.get<double>("instability.time"), 0.1);
  EXPECT_FALSE(s.get<std::string>("instability.reason").empty());
  pt::ptree pvd;
  pt::read_xml(dir + "/particles.pvd", pvd);
  double last = -1;
  for (const auto& [k, v] : pvd.get_child("VTKFile.Collection"))
    if (k == "DataSet") last = v.get<double>("<xmlattr>.timestep");
  EXPECT_NEAR(last, s.get<double>("instability.time"), 1e-12);  // the last good frame
}

}  // namespace
}  // namespace cspm
