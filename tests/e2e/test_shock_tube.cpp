// End to end on the paper's 1D tube (share/decks/shock_tube_1d.*): accuracy against the exact
// Riemann solution, INI/XML identity, thread independence, and the files ParaView reads.
#include <gtest/gtest.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/xml_parser.hpp>
#include <filesystem>
#include <fstream>

#include "support.hpp"

namespace cspm {
namespace {

namespace pt = boost::property_tree;
const std::string kDecks = std::string(CSPM_SOURCE_DIR) + "/share/decks/";

/// Runs `cspm run DECK -o DIR ARGS`; returns the exit code.
int run(const std::string& deck, const std::string& dir, const std::string& args = "",
        std::string* out = nullptr) {
  return test::run_command(
      std::string(CSPM_PROGRAM) + " run " + kDecks + deck + " -o " + dir + " --no-progress " + args,
      out);
}

pt::ptree summary(const std::string& dir) {
  pt::ptree t;
  pt::read_json(dir + "/summary.json", t);
  return t;
}

double rho_error(const std::string& dir) {
  return summary(dir).get<double>("exact_riemann.mean_abs_error.rho");
}

// The bound: at most 1.0e-2 for cspm + artificial viscosity (the book code this tube
// comes from gets 1.24e-2); the figures are printed for the closing note.
TEST(ShockTube, CspmWithArtificialViscosityMeetsAccuracyBound) {
  const std::string dir = test::scratch_dir("tube_cspm");
  // The deck: cspm, initial smoothing (Eq. 32, once), then artificial viscosity every step.
  ASSERT_EQ(run("shock_tube_1d.ini", dir, "--set approximation.type=cspm"), 0);
  const auto s = summary(dir);
  const std::string text = test::read_text(dir + "/summary.json");
  EXPECT_NE(text.find("\"name\": \"artificial_viscosity\""), std::string::npos);
  EXPECT_NE(text.find("\"name\": \"cspm\""), std::string::npos);
  EXPECT_EQ(s.get<std::string>("status"), "completed");
  EXPECT_GT(s.get<long>("exact_riemann.particles_in_window"), 200);
  const double e = rho_error(dir);
  std::printf("cspm + artificial_viscosity: mean |rho - rho_exact| over |x| <= 0.35 = %.4g\n", e);
  EXPECT_LE(e, 1.0e-2);
  EXPECT_EQ(s.get<double>("conservation.mass.relative_drift"), 0.0);  // masses never change
}

TEST(ShockTube, SphWithArtificialViscosityForComparison) {
  const std::string dir = test::scratch_dir("tube_sph");
  ASSERT_EQ(run("shock_tube_1d.ini", dir, "--set approximation.type=sph"), 0);
  const double e = rho_error(dir);
  std::printf("sph + artificial_viscosity: mean |rho - rho_exact| over |x| <= 0.35 = %.4g\n", e);
  EXPECT_LE(e, 1.24e-2);  // no worse than the book code
}

TEST(ShockTube, IniAndXmlGiveByteIdenticalResults) {
  const std::string a = test::scratch_dir("tube_ini"), b = test::scratch_dir("tube_xml");
  ASSERT_EQ(run("shock_tube_1d.ini", a), 0);
  ASSERT_EQ(run("shock_tube_1d.xml", b), 0);
  const std::string csv = test::read_text(a + "/final.csv");
  ASSERT_GT(csv.size(), 1000u);
  EXPECT_EQ(csv, test::read_text(b + "/final.csv"));
}

TEST(ShockTube, OneAndTwoThreadsAgree) {
  const std::string a = test::scratch_dir("tube_t1"), b = test::scratch_dir("tube_t2");
  ASSERT_EQ(run("shock_tube_1d.ini", a, "--threads 1"), 0);
  ASSERT_EQ(run("shock_tube_1d.ini", b, "--threads 2"), 0);
  EXPECT_EQ(summary(a).get<int>("threads"), 1);
  EXPECT_EQ(summary(b).get<int>("threads"), 2);
  // Every sum runs over a fixed neighbour order per particle, so the results are identical;
  // the contract is agreement to round-off, which is what is asserted (1e-12 relative).
  std::ifstream fa(a + "/final.csv"), fb(b + "/final.csv");
  std::string la, lb;
  std::getline(fa, la);
  std::getline(fb, lb);
  long rows = 0;
  while (std::getline(fa, la) && std::getline(fb, lb)) {
    std::stringstream sa(la), sb(lb);
    std::string xa, xb;
    while (std::getline(sa, xa, ',') && std::getline(sb, xb, ','))
      EXPECT_NEAR(std::stod(xa), std::stod(xb), 1e-12 * (1 + std::abs(std::stod(xa))));
    ++rows;
  }
  EXPECT_EQ(rows, 400);
}

TEST(ShockTube, FramesReadBackWithVtkReader) {
  const std::string dir = test::scratch_dir("tube_vtk");
  ASSERT_EQ(run("shock_tube_1d.ini", dir), 0);
  pt::ptree pvd;
  pt::read_xml(dir + "/particles.pvd", pvd);
  std::vector<double> times;
  for (const auto& [k, v] : pvd.get_child("VTKFile.Collection")) {
    if (k != "DataSet") continue;
    times.push_back(v.get<double>("<xmlattr>.timestep"));
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    reader->SetFileName((dir + "/" + v.get<std::string>("<xmlattr>.file")).c_str());
    reader->Update();
    vtkUnstructuredGrid* g = reader->GetOutput();
    ASSERT_EQ(g->GetNumberOfPoints(), 400);
    EXPECT_EQ(g->GetNumberOfCells(), 400);
    for (const char* a : {"velocity", "rho", "p", "u", "h", "m", "flags"})
      EXPECT_NE(g->GetPointData()->GetArray(a), nullptr) << a;
    EXPECT_EQ(g->GetPointData()->GetArray("velocity")->GetNumberOfComponents(), 3);
    EXPECT_DOUBLE_EQ(g->GetFieldData()->GetArray("TimeValue")->GetTuple1(0), times.back());
    EXPECT_DOUBLE_EQ(g->GetPointData()->GetArray("m")->GetTuple1(0), 0.001875);
  }
  const std::vector<double> expected{0, 0.05, 0.1, 0.15, 0.2};
  ASSERT_EQ(times.size(), expected.size());
  for (std::size_t i = 0; i < times.size(); ++i) EXPECT_NEAR(times[i], expected[i], 1e-12);
}

TEST(ShockTube, NoStabilizerIsDetectedUnstable) {
  const std::string dir = test::scratch_dir("tube_unstable");
  std::string out;
  EXPECT_EQ(run("shock_tube_1d.ini", dir, "--set stabilizers.list=none", &out), 3) << out;
  const auto s = summary(dir);
  EXPECT_EQ(s.get<std::string>("status"), "unstable");
  EXPECT_FALSE(s.get<std::string>("instability.reason").empty());
  EXPECT_GE(s.get<long>("instability.particle"), 0);
  EXPECT_LT(s.get<double>("instability.time"), 0.2);
  // The last good state is written: a frame at the instability time, and final.csv.
  EXPECT_TRUE(std::filesystem::exists(dir + "/final.csv"));
  pt::ptree pvd;
  pt::read_xml(dir + "/particles.pvd", pvd);
  double last = -1;
  for (const auto& [k, v] : pvd.get_child("VTKFile.Collection"))
    if (k == "DataSet") last = v.get<double>("<xmlattr>.timestep");
  EXPECT_NEAR(last, s.get<double>("instability.time"), 1e-12);
}

TEST(ShockTube, KilledRunLeavesOnlyCompleteFrames) {
  const std::string dir = test::scratch_dir("tube_killed");
  // A long run (80 000 frames, within the 100 000 a run may write) with a frame every step-ish,
  // killed hard while writing: once its third frame is listed (however slow the machine is to
  // start it), then 0.3 s on, at most after 60 s.
  test::run_then_kill(std::string(CSPM_PROGRAM) + " run " + kDecks + "shock_tube_1d.ini -o " + dir +
                          " --no-progress -q --threads 1 --set simulation.t_end=40"
                          " --set output.interval=0.0005 --set scene.particles=3200,800"
                          " --set simulation.dt=0.00004",
                      "[ -f " + dir + "/particles_00002.vtu ]", 0.3);
  EXPECT_FALSE(std::filesystem::exists(dir + "/summary.json"));  // it was killed, not finished
  pt::ptree pvd;
  pt::read_xml(dir + "/particles.pvd", pvd);  // the .pvd itself is complete
  int frames = 0;
  for (const auto& [k, v] : pvd.get_child("VTKFile.Collection")) {
    if (k != "DataSet") continue;
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    reader->SetFileName((dir + "/" + v.get<std::string>("<xmlattr>.file")).c_str());
    reader->Update();
    EXPECT_EQ(reader->GetOutput()->GetNumberOfPoints(), 4000);
    ++frames;
  }
  EXPECT_GT(frames, 0);
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("particles_", 0) == 0) {  // every visible frame reads completely
      vtkNew<vtkXMLUnstructuredGridReader> reader;
      reader->SetFileName(e.path().c_str());
      reader->Update();
      EXPECT_EQ(reader->GetOutput()->GetNumberOfPoints(), 4000) << name;
    }
  }
}

}  // namespace
}  // namespace cspm

