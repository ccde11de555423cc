// End to end on the wall decks (share/decks/shock_tube_1d_*wall*.ini, _no_stabilizer): shock
// reflection from fixed and receding walls against the exact reflected states, conservation,
// no particle through a wall, the walls frames (walls.pvd) of moving walls, and detection of the
// unstable run.
#include <gtest/gtest.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/xml_parser.hpp>
#include <cmath>
#include <filesystem>
#include <utility>
#include <vector>

#include "support.hpp"

namespace cspm {
namespace {

namespace pt = boost::property_tree;
namespace fs = std::filesystem;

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

// zero_normal_velocity stops the wall layer inelastically; with heat = true (Eq. B1) the kinetic
// energy it takes away stays in the gas. On the conservative approximation, whose own drift is
// the integrator's (1e-8 .. 1e-6 on the tube), the wall's loss is what remains: measured -3.0e-4
// lost, +3.4e-6 with heat at 400 particles. The bounds sit a factor 3-6 from those figures.
TEST(FixedWall, ZeroNormalVelocityWithHeatKeepsTheEnergy) {
  for (const bool heat : {false, true}) {
    const auto s = run("shock_tube_1d_fixed_wall.ini", heat ? "wall_zn_heat" : "wall_zn_lost",
                       "--set boundaries.list=zero_normal_velocity --set output.frames=false "
                       "--set approximation.type=conservative_cspm --set simulation.h_factor=1.1 "
                       "--set simulation.mirror_ghosts=on --set simulation.dt= "
                       "--set simulation.cfl=0.2 --set boundary.zero_normal_velocity.heat=" +
                           std::string(heat ? "true" : "false"));
    ASSERT_EQ(s.get<std::string>("status"), "completed");
    EXPECT_GT(s.get<double>("statistics.zero_normal_velocity_normal_velocity_corrections"), 1000);
    const double drift = s.get<double>("conservation.energy.relative_drift");
    if (heat)
      EXPECT_LT(std::abs(drift), 2e-5);
    else
      EXPECT_LT(drift, -1e-4);
  }
}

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

struct WallsFrame {
  double t;          // its time in walls.pvd
  std::string file;  // its name there
  vtkSmartPointer<vtkUnstructuredGrid> grid;
};

/// The frames walls.pvd of the run in dir lists, read back; each must carry its time as
/// TimeValue and list the same walls, in order, as summary.json.
std::vector<WallsFrame> read_walls_frames(const std::string& dir, const pt::ptree& summary) {
  pt::ptree pvd;
  pt::read_xml(dir + "/walls.pvd", pvd);
  std::vector<WallsFrame> out;
  for (const auto& [k, v] : pvd.get_child("VTKFile.Collection")) {
    if (k != "DataSet") continue;
    WallsFrame f{v.get<double>("<xmlattr>.timestep"), v.get<std::string>("<xmlattr>.file"), {}};
    const std::string file = dir + "/" + f.file;
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    reader->SetFileName(file.c_str());
    reader->Update();
    f.grid = reader->GetOutput();
    vtkDataArray* time = f.grid->GetFieldData()->GetArray("TimeValue");
    EXPECT_TRUE(time && time->GetComponent(0, 0) == f.t) << file;
    auto* name = vtkStringArray::SafeDownCast(f.grid->GetCellData()->GetAbstractArray("name"));
    EXPECT_TRUE(name) << file;
    vtkIdType c = 0;
    for (const auto& [key, w] : summary.get_child("walls"))
      EXPECT_EQ(name && c < name->GetNumberOfValues() ? name->GetValue(c++) : "(missing)",
                w.get<std::string>("name"))
          << file;
    EXPECT_EQ(f.grid->GetNumberOfCells(), c) << file;
    out.push_back(f);
  }
  return out;
}

/// The position (x) of the 1D wall `cell` of a walls frame and its velocity.
std::pair<double, double> wall_state(const WallsFrame& f, vtkIdType cell) {
  vtkNew<vtkIdList> ids;
  f.grid->GetCellPoints(cell, ids);
  return {f.grid->GetPoint(ids->GetId(0))[0],
          f.grid->GetPointData()->GetArray("velocity")->GetComponent(ids->GetId(0), 0)};
}

TEST(MovingWall, WallsFramesHoldTheWallAtEveryFrameTime) {
  std::string dir;
  const auto s = run("shock_tube_1d_moving_wall_0p7.ini", "wall_0p7_vtu",
                     "--set simulation.t_end=0.5", 0, &dir);
  const auto frames = read_walls_frames(dir, s);
  const std::vector<double> times = {0, 0.3, 0.4, 0.45, 0.5};  // [output] times up to t_end
  ASSERT_EQ(frames.size(), times.size());
  const pt::ptree& right = s.get_child("walls").back().second;
  const double x0 = right.get_child("point").front().second.get_value<double>();
  const double start = right.get<double>("start_time");
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const WallsFrame& f = frames[k];
    EXPECT_EQ(f.t, times[k]);
    EXPECT_EQ(f.file, "walls_0000" + std::to_string(k) + ".vtu");  // the particle frame's NNNNN
    // point + shift(t): the constant law moves it at 0.7 m/s from the shock's arrival; 1e-12:
    // rounding of x0 + v (t - start).
    const auto [x, v] = wall_state(f, 1);
    const double moved = std::max(0.0, f.t - start);
    EXPECT_NEAR(x, x0 + 0.7 * moved, 1e-12) << "t = " << f.t;
    EXPECT_EQ(v, moved > 0 ? 0.7 : 0.0) << "t = " << f.t;
    auto* treatments =
        vtkStringArray::SafeDownCast(f.grid->GetCellData()->GetAbstractArray("treatments"));
    ASSERT_TRUE(treatments);
    EXPECT_EQ(treatments->GetValue(1), "zero_normal_velocity");
  }
  EXPECT_GT(frames.back().t, start);  // the last frame has the wall moved
}

TEST(MovingWall, HarmonicWallMovesBetweenFramesAsItsLawSays) {
  std::string dir;
  const auto s =
      run("shock_tube_1d_fixed_wall.ini", "wall_harmonic_vtu",
          "--set wall.right.motion=harmonic --set wall.right.amplitude=-0.025 "
          "--set wall.right.frequency=0.25 --set simulation.t_end=0.6 --set 'output.times=0.2 0.4'",
          0, &dir);
  ASSERT_EQ(s.get<std::string>("status"), "completed");
  const auto frames = read_walls_frames(dir, s);
  ASSERT_EQ(frames.size(), 4u);  // t = 0, 0.2, 0.4, 0.6
  const double x0 = wall_state(frames[0], 1).first;
  const double omega = 2 * std::acos(-1.0) * 0.25;
  for (const WallsFrame& f : frames) {
    // a (1 - cos(omega t)), a omega sin(omega t); 1e-12: rounding of the law and the sum.
    const auto [x, v] = wall_state(f, 1);
    EXPECT_NEAR(x, x0 - 0.025 * (1 - std::cos(omega * f.t)), 1e-12) << "t = " << f.t;
    EXPECT_NEAR(v, -0.025 * omega * std::sin(omega * f.t), 1e-12) << "t = " << f.t;
    EXPECT_EQ(wall_state(f, 0).first, wall_state(frames[0], 0).first);  // the left stays
  }
  EXPECT_LT(wall_state(frames.back(), 1).first, x0 - 0.01);  // moved in by 1 cm by t = 0.6
}

TEST(MovingWall, NoWallsFilesWithoutFramesNorFromAnEarlierRun) {
  std::string dir;
  run("shock_tube_1d_moving_wall_0p7.ini", "wall_no_frames", "--set simulation.t_end=0.1", 0, &dir);
  ASSERT_TRUE(fs::exists(dir + "/walls.pvd"));
  ASSERT_TRUE(fs::exists(dir + "/walls_00001.vtu"));
  // The same folder again with frames = false: the earlier run's walls files are removed and
  // none are written.
  const std::string again =
      std::string(CSPM_PROGRAM) + " run " + CSPM_SOURCE_DIR +
      "/share/decks/shock_tube_1d_moving_wall_0p7.ini -o " + dir +
      " --no-progress -q --set simulation.t_end=0.1 --set output.frames=false";
  std::string out;
  ASSERT_EQ(test::run_command(again, &out), 0) << out;
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().rfind("walls", 0), std::string::npos) << e.path();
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
