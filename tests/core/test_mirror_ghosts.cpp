// Tests of the ghost rows in the particle store: Particles::resize_ghosts keeps the owned
// particles, and MirrorGhosts::append writes the same ghosts into the store as build copies.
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

TEST(MirrorGhosts, AppendWritesTheGhostsBuildCopies) {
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
  Particles<2> owned = line_of(n);
  MirrorGhosts<2> copying, in_place;
  const Particles<2>& built = copying.build(owned, walls, t, support);
  const Index g = built.size() - n;
  ASSERT_GT(g, 0);
  Particles<2> ps = line_of(n);
  in_place.append(ps, walls, t, support);
  ASSERT_EQ(ps.size(), n + g);
  EXPECT_EQ(ps.n_owned, n);
  EXPECT_EQ(ps.x, built.x);
  EXPECT_EQ(ps.v, built.v);
  EXPECT_EQ(ps.rho, built.rho);
  EXPECT_EQ(ps.h, built.h);
  EXPECT_EQ(ps.flags, built.flags);
  EXPECT_EQ(ps.fields.at("tracer"), built.fields.at("tracer"));
  EXPECT_EQ(ps.flags[n], kFlagGhost);
  // Without walls, append leaves no ghost rows.
  in_place.append(ps, {}, t, support);
  EXPECT_EQ(ps.size(), n);
}

}  // namespace
}  // namespace cspm
