// End to end on the 3D explosion decks (share/decks/explosion_3d_*.ini) on a coarse lattice: the
// free ball against the spherical radial reference, mirror symmetry about the three planes, walls.
#include <gtest/gtest.h>

#include <array>
#include <boost/property_tree/json_parser.hpp>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "support.hpp"

namespace cspm {
namespace {

namespace pt = boost::property_tree;

// The tests' lattice: spacing 0.1 m, 27 000 particles in the box [-1.5, 1.5]^3 (the decks' 0.075
// m has 64 000), with the step scaled with the spacing (the decks' CFL ~ 0.05).
const std::string kCoarse = "--set scene.spacing=0.1 --set simulation.dt=0.0033333333333333335 ";

int run(const std::string& deck, const std::string& dir, const std::string& args) {
  std::string out;
  const int code =
      test::run_command(std::string(CSPM_PROGRAM) + " run " + CSPM_SOURCE_DIR + "/share/decks/" +
                            deck + " -o " + dir + " --no-progress -q " + kCoarse + args,
                        &out);
  if (code != 0 && code != 3) ADD_FAILURE() << out;
  return code;
}

pt::ptree summary(const std::string& dir) {
  pt::ptree t;
  pt::read_json(dir + "/summary.json", t);
  return t;
}

/// Rows of final.csv (x,y,z,vx,vy,vz,rho,p,u,h,m).
std::vector<std::array<double, 11>> read_csv(const std::string& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("x,y,z,vx,vy,vz,", 0), 0u) << file << ": " << line;
  std::vector<std::array<double, 11>> rows;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    auto& r = rows.emplace_back();
    for (std::size_t f = 0; f < r.size() && std::getline(ss, cell, ','); ++f) r[f] = std::stod(cell);
  }
  return rows;
}

/// Largest difference between each particle and its mirror image through the planes of the
/// flipped axes (flip[d] = -1: mirrored in x_d = 0): positions and velocities absolute, the
/// scalars relative. Partners are found in a grid of 1e-6 m buckets (the particles are about
/// 0.1 m apart, partners within round-off of each other): the bucket and its 26 neighbours.
double mirror_error(const std::vector<std::array<double, 11>>& rows, const std::array<int, 3>& flip) {
  using Key = std::array<long, 3>;
  const auto key = [](double x, double y, double z) {
    return Key{std::lround(x * 1e6), std::lround(y * 1e6), std::lround(z * 1e6)};
  };
  std::map<Key, std::size_t> at;
  for (std::size_t i = 0; i < rows.size(); ++i) at[key(rows[i][0], rows[i][1], rows[i][2])] = i;
  double worst = 0;
  for (const auto& a : rows) {
    const Key k = key(flip[0] * a[0], flip[1] * a[1], flip[2] * a[2]);
    const std::array<double, 11>* b = nullptr;
    for (long dx = -1; dx <= 1 && !b; ++dx)
      for (long dy = -1; dy <= 1 && !b; ++dy)
        for (long dz = -1; dz <= 1 && !b; ++dz) {
          const auto it = at.find({k[0] + dx, k[1] + dy, k[2] + dz});
          if (it != at.end()) b = &rows[it->second];
        }
    if (!b) return INFINITY;  // no partner: not symmetric at all
    for (int d = 0; d < 3; ++d) {
      worst = std::max(worst, std::abs((*b)[std::size_t(d)] - flip[std::size_t(d)] * a[std::size_t(d)]));
      worst = std::max(worst, std::abs((*b)[std::size_t(3 + d)] - flip[std::size_t(d)] * a[std::size_t(3 + d)]));
    }
    for (std::size_t f = 6; f < 11; ++f) worst = std::max(worst, std::abs((*b)[f] - a[f]) / a[f]);
  }
  return worst;
}

