// The void probe on synthetic particles: lattices with holes of known size, the local spacing,
// walls and symmetry planes bounding the disc or its points, the default points, bad parameters.
#include <gtest/gtest.h>

#include <cmath>
#include <cspm/errors.hpp>
#include <cspm/postprocessor.hpp>

#include "support.hpp"

namespace cspm {
namespace {

constexpr double kDx = 0.025;  // 41 x 41 lattice on [0, 1]^2
// The probe's stated bound: the grid search is at most sqrt(2)/16 = 0.088 spacings short of the
// true diameter and never over it (every value it reports is an empty disc); 0.1 covers it.
constexpr double kTol = 0.1;

/// The 41 x 41 lattice without the particles whose lattice indices (a, b) are `removed`.
template <class Removed>
Particles<2> lattice_without(Removed removed) {
  const Particles<2> full = test::lattice<2>(41, kDx, 1.3);
  std::vector<Index> keep;
  for (Index i = 0; i < full.n_owned; ++i)
    if (!removed(test::lattice_index<2>(i, 41, 0), test::lattice_index<2>(i, 41, 1)))
      keep.push_back(i);
  Particles<2> ps;
  ps.resize(Index(keep.size()));
  for (Index k = 0; k < ps.size(); ++k) {
    const Index i = keep[std::size_t(k)];
    ps.x.col(k) = full.x.col(i);
    ps.m[k] = full.m[i];
    ps.rho[k] = full.rho[i];
    ps.h[k] = full.h[i];
  }
  return ps;
}

/// The lattice without the particles within `hole` lattice steps (Chebyshev distance) of the
/// lattice point (20, 20): hole = 0 removes one particle, 1 a 3 x 3 block; -1 none.
Particles<2> lattice_with_hole(int hole) {
  return lattice_without(
      [&](int a, int b) { return std::max(std::abs(a - 20), std::abs(b - 20)) <= hole; });
}

/// The probe with `params` initialised on ps (spacing from m / rho unless given) and shown ps at
/// the output time 1; returns summary.json's void_probe (null if it wrote none).
struct Probe {
  Json summary = Json::object();
  const Json* vp = nullptr;

