// Tests of the ghost rows in the particle store: Particles::resize_ghosts keeps the owned
// particles, and MirrorGhosts::append writes the mirror image of each particle near a wall.
#include <gtest/gtest.h>

#include <cspm/particles.hpp>
#include <vector>

#include "../../core/src/mirror_ghosts.hpp"

namespace cspm {
namespace {

/// n particles on a line in y = 0.5 ... across x in (0, 1), every value distinct.
Particles<2> line_of(Index n) {
  Particles<2> ps;
  ps.require_field("tracer");
  ps.resize(n);
  for (Index i = 0; i < n; ++i) {
    ps.x.col(i) << (i + 0.5) / double(n), 0.5 + 0.01 * double(i % 7);
    ps.v.col(i) << 1.0 + i, -2.0 * i;
    ps.m[i] = 1 + 1e-3 * i;
    ps.rho[i] = 2 + 1e-3 * i;
    ps.u[i] = 3 + 1e-3 * i;
    ps.p[i] = 4 + 1e-3 * i;
    ps.c[i] = 5 + 1e-3 * i;
    ps.h[i] = 1.5 / double(n);
    ps.flags[i] = int(i % 3);
    ps.fields["tracer"][i] = -double(i);
  }
  return ps;
}

TEST(Particles, ResizeGhostsKeepsTheOwnedParticles) {
  const Index n = 300000;  // arrays of 2.4-4.8 MB: above kHugeBytes
  const Particles<2> ref = line_of(n);
  Particles<2> ps = line_of(n);
  for (const Index g : {Index(17), Index(40000), Index(5), Index(0)}) {
    ps.resize_ghosts(g);
    ASSERT_EQ(ps.size(), n + g);
    ASSERT_EQ(ps.n_owned, n);
    ASSERT_EQ(ps.x.cols(), n + g);
    ASSERT_EQ(ps.fields.at("tracer").size(), n + g);
    for (Index k = n; k < n + g; ++k) {  // ghost rows: overwritten, must not reach the owned
      ps.x.col(k).setConstant(-1);
      ps.m[k] = ps.fields["tracer"][k] = -1;
    }
    EXPECT_EQ(ps.x.leftCols(n), ref.x);
    EXPECT_EQ(ps.v.leftCols(n), ref.v);
    for (auto [a, b] : {std::pair{&ps.m, &ref.m},
                        {&ps.rho, &ref.rho},
                        {&ps.u, &ref.u},
                        {&ps.p, &ref.p},
                        {&ps.c, &ref.c},
                        {&ps.h, &ref.h}})
      EXPECT_EQ(a->head(n), *b);
    EXPECT_EQ(ps.flags.head(n), ref.flags);
    EXPECT_EQ(ps.fields.at("tracer").head(n), ref.fields.at("tracer"));
  }
}

TEST(MirrorGhosts, AppendsTheMirrorImageOfEveryParticleNearAWall) {
  const Index n = 2000;
  std::vector<Wall<2>> walls(2);
  walls[0].name = "left";  // infinite, at x = 0
  walls[0].normal << 1, 0;
  walls[1].name = "plate";  // a moving finite plate across the line
  walls[1].point << 0.6, 0.5;
  walls[1].normal << -1, 0;
  walls[1].half_extent = 0.2;
  walls[1].two_sided = true;
  walls[1].velocity << 0.5, 0;
  walls[1].start_time = 0;
  const double t = 0.1, support = 2;
  const Particles<2> owned = line_of(n);
  Particles<2> ps = line_of(n);
  MirrorGhosts<2> ghosts;
  ghosts.append(ps, walls, t, support);
  EXPECT_EQ(ps.n_owned, n);
  EXPECT_EQ(ps.x.leftCols(n), owned.x);  // the owned particles are left alone
  EXPECT_EQ(ps.v.leftCols(n), owned.v);
  // Wall by wall, ascending: each particle within support h of a face it is on (either face
  // of the plate) and over the wall, mirrored through it.
  Index gi = n;
  for (const Wall<2>& w : walls)
    for (Index i = 0; i < n; ++i) {
      const Vec<2> y = owned.x.col(i);
      const double d = w.distance(y, t), reach = support * owned.h[i];
      if (!((d >= 0 || w.two_sided) && std::abs(d) < reach && w.covers(y, t, reach))) continue;
      ASSERT_LT(gi, ps.size()) << "too few ghosts";
      EXPECT_NEAR((ps.x.col(gi) - (y - 2 * d * w.normal)).norm(), 0, 1e-15) << gi;
      const Vec<2> vb = w.velocity_at(t), vi = owned.v.col(i);
      EXPECT_NEAR((ps.v.col(gi) - (vi - 2 * (vi - vb).dot(w.normal) * w.normal)).norm(), 0, 1e-12);
      EXPECT_EQ(ps.m[gi], owned.m[i]);
      EXPECT_EQ(ps.rho[gi], owned.rho[i]);
      EXPECT_EQ(ps.u[gi], owned.u[i]);
      EXPECT_EQ(ps.p[gi], owned.p[i]);
      EXPECT_EQ(ps.c[gi], owned.c[i]);
      EXPECT_EQ(ps.h[gi], owned.h[i]);
      EXPECT_EQ(ps.fields.at("tracer")[gi], owned.fields.at("tracer")[i]);
      EXPECT_EQ(ps.flags[gi], kFlagGhost);
      ++gi;
    }
  EXPECT_GT(gi, n + 3);  // both walls have ghosts
  EXPECT_EQ(ps.size(), gi) << "too many ghosts";
  // Again with the ghosts in place: the same rows; without walls: none.
  const Points<2> x = ps.x;
  ghosts.append(ps, walls, t, support);
  EXPECT_EQ(ps.x, x);
  ghosts.append(ps, {}, t, support);
  EXPECT_EQ(ps.size(), n);
}

}  // namespace
}  // namespace cspm