// One run of the free ball (27 000 particles to t = 0.4 s; output at 0.2 s) checks the shock
// against the spherical reference and the symmetry of the final state.
TEST(Explosion3D, FreeBallMatchesSphericalReferenceAndIsMirrorSymmetric) {
  const std::string dir = test::scratch_dir("explosion_3d_free");
  ASSERT_EQ(run("explosion_3d_free.ini", dir, "--set output.frames=false"), 0);
  const auto s = summary(dir);
  EXPECT_EQ(s.get<long>("particles"), 27000);
  const double spacing = s.get<double>("radial_probe.spacing");
  EXPECT_EQ(spacing, 0.1);
  int checked = 0;
  for (const auto& [k, v] : s.get_child("radial_probe.times")) {
    const double t = v.get<double>("t");
    if (std::abs(t - 0.2) > 1e-9 && std::abs(t - 0.4) > 1e-9) continue;
    const double ref = v.get<double>("shock_radius_reference");
    // The acceptance of issue 31: within one particle spacing of the reference on each ray (the
    // smeared shock is 2-3 spacings wide; its half-jump crossing sits within about a spacing of
    // the conservative shock position).
    for (const char* ray :
         {"shock_radius_x", "shock_radius_y", "shock_radius_z", "shock_radius_diagonal"})
      EXPECT_NEAR(v.get<double>(ray), ref, spacing) << ray << " at t = " << t;
    // The shock has moved: the reference is past the initial radius by more than two spacings.
    EXPECT_GT(ref, 0.6 + 2 * spacing) << "t = " << t;
    // Mean relative pressure error along the x axis, outside the shock's smeared width.
    const double e = v.get<double>("pressure_mean_relative_error_x");
    EXPECT_LT(e, 0.10) << "t = " << t;
    std::printf(
        "t = %.1f: shock radius ref %.4f, x %.4f, y %.4f, z %.4f, diagonal %.4f; p error %.3f\n",
        t, ref, v.get<double>("shock_radius_x"), v.get<double>("shock_radius_y"),
        v.get<double>("shock_radius_z"), v.get<double>("shock_radius_diagonal"), e);
    ++checked;
  }
  EXPECT_EQ(checked, 2);
  // Mirror partners sum their neighbours in different orders, so they differ by round-off (as
  // the 2D test, Explosion.FreeExplosionIsMirrorSymmetric); 1e-12 is the acceptance's bound,
  // while a real asymmetry (a wrong cell, a one-sided wall) is orders of magnitude larger.
  const auto rows = read_csv(dir + "/final.csv");
  ASSERT_EQ(rows.size(), 27000u);
  for (const std::array<int, 3>& flip : {std::array<int, 3>{-1, 1, 1}, std::array<int, 3>{1, -1, 1},
                                          std::array<int, 3>{1, 1, -1}}) {
    const double e = mirror_error(rows, flip);
    std::printf("mirror (%d, %d, %d): %.2e\n", flip[0], flip[1], flip[2], e);
    EXPECT_LT(e, 1e-12) << "flip " << flip[0] << " " << flip[1] << " " << flip[2];
  }
}

struct WallCase {
  std::string scene;
};
void PrintTo(const WallCase& c, std::ostream* os) {
  *os << c.scene << " wall";
}

class Walls3D : public testing::TestWithParam<WallCase> {};

// The plane wall and the disc plate on the coarse lattice: the run completes to the deck's
// t_end, the reflected shock raises the pressure on the wall above the incident one, and the
// state is mirror-symmetric about the planes y = 0 and z = 0 that hold the wall's normal.
TEST_P(Walls3D, CompletesAndIsMirrorSymmetric) {
  const WallCase c = GetParam();
  const std::string dir = test::scratch_dir("walls3d_" + c.scene);
  ASSERT_EQ(run("explosion_3d_" + c.scene + "_wall.ini", dir, "--set output.frames=false"), 0);
  const auto s = summary(dir);
  EXPECT_EQ(s.get<std::string>("status"), "completed");
  EXPECT_NEAR(s.get<double>("t_final"), 0.4, 1e-12);
  const auto& probe = s.get_child("wall_pressure_probe").front().second;
  const double peak = probe.get<double>("peak_pressure");
  std::printf("%s wall: peak pressure %.3f at t = %.3f\n", c.scene.c_str(), peak,
              probe.get<double>("peak_time"));
  EXPECT_GT(peak, 0.3);
  const auto rows = read_csv(dir + "/final.csv");
  for (const std::array<int, 3>& flip : {std::array<int, 3>{1, -1, 1}, std::array<int, 3>{1, 1, -1}}) {
    const double e = mirror_error(rows, flip);
    std::printf("%s wall, mirror (%d, %d, %d): %.2e\n", c.scene.c_str(), flip[0], flip[1], flip[2],
                e);
    EXPECT_LT(e, 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, Walls3D,
                         testing::Values(WallCase{"infinite"}, WallCase{"finite"}),
                         [](const auto& info) { return info.param.scene; });

}  // namespace
}  // namespace cspm