  Probe(const Particles<2>& ps, const std::vector<Wall<2>>& walls, const std::string& params) {
    SceneSetup<2> scene;
    const auto eos = test::make<EquationOfState, 2>("ideal_gas");
    const auto kernel = test::make<Kernel, 2>("cubic_spline");
    const std::vector<double> output_times{1.0}, window;
    const auto pp = test::make<Postprocessor, 2>("void_probe", params);
    const PostprocessContext<2> ctx{ps, walls, scene, *eos, 1.0, output_times, window, "", *kernel};
    pp->initialize(ctx);
    pp->observe(ps, walls, 1.0, 0.1, true);
    pp->write(summary, "");
    vp = summary.find("void_probe");
  }
  double value(std::size_t point, const char* key) const {
    const Json& t = vp->find("times")->items().at(0).second;
    return t.find("points")->items().at(point).second.find(key)->number();
  }
  double diameter(std::size_t point) const { return value(point, "diameter"); }
  double local(std::size_t point) const { return value(point, "diameter_local"); }
};

/// The probe's points key: the lattice point (i, j).
std::string at(int i, int j) {
  return "points=" + std::to_string(i * kDx) + "," + std::to_string(j * kDx);
}

TEST(VoidProbe, LatticeAndHolesOfKnownSize) {
  // The square lattice's largest empty disc is a cell's circumcircle: sqrt 2 spacings. One
  // particle removed: its four axis neighbours at one spacing, 2. A 2 x 2 block removed: the
  // nearest particles at (1.5, 0.5) spacings from the block's centre, 2 sqrt(2.5) = 3.16. A
  // 3 x 3 block: the nearest at two spacings, 4. Each is the largest (off-centre discs touch a
  // nearer particle), and the probe's spacing comes from the particles' m / rho.
  struct Case {
    int hole;
    double diameter;
  };
  for (const Case c : {Case{-1, std::sqrt(2.0)}, Case{0, 2.0}, Case{1, 4.0}}) {
    const Probe hole(lattice_with_hole(c.hole), {}, at(20, 20));
    ASSERT_NE(hole.vp, nullptr);
    EXPECT_NEAR(hole.vp->find("spacing")->number(), kDx, 1e-12);
    EXPECT_NEAR(hole.diameter(0), c.diameter, kTol) << "hole " << c.hole;
    EXPECT_LE(hole.diameter(0), c.diameter + 1e-9) << "never larger than the true disc";
  }
  // The 2 x 2 block (20..21, 20..21), the spacing given.
  const Probe p(
      lattice_without([](int a, int b) { return a >= 20 && a <= 21 && b >= 20 && b <= 21; }), {},
      at(20, 20) + "\nspacing = 0.025");
  EXPECT_NEAR(p.diameter(0), 2 * std::sqrt(2.5), kTol);
  // The local spacing is the rim's (m / rho)^(1/2): the plain lattice's disc is sqrt 2 of it, and
  // with four times the density (half the local spacing) twice that in the lattice's spacing.
  EXPECT_NEAR(Probe(lattice_with_hole(-1), {}, at(20, 20)).local(0), std::sqrt(2.0), kTol);
  Particles<2> dense = lattice_with_hole(-1);
  for (Index i = 0; i < dense.n_owned; ++i) dense.rho[i] *= 4;
  const Probe squeezed(dense, {}, at(20, 20) + "\nspacing = 0.025");
  EXPECT_NEAR(squeezed.diameter(0), std::sqrt(2.0), kTol);
  EXPECT_NEAR(squeezed.local(0), 2 * std::sqrt(2.0), 2 * kTol);
  // A hole farther from the point than the radius is not seen: 2 spacings away, radius 1.
  const Probe far(lattice_with_hole(1), {}, at(24, 20) + "\nradius = 1");
  EXPECT_NEAR(far.diameter(0), std::sqrt(2.0), kTol);
}

TEST(VoidProbe, WallsBoundTheDisc) {
  // A plate through the 3 x 3 hole's centre: the disc stays on one side, touching the plate and
  // two particles of the full column two spacings away (half a spacing above and below its
  // centre): its radius r solves r^2 = (2 - r)^2 + 1/4 (spacings), r = 17/16: 2.125, not 4.
  Wall<2> plate;
  plate.point = Vec<2>(20 * kDx, 20 * kDx);
  plate.normal = Vec<2>(-1, 0);
  plate.half_extent = 5 * kDx;
  plate.two_sided = true;
  const Probe cut(lattice_with_hole(1), {plate}, at(20, 20));
  EXPECT_NEAR(cut.diameter(0), 2.125, kTol);
  EXPECT_LE(cut.diameter(0), 2.125 + 1e-9);
  // The plate's ends are the default points: (0.5, 0.375) and (0.5, 0.625), 5 spacings from
  // the hole, the lattice's sqrt 2 near each.
  const Probe tips(lattice_with_hole(1), {plate}, "");
  ASSERT_EQ(tips.vp->find("times")->items().at(0).second.find("points")->items().size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) EXPECT_NEAR(tips.diameter(k), std::sqrt(2.0), kTol);
  // Behind a symmetry plane (y = 0.5, the half y > 0.5 kept) an end is a mirror image: only the
  // end in front is measured.
  Wall<2> mirror;
  mirror.point = Vec<2>(0.5, 0.5);
  mirror.normal = Vec<2>(0, 1);
  mirror.symmetry = true;
  const Probe half(lattice_with_hole(1), {plate, mirror}, "");
  const Json& points = *half.vp->find("times")->items().at(0).second.find("points");
  ASSERT_EQ(points.items().size(), 1u);
  EXPECT_NEAR(points.items().at(0).second.find("point")->items().at(1).second.number(), 0.625,
              1e-12);
  // A one-sided wall half a spacing past the lattice's right edge (x = 1.0125, gas on its
  // left): no centre behind it, and it bounds the discs in front: the lattice's sqrt 2 at its
  // edge, where without it the empty half-plane would count (a 7-spacing disc 3 spacings out).
  Wall<2> right;
  right.point = Vec<2>(1 + kDx / 2, 0.5);
  right.normal = Vec<2>(-1, 0);
  const std::string edge = "points=1.0125,0.5";
  EXPECT_NEAR(Probe(lattice_with_hole(-1), {right}, edge).diameter(0), std::sqrt(2.0), kTol);
  EXPECT_GT(Probe(lattice_with_hole(-1), {}, edge).diameter(0), 5.0);
}

void make_probe(const std::string& params) {
  test::make<Postprocessor, 2>("void_probe", params);
}

TEST(VoidProbe, NothingToMeasureWritesNothingAndBadParametersAreErrors) {
  EXPECT_EQ(Probe(lattice_with_hole(0), {}, "").vp, nullptr);  // no point, no plate
  EXPECT_THROW(make_probe("points=0.5"), InputError);
  EXPECT_THROW(make_probe("points=0.5,x"), InputError);
  EXPECT_THROW(make_probe("spacing=0"), InputError);
}

}  // namespace
}  // namespace cspm
