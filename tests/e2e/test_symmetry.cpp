// End to end on symmetry planes: the quarter free explosion and the two half wall scenes
// (share/decks/explosion_2d_*_{quarter,half}.ini) against their full decks, particle for particle
// by id; the outputs mirrored back to the full field; what `cspm check` lists; deck errors.
#include <gtest/gtest.h>
#include <vtkNew.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <boost/property_tree/json_parser.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "support.hpp"

namespace cspm {
namespace {

namespace pt = boost::property_tree;

// Coarse and short, so that each run takes a second: spacing 0.05 (3600 particles in the box),
// to t = 0.3 s (the shock has reflected from the wall and diffracted round the plate).
const std::string kCoarse =
    " --set scene.spacing=0.05 --set simulation.t_end=0.3 --set output.times= --threads 1";

std::string run(const std::string& deck, const std::string& dir, const std::string& args) {
  std::string out;
  const int code =
      test::run_command(std::string(CSPM_PROGRAM) + " run " + CSPM_SOURCE_DIR + "/share/decks/" +
                            deck + " -o " + dir + " --no-progress -q" + kCoarse + " " + args,
                        &out);
  EXPECT_EQ(code, 0) << out;
  return out;
}

/// final.csv (x,y,vx,vy,rho,p,u,h,m,id) by id.
std::map<long, std::vector<double>> by_id(const std::string& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::map<long, std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::vector<double> r;
    for (std::string c; std::getline(ss, c, ',');) r.push_back(std::stod(c));
    rows[long(r.back())] = r;
  }
  return rows;
}

struct Difference {
  double p = 0, rho = 0, v = 0, x = 0;  // largest relative differences (x: in spacings)
};

/// The part's particles against the full run's of the same id; every full particle in front of
/// the planes (x > 0 if `x_plane`, y > 0) must be in the part. v relative to the particle's
/// speed, floored at 1e-6 x the largest (the gas ahead of the shock is at rest).
Difference compare(const std::string& full_dir, const std::string& part_dir, bool x_plane) {
  const auto full = by_id(full_dir + "/final.csv"), part = by_id(part_dir + "/final.csv");
  std::size_t in_front = 0;
  double v_max = 0;
  for (const auto& [id, r] : full) {
    in_front += (!x_plane || r[0] > 0) && r[1] > 0;
    v_max = std::max(v_max, std::hypot(r[2], r[3]));
  }
  EXPECT_EQ(part.size(), in_front);
  EXPECT_GT(part.size(), 0u);
  Difference d;
  const double spacing = 0.05;
  for (const auto& [id, b] : part) {
    const auto it = full.find(id);
    if (it == full.end()) {
      ADD_FAILURE() << "particle " << id << " is not in the full run";
      continue;
    }
    const std::vector<double>& a = it->second;
    d.x = std::max(d.x, std::hypot(a[0] - b[0], a[1] - b[1]) / spacing);
    d.v = std::max(
        d.v, std::hypot(a[2] - b[2], a[3] - b[3]) / std::max(std::hypot(a[2], a[3]), 1e-6 * v_max));
    d.rho = std::max(d.rho, std::abs(a[4] - b[4]) / a[4]);
    d.p = std::max(d.p, std::abs(a[5] - b[5]) / a[5]);
  }
  return d;
}

// The tolerance, 1e-10: the two runs sum each particle's neighbours in different orders, so
// they differ by round-off (measured below 2e-14 for p, rho and v here, and at the decks' full
// resolution to t = 0.5 s: docs/validation/symmetry.md); a missing or misplaced ghost, a
// treatment acting on a plane or a stabilizer that sees less across it differs by 1e-4 or more.
constexpr double kTolerance = 1e-10;

void expect_agree(const char* what, const Difference& d) {
  std::printf("%s: largest relative difference p %.2e, rho %.2e, v %.2e, position %.2e spacings\n",
              what, d.p, d.rho, d.v, d.x);
  EXPECT_LT(d.p, kTolerance) << what;
  EXPECT_LT(d.rho, kTolerance) << what;
  EXPECT_LT(d.v, kTolerance) << what;
  EXPECT_LT(d.x, kTolerance) << what;
}

TEST(Symmetry, QuarterFreeExplosionAgreesWithTheFullRun) {
  const std::string full = test::scratch_dir("symmetry_free_full");
  const std::string quarter = test::scratch_dir("symmetry_free_quarter");
  run("explosion_2d_free.ini", full, "--set output.frames=false");
  run("explosion_2d_free_quarter.ini", quarter, "--set output.frames=false");
  expect_agree("free explosion, quarter", compare(full, quarter, true));
  pt::ptree s;
  pt::read_json(quarter + "/summary.json", s);
  EXPECT_EQ(s.get<long>("particles"), 900);
  EXPECT_EQ(s.get<long>("symmetry.copies"), 4);
  EXPECT_EQ(s.get<long>("symmetry.scene_particles"), 3600);
  // The radial probe's rays lie in the quarter: the same shock radii as the full run's.
  pt::ptree f;
  pt::read_json(full + "/summary.json", f);
  const auto last = [](const pt::ptree& t, const char* ray) {
    double r = NAN;
    for (const auto& [k, v] : t.get_child("radial_probe.times")) r = v.get<double>(ray);
    return r;
  };
  for (const char* ray : {"shock_radius_x", "shock_radius_y", "shock_radius_diagonal"})
    EXPECT_NEAR(last(s, ray), last(f, ray), 1e-9) << ray;
}

TEST(Symmetry, HalfFiniteWallAgreesWithTheFullRun) {
  const std::string full = test::scratch_dir("symmetry_finite_full");
  const std::string half = test::scratch_dir("symmetry_finite_half");
  run("explosion_2d_finite_wall.ini", full, "--set output.frames=false");
  run("explosion_2d_finite_wall_half.ini", half, "--set output.frames=false");
  expect_agree("finite wall, half", compare(full, half, false));
}

TEST(Symmetry, HalfInfiniteWallAgreesWithTheFullRun) {
  const std::string full = test::scratch_dir("symmetry_infinite_full");
  const std::string half = test::scratch_dir("symmetry_infinite_half");
  run("explosion_2d_infinite_wall.ini", full, "--set output.frames=false");
  run("explosion_2d_infinite_wall_half.ini", half, "--set output.frames=false");
  expect_agree("infinite wall, half", compare(full, half, false));
}

// With [output] mirror_symmetry the frames and final.csv are the full field: every particle of
// the full run has one at its place with its state (the images' ids are offset, so by position).
TEST(Symmetry, MirroredOutputsAreTheFullField) {
  const std::string full = test::scratch_dir("symmetry_mirror_full");
  const std::string quarter = test::scratch_dir("symmetry_mirror_quarter");
  run("explosion_2d_free.ini", full, "--set simulation.t_end=0.1 --set output.frames=false");
  run("explosion_2d_free_quarter.ini", quarter,
      "--set simulation.t_end=0.1 --set output.mirror_symmetry=true");
  const auto a = by_id(full + "/final.csv"), b = by_id(quarter + "/final.csv");
  ASSERT_EQ(a.size(), b.size());
  std::map<std::pair<long, long>, const std::vector<double>*> at;  // by position in 1e-6 m
  for (const auto& [id, r] : b) at[{std::lround(r[0] * 1e6), std::lround(r[1] * 1e6)}] = &r;
  double worst = 0;
  for (const auto& [id, r] : a) {
    const auto it = at.find({std::lround(r[0] * 1e6), std::lround(r[1] * 1e6)});
    ASSERT_NE(it, at.end()) << "no particle at the place of " << id;
    const std::vector<double>& m = *it->second;
    for (int k = 0; k < 9; ++k)
      worst = std::max(worst, std::abs(m[k] - r[k]) / (1 + std::abs(r[k])));
  }
  EXPECT_LT(worst, kTolerance);
  // The kept particles have their own ids, image k of particle id has id + k x 3600.
  std::size_t kept = 0;
  for (const auto& [id, r] : b) {
    kept += id < 3600;
    EXPECT_TRUE(b.count(id % 3600)) << id;
  }
  EXPECT_EQ(kept, 900u);
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName((quarter + "/particles_00000.vtu").c_str());
  reader->Update();
  EXPECT_EQ(reader->GetOutput()->GetNumberOfPoints(), 3600);  // the full disk in ParaView
}

TEST(Symmetry, CheckListsThePlanesAndTheWallsDropped) {
  std::string out;
  ASSERT_EQ(test::run_command(std::string(CSPM_PROGRAM) + " check " + CSPM_SOURCE_DIR +
                                  "/share/decks/explosion_2d_free_quarter.ini",
                              &out),
            0)
      << out;
  EXPECT_NE(out.find("2304 particles"), std::string::npos) << out;
  EXPECT_NE(out.find("wall xsym: symmetry plane through (0, 0), normal (1, 0)"), std::string::npos)
      << out;
  EXPECT_NE(out.find("wall ysym: symmetry plane"), std::string::npos) << out;
  EXPECT_NE(out.find("treatments none"), std::string::npos) << out;
  EXPECT_NE(out.find("2304 of the scene's 9216 particles kept (1/4)"), std::string::npos) << out;
  EXPECT_NE(out.find("dropped: xlo ylo"), std::string::npos) << out;
  EXPECT_EQ(out.find("wall xlo"), std::string::npos) << out;
}

TEST(Symmetry, BadSymmetryKeysAreErrorsNamingTheLine) {
  const auto check = [](const std::string& args) {
    std::string out;
    const int code =
        test::run_command(std::string(CSPM_PROGRAM) + " check " + CSPM_SOURCE_DIR +
                              "/share/decks/explosion_2d_infinite_wall_half.ini " + args,
                          &out);
    EXPECT_NE(code, 0) << out;
    return out;
  };
  std::string e = check("--set wall.mid.half_extent=0.3");
  EXPECT_NE(e.find("[wall.mid] half_extent)"), std::string::npos) << e;  // named as --set
  EXPECT_NE(e.find("a symmetry plane (type = symmetry) is infinite"), std::string::npos) << e;
  e = check("--set wall.mid.normal=\"1 1\"");  // the lattice has particles on x = y
  EXPECT_NE(e.find("lies on symmetry plane 'mid'"), std::string::npos) << e;
  e = check("--set \"scene.symmetry=y y\"");
  EXPECT_NE(e.find("[scene] symmetry: 'y' is given twice"), std::string::npos) << e;
  e = check("--set scene.symmetry=x");
  EXPECT_NE(e.find("symmetry = x: the wall at x = wall_x breaks the symmetry"), std::string::npos)
      << e;
}

}  // namespace
}  // namespace cspm
