// End to end on the 2D explosion decks (share/decks/explosion_2d_*.ini): the free explosion
// against the radial reference, mirror symmetry, and every wall treatment on both walls.
#include <gtest/gtest.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <boost/property_tree/json_parser.hpp>
#include <fstream>
#include <sstream>

#include "support.hpp"

namespace cspm {
namespace {

namespace pt = boost::property_tree;

int run(const std::string& deck, const std::string& dir, const std::string& args) {
  std::string out;
  const int code =
      test::run_command(std::string(CSPM_PROGRAM) + " run " + CSPM_SOURCE_DIR + "/share/decks/" +
                            deck + " -o " + dir + " --no-progress -q " + args,
                        &out);
  if (code != 0 && code != 3) ADD_FAILURE() << out;
  return code;
}

pt::ptree summary(const std::string& dir) {
  pt::ptree t;
  pt::read_json(dir + "/summary.json", t);
  return t;
}

TEST(Explosion, FreeExplosionMatchesRadialReference) {
  const std::string dir = test::scratch_dir("explosion_free");
  // The bands of explosion_2d_free.md's split (centre, rarefaction, inner shock, compressed
  // gas, contact, outer plateau): their shares add up to the error, their particles to its count.
  ASSERT_EQ(run("explosion_2d_free.ini", dir,
                "--set 'postprocessor.shock_radius.bands=0.15 0.47 0.55 0.88 0.95'"),
            0);
  const auto s = summary(dir);
  EXPECT_EQ(s.get<long>("particles"), 9216);
  const double spacing = s.get<double>("radial_probe.spacing");
  int checked = 0;
  for (const auto& [k, v] : s.get_child("radial_probe.times")) {
    const double t = v.get<double>("t");
    if (std::abs(t - 0.3) > 1e-9 && std::abs(t - 0.5) > 1e-9) continue;
    const double ref = v.get<double>("shock_radius_reference");
    // The tolerance: within 1.5 particle spacings of the reference on each ray.
    for (const char* ray : {"shock_radius_x", "shock_radius_y", "shock_radius_diagonal"})
      EXPECT_NEAR(v.get<double>(ray), ref, 1.5 * spacing) << ray << " at t = " << t;
    // Mean relative pressure error along the x axis, outside the shock's smeared width:
    // measured 4.8 % at 0.3 s and 6.4 % at 0.5 s (the smeared contact and rarefaction tail of
    // a 1.3-spacing kernel); 10 % flags a real regression.
    const double e = v.get<double>("pressure_mean_relative_error_x");
    EXPECT_LT(e, 0.10) << "t = " << t;
    double shares = 0, particles = 0;
    int bands = 0;
    for (const auto& [b, band] : v.get_child("pressure_error_x_bands")) {
      shares += band.get<double>("share");
      particles += band.get<double>("particles");
      ++bands;
    }
    EXPECT_EQ(bands, 6);
    EXPECT_NEAR(shares, e, 1e-12 * e);  // the same sum, regrouped: rounding only
    EXPECT_EQ(particles, v.get<double>("particles_compared_x"));
    std::printf("t = %.1f: shock radius ref %.4f, x %.4f, y %.4f, diagonal %.4f; p error %.3f\n", t,
                ref, v.get<double>("shock_radius_x"), v.get<double>("shock_radius_y"),
                v.get<double>("shock_radius_diagonal"), e);
    ++checked;
  }
  EXPECT_EQ(checked, 2);
  // The 2D frames open in VTK's reader (ParaView's): the t = 0.3 frame is the fourth.
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName((dir + "/particles_00003.vtu").c_str());
  reader->Update();
  EXPECT_EQ(reader->GetOutput()->GetNumberOfPoints(), 9216);
  EXPECT_NEAR(reader->GetOutput()->GetFieldData()->GetArray("TimeValue")->GetTuple1(0), 0.3, 1e-12);
  EXPECT_NE(reader->GetOutput()->GetPointData()->GetArray("p"), nullptr);
}

/// Largest relative difference between each particle and its mirror image (sx, sy = +-1).
double mirror_error(const std::vector<std::vector<double>>& rows, double sx, double sy) {
  double worst = 0;
  for (const auto& a : rows) {
    const std::vector<double>* b = nullptr;
    double best = INFINITY;
    for (const auto& c : rows) {
      const double d = std::hypot(c[0] - sx * a[0], c[1] - sy * a[1]);
      if (d < best) {
        best = d;
        b = &c;
      }
    }
    worst = std::max(worst, best);
    worst = std::max({worst, std::abs((*b)[2] - sx * a[2]), std::abs((*b)[3] - sy * a[3])});
    for (int f = 4; f < 9; ++f) worst = std::max(worst, std::abs((*b)[f] - a[f]) / a[f]);
  }
  return worst;
}

// A coarse, short run (3600 particles to t = 0.2): the symmetry is a check of the neighbour
// search, walls and summation order. Mirror partners sum their neighbours in different orders,
// so they differ by round-off: measured 5e-15 after 600 stages; 1e-12 leaves room for growth
// while any real asymmetry (a wrong cell, a one-sided wall) is orders of magnitude larger.
TEST(Explosion, FreeExplosionIsMirrorSymmetric) {
  const std::string dir = test::scratch_dir("explosion_symmetry");
  ASSERT_EQ(run("explosion_2d_free.ini", dir,
                "--set scene.spacing=0.05 --set simulation.t_end=0.2 --set output.times= "
                "--set output.frames=false"),
            0);
  const auto rows = test::csv_rows(dir + "/final.csv");
  ASSERT_EQ(rows.size(), 3600u);
  EXPECT_LT(mirror_error(rows, 1, -1), 1e-12);
  EXPECT_LT(mirror_error(rows, -1, 1), 1e-12);
}

TEST(Explosion, FiniteWallRunIsMirrorSymmetricAboutTheXAxis) {
  const std::string dir = test::scratch_dir("explosion_symmetry_finite");
  ASSERT_EQ(run("explosion_2d_finite_wall.ini", dir,
                "--set scene.spacing=0.05 --set simulation.t_end=0.2 --set output.times= "
                "--set output.frames=false"),
            0);
  EXPECT_LT(mirror_error(test::csv_rows(dir + "/final.csv"), 1, -1), 1e-12);
}

// Issue 29: no void wider than two spacings at the finite plate's ends at t = 0.5 s. The void
// probe's largest empty disc within 3 spacings of each end, in the local spacing (m/rho)^(1/2)
// of its rim: the gas there has expanded from rho = 1 to about 0.42, so its particles' own
// lattice leaves 2.2 initial spacings (1.4 local) empty without any plate
// (docs/validation/explosion_2d_walls.md). The conservative approximation at cfl 0.5 meets the
// bound (measured 1.66 local); CSPM at the deck's step does not (2.11).
TEST(Explosion, FiniteWallEndsOpenNoVoidWiderThanTwoLocalSpacings) {
  const std::string dir = test::scratch_dir("explosion_finite_voids");
  ASSERT_EQ(run("explosion_2d_finite_wall.ini", dir,
                "--set output.frames=false --set approximation.type=conservative_cspm "
                "--set simulation.dt= --set simulation.cfl=0.5"),
            0);
  const auto s = summary(dir);
  const auto& last = s.get_child("void_probe.times").back().second;
  ASSERT_NEAR(last.get<double>("t"), 0.5, 1e-9);
  int ends = 0;
  for (const auto& [k, end] : last.get_child("points")) {
    EXPECT_LE(end.get<double>("diameter_local"), 2.0);
    std::printf("end at y = %.2f: void %.2f spacings, %.2f local\n",
                std::next(end.get_child("point").begin())->second.get_value<double>(),
                end.get<double>("diameter"), end.get<double>("diameter_local"));
    ++ends;
  }
  EXPECT_EQ(ends, 2);
}

// Issue 29: the recommended 2D configuration (share/decks/explosion_2d_free_recommended.ini:
// density_summation after the viscosity, cfl 0.5) against the radial reference at spacing
// 0.031, t = 0.5 s: measured p error 5.48 % along x and the rays 0.67, 0.67, 0.66 spacings short
// (docs/validation/explosion_2d_free.md). The paper's stabilizers at the same step give 6.34 %,
// so 5.8 % tells the two apart (a third of the 0.86-point gap above the measured value: room for
// a change that moves one of the 39 compared particles a little). The rays: 0.66-0.67 spacings
// short measured, the paper's stabilizers 0.72 on the diagonal: 0.70 tells them apart (the
// issue's half spacing is not met, by any CSPM configuration). The configuration's claim of a
// step: it completes both wall decks at cfl 1 (spacing 0.062; every one of its runs up to cfl 1.6
// does, accuracy_tube.md).
TEST(Explosion, RecommendedDeckBeatsThePapersAndHoldsCfl1AtTheWalls) {
  const std::string dir = test::scratch_dir("explosion_recommended");
  ASSERT_EQ(run("explosion_2d_free_recommended.ini", dir, "--set output.frames=false --threads 1"),
            0);
  const auto s = summary(dir);
  const double spacing = s.get<double>("radial_probe.spacing");
  const auto& last = s.get_child("radial_probe.times").back().second;
  ASSERT_NEAR(last.get<double>("t"), 0.5, 1e-9);
  const double e = last.get<double>("pressure_mean_relative_error_x");
  EXPECT_LT(e, 0.058);
  const double ref = last.get<double>("shock_radius_reference");
  for (const char* ray : {"shock_radius_x", "shock_radius_y", "shock_radius_diagonal"})
    EXPECT_NEAR(last.get<double>(ray), ref, 0.70 * spacing) << ray;
  std::printf("p error %.4f, radius error %.2f spacings, %ld steps\n", e,
              last.get<double>("worst_radius_error_in_spacings"), s.get<long>("steps"));
  const std::string set =
      "--set output.frames=false --threads 1 --set scene.spacing=0.062 --set simulation.dt= "
      "--set simulation.cfl=1 --set 'stabilizers.list=initial_smoothing artificial_viscosity "
      "density_summation'";
  for (const char* deck : {"explosion_2d_finite_wall.ini", "explosion_2d_infinite_wall.ini"}) {
    const std::string wall = test::scratch_dir(std::string("explosion_recommended_") + deck);
    EXPECT_EQ(run(deck, wall, set), 0) << deck;
    EXPECT_EQ(summary(wall).get<std::string>("status"), "completed") << deck;
  }
}

// The race check of docs/performance.md: the 2D engine (ghosts, plate filter, Verlet list, CSPM,
// velocity smoothing) with 1 and 2 threads gives byte-identical final states.
TEST(Explosion, OneAndTwoThreadsGiveIdenticalResults2D) {
  const std::string a = test::scratch_dir("explosion_t1"), b = test::scratch_dir("explosion_t2");
  const std::string args =
      "--set scene.spacing=0.05 --set simulation.t_end=0.05 --set output.times= "
      "--set output.frames=false --set stabilizers.list=initial_smoothing,velocity_smoothing ";
  ASSERT_EQ(run("explosion_2d_finite_wall.ini", a, args + "--threads 1"), 0);
  ASSERT_EQ(run("explosion_2d_finite_wall.ini", b, args + "--threads 2"), 0);
  EXPECT_EQ(summary(b).get<int>("threads"), 2);
  const std::string fa = test::read_text(a + "/final.csv"), fb = test::read_text(b + "/final.csv");
  EXPECT_GT(fa.size(), 1000u);
  EXPECT_TRUE(fa == fb) << "final.csv differs between 1 and 2 threads";
}

// The Verlet skin and the ghost rows' margin only save searches: the finite-wall explosion
// (ghosts on both faces of the plate, the plate filter, velocity smoothing's own set; variable
// h, so that a ghost row kept beyond support x h_i could still reach a neighbour j of larger
// h_j) with the default skin ends where a full search at every evaluation does. The pairs come in
// another order, so the sums differ by round-off: measured 8.9e-16 after 150 evaluations;
// 1e-11 leaves room for its growth, while a missed or extra pair (a ghost or neighbour the
// candidates lack, a spare ghost row that is not hidden) moves a particle's density by about 1e-3.
TEST(Explosion, VerletSkinGivesTheResultsOfAFullSearch) {
  const std::string a = test::scratch_dir("explosion_skin"),
                    b = test::scratch_dir("explosion_noskin");
  const std::string args =
      "--set scene.spacing=0.05 --set simulation.t_end=0.05 --set output.times= "
      "--set output.frames=false --set stabilizers.list=initial_smoothing,velocity_smoothing "
      "--set simulation.smoothing_length=variable ";
  ASSERT_EQ(run("explosion_2d_finite_wall.ini", a, args), 0);
  ASSERT_EQ(run("explosion_2d_finite_wall.ini", b, args + "--set simulation.neighbour_skin=0"), 0);
  const pt::ptree sa = summary(a), sb = summary(b);
  const double evaluations = sa.get<double>("statistics.neighbour_list_updates");
  EXPECT_EQ(sb.get<double>("statistics.neighbour_searches"), evaluations);
  EXPECT_LT(sa.get<double>("statistics.neighbour_searches"), 0.1 * evaluations);
  const auto ra = test::csv_rows(a + "/final.csv"), rb = test::csv_rows(b + "/final.csv");
  ASSERT_EQ(ra.size(), rb.size());
  ASSERT_GT(ra.size(), 1000u);
  double worst = 0;
  for (std::size_t i = 0; i < ra.size(); ++i)
    for (std::size_t f = 0; f < ra[i].size(); ++f)
      worst = std::max(worst, std::abs(ra[i][f] - rb[i][f]) / std::max(1.0, std::abs(rb[i][f])));
  EXPECT_LT(worst, 1e-11);
}

struct WallCase {
  std::string scene, boundary;
};
void PrintTo(const WallCase& c, std::ostream* os) {
  *os << c.scene << " wall, " << c.boundary;
}

class Walls2D : public testing::TestWithParam<WallCase> {};

// Every treatment on both walls, at a coarser spacing (0.05 m, ~3600 particles) to keep the
// suite short: stable to 0.5 s (and then no particle crossed a wall, or the monitor would have
// stopped the run) or detected unstable with a reason.
TEST_P(Walls2D, StableOrDetectedUnstable) {
  const WallCase c = GetParam();
  const std::string dir = test::scratch_dir("walls2d_" + c.scene + "_" + c.boundary);
  const int code = run(
      "explosion_2d_" + c.scene + "_wall.ini", dir,
      "--set scene.spacing=0.05 --set output.frames=false --set \"boundaries.list=" + c.boundary +
          "\"");
  const auto s = summary(dir);
  if (code == 0) {
    EXPECT_EQ(s.get<std::string>("status"), "completed");
    EXPECT_NEAR(s.get<double>("t_final"), 0.5, 1e-12);
    const double peak =
        s.get_child("wall_pressure_probe").front().second.get<double>("peak_pressure");
    EXPECT_GT(peak, 0.4);  // the reflected shock raised the pressure on the wall
    std::printf("%s wall, %s: stable, wall peak pressure %.3f\n", c.scene.c_str(),
                c.boundary.c_str(), peak);
  } else {
    EXPECT_EQ(s.get<std::string>("status"), "unstable");
    EXPECT_FALSE(s.get<std::string>("instability.reason").empty());
    std::printf("%s wall, %s: unstable at t = %.3f: %s\n", c.scene.c_str(), c.boundary.c_str(),
                s.get<double>("instability.time"),
                s.get<std::string>("instability.reason").c_str());
  }
}

// The paper's finding (section 7.5) at the deck's resolution: modified equations alone go
// unstable on the finite wall (a particle comes within a hair of the plate, where the one-sided
// difference over that distance explodes), and hold with zero normal relative velocity imposed
// on the particles about to reach it. At spacing 0.05 both hold, so this runs the deck as it is.
TEST(Explosion, FiniteWallModifiedEquationsNeedZeroNormalVelocity) {
  const std::string alone = test::scratch_dir("alone"), guarded = test::scratch_dir("guarded");
  const std::string args = "--set output.frames=false --set boundaries.list=modified_equations";
  EXPECT_EQ(run("explosion_2d_finite_wall.ini", alone, args), 3);
  const auto s = summary(alone);
  EXPECT_EQ(s.get<std::string>("status"), "unstable");
  EXPECT_GT(s.get<double>("instability.time"), 0.3);
  ASSERT_EQ(run("explosion_2d_finite_wall.ini", guarded,
                args + " --set boundary.modified_equations.zero_normal_velocity=true"),
            0);
  const double peak =
      summary(guarded).get_child("wall_pressure_probe").front().second.get<double>("peak_pressure");
  EXPECT_GT(peak, 0.4);
  EXPECT_LT(peak, 2.0);  // no spurious spike at the plate's ends (4.56 before they were excluded)
  std::printf("alone: unstable at %.3f s; with zero normal velocity: peak %.3f\n",
              s.get<double>("instability.time"), peak);
}

INSTANTIATE_TEST_SUITE_P(Treatments, Walls2D,
                         testing::Values(WallCase{"infinite", "modified_equations"},
                                         WallCase{"infinite", "zero_normal_velocity"},
                                         WallCase{"infinite", "elastic_impact"},
                                         WallCase{"finite", "modified_equations"},
                                         WallCase{"finite", "zero_normal_velocity"},
                                         WallCase{"finite", "elastic_impact"}),
                         [](const auto& info) {
                           return info.param.scene + "_" + info.param.boundary;
                         });

}  // namespace
}  // namespace cspm