namespace cspm {
namespace {

TEST(ShockTube, CflTimeStepAndAutomaticWindow) {
  const std::string dir = test::scratch_dir("tube_cfl");
  ASSERT_EQ(run("shock_tube_1d.ini", dir,
                "--set simulation.dt= --set simulation.cfl=0.25 --set simulation.h_factor=1 "
                "--set verify.window= "
                "--set output.times= --set output.frames=false"),
            0);
  const auto s = summary(dir);
  // dt = cfl min h/(c+|v|): 0.25 * 0.001875 / 1.183 = 3.96e-4 at the start (h = one spacing);
  // the step adapts, and the last one is shortened to land on t_end.
  EXPECT_GT(s.get<double>("dt_max"), 3e-4);
  EXPECT_LT(s.get<double>("dt_max"), 5e-4);
  EXPECT_LT(s.get<double>("dt_min"), s.get<double>("dt_max"));
  EXPECT_NEAR(s.get<double>("t_final"), 0.2, 1e-15);
  // Automatic window: the ends' disturbances travel in at c_L = 1.183 and c_R = 1.002 m/s from
  // the outermost particles (centred layout: half a spacing inside the tube's ends).
  const auto w = s.get_child("exact_riemann.window");
  std::vector<double> win;
  for (const auto& kv : w) win.push_back(kv.second.get_value<double>());
  ASSERT_EQ(win.size(), 2u);
  EXPECT_NEAR(win[0], -0.6 + 0.001875 / 2 + std::sqrt(1.4) * 0.2, 1e-9);
  EXPECT_NEAR(win[1], 0.6 - 0.0075 / 2 - std::sqrt(1.4 * 0.1795 / 0.25) * 0.2, 1e-9);
  EXPECT_TRUE(s.get<bool>("exact_riemann.valid"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/particles.pvd"));  // frames = false
}

}  // namespace
}  // namespace cspm
