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
    for (std::size_t f = 0; f < r.size() && std::getline(ss, cell, ','); ++f)
      r[f] = std::stod(cell);
  }
  return rows;
}

/// A mirror of the lattice: image[d] = sign[d] * y[axis[d]] (the planes x_d = 0: one sign -1; the
/// plane y = z: axes swapped).
struct Mirror {
  std::array<int, 3> axis, sign;
  std::string name;
};
const Mirror kX{{0, 1, 2}, {-1, 1, 1}, "x = 0"}, kY{{0, 1, 2}, {1, -1, 1}, "y = 0"},
    kZ{{0, 1, 2}, {1, 1, -1}, "z = 0"}, kYZ{{0, 2, 1}, {1, 1, 1}, "y = z"};

/// Largest difference between each particle and its mirror image: positions and velocities
/// absolute, the scalars relative. Partners are found in a grid of 1e-6 m buckets (the
/// particles are about 0.1 m apart, partners within round-off of each other): the image's bucket
/// and its 26 neighbours.
double mirror_error(const std::vector<std::array<double, 11>>& rows, const Mirror& m) {
  using Key = std::array<long, 3>;
  const auto key = [](const std::array<double, 3>& y) {
    return Key{std::lround(y[0] * 1e6), std::lround(y[1] * 1e6), std::lround(y[2] * 1e6)};
  };
  const auto image = [&](const std::array<double, 11>& a, std::size_t first) {
    std::array<double, 3> y;
    for (std::size_t d = 0; d < 3; ++d) y[d] = m.sign[d] * a[first + std::size_t(m.axis[d])];
    return y;
  };
  std::map<Key, std::size_t> at;
  for (std::size_t i = 0; i < rows.size(); ++i) at[key({rows[i][0], rows[i][1], rows[i][2]})] = i;
  double worst = 0;
  for (const auto& a : rows) {
    const std::array<double, 3> x = image(a, 0), v = image(a, 3);
    const Key k = key(x);
    const std::array<double, 11>* b = nullptr;
    for (long dx = -1; dx <= 1 && !b; ++dx)
      for (long dy = -1; dy <= 1 && !b; ++dy)
        for (long dz = -1; dz <= 1 && !b; ++dz) {
          const auto it = at.find({k[0] + dx, k[1] + dy, k[2] + dz});
          if (it != at.end()) b = &rows[it->second];
        }
    if (!b) return INFINITY;  // no partner: not symmetric at all
    for (std::size_t d = 0; d < 3; ++d)
      worst = std::max({worst, std::abs((*b)[d] - x[d]), std::abs((*b)[3 + d] - v[d])});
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
    // Mean relative pressure error along the x axis, outside the shock's smeared width: measured
    // 12.8 % at 0.2 s and 29.4 % at 0.4 s (9.2 % and 24.4 % at the deck's spacing 0.075). Most
    // of it is the centre: the ball is 6 spacings across its radius, the initial smoothing spreads
    // its edge over a kernel (2.6 spacings), and the rarefaction from that edge reaches the
    // centre by ~0.2 s instead of the reference's 0.51 s (p = 0.53 there at 0.4 s, against 1).
    // The bounds, about 1.3 x the measured errors, flag a regression of the whole profile.
    const double e = v.get<double>("pressure_mean_relative_error_x");
    EXPECT_LT(e, t < 0.3 ? 0.17 : 0.38) << "t = " << t;
    std::printf(
        "t = %.1f: shock radius ref %.4f, x %.4f, y %.4f, z %.4f, diagonal %.4f; p error %.3f\n", t,
        ref, v.get<double>("shock_radius_x"), v.get<double>("shock_radius_y"),
        v.get<double>("shock_radius_z"), v.get<double>("shock_radius_diagonal"), e);
    ++checked;
  }
  EXPECT_EQ(checked, 2);
  // Mirror partners sum their neighbours in different orders, so they differ by round-off (as
  // the 2D test, Explosion.FreeExplosionIsMirrorSymmetric); 1e-12 is the acceptance's bound,
  // while a real asymmetry (a wrong cell, a one-sided wall) is orders of magnitude larger.
  const auto rows = read_csv(dir + "/final.csv");
  ASSERT_EQ(rows.size(), 27000u);
  for (const Mirror& m : {kX, kY, kZ, kYZ}) {
    const double e = mirror_error(rows, m);
    std::printf("mirror %s: %.2e\n", m.name.c_str(), e);
    EXPECT_LT(e, 1e-12) << "mirror " << m.name;
  }
}

struct WallCase {
  std::string scene;
};
void PrintTo(const WallCase& c, std::ostream* os) {
  *os << c.scene << " wall";
}

class Walls3D : public testing::TestWithParam<WallCase> {};

// The plane wall and the disc plate on the coarse lattice: the run completes to the deck's t_end
// (so no particle went through a wall, or the monitor would have stopped it), the gas stays on
// the infinite wall's side, and the state is mirror-symmetric about the planes y = 0, z = 0 and
// y = z that hold the wall's normal (the disc has them all; a square plate would too). No
// pressure of the reflection is checked: at spacing 0.1 the wall is one spacing from the ball's
// smoothed edge, so the wall's peak pressure is that of the initial state (0.72 at t = 0).
TEST_P(Walls3D, CompletesAndIsMirrorSymmetric) {
  const WallCase c = GetParam();
  const std::string dir = test::scratch_dir("walls3d_" + c.scene);
  ASSERT_EQ(run("explosion_3d_" + c.scene + "_wall.ini", dir, "--set output.frames=false"), 0);
  const auto s = summary(dir);
  EXPECT_EQ(s.get<std::string>("status"), "completed");
  EXPECT_NEAR(s.get<double>("t_final"), 0.4, 1e-12);
  const auto rows = read_csv(dir + "/final.csv");
  // Particles: the cube's 30^3, minus for the infinite wall the lattice columns past x = 0.7
  // (8 of the 30: x = 0.75 ... 1.45).
  ASSERT_EQ(rows.size(), c.scene == "infinite" ? 22u * 900u : 27000u);
  if (c.scene == "infinite") {
    double x_max = -INFINITY;
    for (const auto& r : rows) x_max = std::max(x_max, r[0]);
    EXPECT_LT(x_max, 0.7);
    // A negative control: the wall breaks the symmetry about x = 0, and the check sees it.
    EXPECT_GT(mirror_error(rows, kX), 1e-3);
  }
  for (const Mirror& m : {kY, kZ, kYZ}) {
    const double e = mirror_error(rows, m);
    std::printf("%s wall, mirror %s: %.2e\n", c.scene.c_str(), m.name.c_str(), e);
    EXPECT_LT(e, 1e-12) << "mirror " << m.name;
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, Walls3D, testing::Values(WallCase{"infinite"}, WallCase{"finite"}),
                         [](const auto& info) { return info.param.scene; });

}  // namespace
}  // namespace cspm
