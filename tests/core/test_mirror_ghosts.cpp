// Tests of the ghost rows in the particle store: internal::resize_ghosts keeps the owned
// particles, MirrorGhosts::append writes the mirror image of each particle near a wall and keeps
// its rows, within a margin, while they hold every ghost needed; the plate filter drops the
// pairs through a plate.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cspm/particles.hpp>
#include <cspm_internal/neighbour_store.hpp>
#include <cspm_internal/particle_arrays.hpp>
#include <random>
#include <utility>
#include <vector>

#include "../../core/src/mirror_ghosts.hpp"
#include "support.hpp"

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
    ps.id[i] = 5 * i + 3;  // not the index: a copy that took the index instead would show
    ps.fields["tracer"][i] = -double(i);
  }
  return ps;
}

/// A finite two-sided wall (a plate) through `point` with this normal and half extent, moving
/// at `velocity` from t = 0.
Wall<2> plate(const Vec<2>& point, const Vec<2>& normal, double half_extent,
              const Vec<2>& velocity = Vec<2>::Zero()) {
  Wall<2> w;
  w.point = point;
  w.normal = normal;
  w.half_extent = half_extent;
  w.two_sided = true;
  test::move_at(w, velocity, 0.0);
  return w;
}

TEST(Particles, ResizeGhostsKeepsTheOwnedParticles) {
  const Index n = 300000;  // arrays of 2.4-4.8 MB: above kHugeBytes
  const Particles<2> ref = line_of(n);
  Particles<2> ps = line_of(n);
  for (const Index g : {Index(17), Index(40000), Index(5), Index(0)}) {
    internal::resize_ghosts(ps, g);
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
    EXPECT_EQ(ps.id.head(n), ref.id);
    EXPECT_EQ(ps.fields.at("tracer").head(n), ref.fields.at("tracer"));
  }
}

// The last good state of a step is a copy: every array, the ids among them.
TEST(Particles, CopyParticlesCopiesEveryArrayAndTheIds) {
  const Particles<2> from = line_of(1000);
  Particles<2> to = line_of(10);
  internal::copy_particles(from, to);
  EXPECT_EQ(to.n_owned, from.n_owned);
  EXPECT_EQ(to.x, from.x);
  EXPECT_EQ(to.flags, from.flags);
  EXPECT_EQ(to.id, from.id);
  EXPECT_EQ(to.fields.at("tracer"), from.fields.at("tracer"));
}

TEST(MirrorGhosts, AppendsTheMirrorImageOfEveryParticleNearAWall) {
  const Index n = 2000;
  std::vector<Wall<2>> walls(2);
  // The plate first: the rows go by particle (the left wall's first), not wall by wall.
  walls[0] = plate({0.6, 0.5}, {-1, 0}, 0.2, {0.5, 0});  // moving, across the line
  walls[0].name = "plate";
  walls[1].name = "left";  // infinite, at x = 0
  walls[1].normal << 1, 0;
  const double t = 0.1, support = 2;
  const Particles<2> owned = line_of(n);
  // Each thread writes the ghosts of its share of the particles: on 3 threads the left wall's
  // come from thread 0's share, the plate's from thread 1's (0.6 n), none from thread 2's.
  const int saved = omp_get_max_threads();
  for (const int threads : {1, 3}) {
    SCOPED_TRACE(threads);
    omp_set_num_threads(threads);
    Particles<2> ps = line_of(n);
    MirrorGhosts<2> ghosts;
    ghosts.append(ps, walls, t, support);
    EXPECT_EQ(ps.n_owned, n);
    EXPECT_EQ(ps.x.leftCols(n), owned.x);  // the owned particles are left alone
    EXPECT_EQ(ps.v.leftCols(n), owned.v);
    // By particle, then wall: each particle within support h of a face it is on (either face
    // of the plate) and over the wall, mirrored through it.
    Index gi = n;
    for (Index i = 0; i < n; ++i)
      for (const Wall<2>& w : walls) {
        const Vec<2> y = owned.x.col(i);
        const double d = w.distance(y, t), reach = support * owned.h[i];
        if (!((d >= 0 || w.two_sided) && std::abs(d) < reach && w.covers(y, t, reach))) continue;
        ASSERT_LT(gi, ps.size()) << "too few ghosts";
        EXPECT_NEAR((ps.x.col(gi) - (y - 2 * d * w.normal)).norm(), 0, 1e-15) << gi;
        const Vec<2> vb = w.velocity_at(t), vi = owned.v.col(i);
        EXPECT_NEAR((ps.v.col(gi) - (vi - 2 * (vi - vb).dot(w.normal) * w.normal)).norm(), 0,
                    1e-12);
        EXPECT_EQ(ps.m[gi], owned.m[i]);
        EXPECT_EQ(ps.rho[gi], owned.rho[i]);
        EXPECT_EQ(ps.u[gi], owned.u[i]);
        EXPECT_EQ(ps.p[gi], owned.p[i]);
        EXPECT_EQ(ps.c[gi], owned.c[i]);
        EXPECT_EQ(ps.h[gi], owned.h[i]);
        EXPECT_EQ(ps.fields.at("tracer")[gi], owned.fields.at("tracer")[i]);
        EXPECT_EQ(ps.flags[gi], kFlagGhost);
        EXPECT_EQ(ps.id[gi], owned.id[i]);  // a ghost has its source's identity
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
  omp_set_num_threads(saved);
}

/// The owned particle each ghost row of ps mirrors (line_of's tracer is -i).
std::vector<Index> sources(const Particles<2>& ps) {
  std::vector<Index> s;
  for (Index gi = ps.n_owned; gi < ps.size(); ++gi) s.push_back(Index(-ps.fields.at("tracer")[gi]));
  return s;
}

TEST(MirrorGhosts, KeepsItsRowsWhileTheyHoldEveryGhostNeeded) {
  const Index n = 200;
  std::vector<Wall<2>> walls(1);  // infinite, at x = 0
  walls[0].normal << 1, 0;
  // x_i = (i + 0.5) / n, h = 1.5 / n: within support x h = 3 / n of the wall are particles
  // 0-2, within that x (1 + margin) = 6 / n particles 0-5.
  const double support = 2, margin = 1;
  Particles<2> ps = line_of(n);
  MirrorGhosts<2> ghosts;
  ghosts.append(ps, walls, 0, support, margin);
  EXPECT_TRUE(ghosts.renewed());
  EXPECT_EQ(sources(ps), (std::vector<Index>{0, 1, 2, 3, 4, 5}));
  const long layout = ghosts.layout();
  ghosts.hide_spare(ps);  // 3-5 are not needed: no pair may reach them
  for (Index k = 0; k < 6; ++k) {
    const Vec<2> y = ps.x.col(k), image(-y[0], y[1]);
    if (k < 3)
      EXPECT_NEAR((ps.x.col(n + k) - image).norm(), 0, 1e-15) << k;
    else
      EXPECT_TRUE(std::isinf(ps.x(0, n + k)) && std::isinf(ps.x(1, n + k))) << k;
  }
  // Away from the wall by 1 / n: 0 and 1 needed, the rows kept (and written again).
  internal::resize_ghosts(ps, 0);
  ps.x.row(0).array() += 1.0 / n;
  ghosts.append(ps, walls, 0, support, margin);
  EXPECT_FALSE(ghosts.renewed());
  EXPECT_EQ(ghosts.layout(), layout);
  EXPECT_EQ(sources(ps), (std::vector<Index>{0, 1, 2, 3, 4, 5}));
  EXPECT_NEAR(ps.x(0, n + 5), -ps.x(0, 5), 1e-15);  // spare, but at its image until hidden
  // Particle 7 next to the wall needs a ghost it has no row for: new rows, from the margin.
  ps.x(0, 7) = 0.5 / n;
  ghosts.append(ps, walls, 0, support, margin);
  EXPECT_TRUE(ghosts.renewed());
  EXPECT_NE(ghosts.layout(), layout);
  EXPECT_EQ(sources(ps), (std::vector<Index>{0, 1, 2, 3, 4, 7}));
  // renew: chosen again, though nothing moved.
  const long before = ghosts.layout();
  ghosts.append(ps, walls, 0, support, margin, MirrorGhosts<2>::Rows::renew);
  EXPECT_TRUE(ghosts.renewed());
  EXPECT_NE(ghosts.layout(), before);
  // keep: the same rows without a scan, written again from the particles; the spare ones
  // (2-4, beyond support x h since the move away) hidden by append itself.
  EXPECT_TRUE(ghosts.keepable(walls, 0, n));
  internal::resize_ghosts(ps, 0);
  ps.x(1, 7) += 1e-3;
  ghosts.append(ps, walls, 0, support, margin, MirrorGhosts<2>::Rows::keep);
  EXPECT_FALSE(ghosts.renewed());
  EXPECT_EQ(ghosts.layout(), before + 1);
  EXPECT_EQ(sources(ps), (std::vector<Index>{0, 1, 2, 3, 4, 7}));
  for (const Index k : {0, 1, 5}) {  // rows of particles 0, 1, 7
    const Index i = sources(ps)[std::size_t(k)];
    EXPECT_NEAR((ps.x.col(n + k) - Vec<2>(-ps.x(0, i), ps.x(1, i))).norm(), 0, 1e-15) << k;
  }
  for (const Index k : {2, 3, 4}) EXPECT_TRUE(std::isinf(ps.x(0, n + k))) << k;
  // Not once the wall has moved, nor for another particle count.
  EXPECT_FALSE(ghosts.keepable(walls, 0, n - 1));
  test::move_at(walls[0], Vec<2>(0.1, 0), 0.0);
  EXPECT_FALSE(ghosts.keepable(walls, 0.5, n));
}

// The ghost rows kept within the margin and the Verlet candidates among them give the pairs of a
// full search with the ghosts needed at every call, bit for bit: h varies by a factor 3, so a
// spare ghost row (beyond support x h_i of its wall) is within support x h_ij of neighbours j of
// larger h, and would add pairs if it were not hidden.
TEST(WallNeighbours, WithASkinThePairsOfAFullSearch) {
  const Index n = 1500;
  std::vector<Wall<2>> walls(2);
  walls[0].normal << 1, 0;                     // infinite, at x = 0
  walls[1] = plate({0.6, 0.5}, {-1, 0}, 0.2);  // across the square
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0), factor(0.5, 1.5), kick(-1.0, 1.0);
  Particles<2> a;
  a.resize(n);
  for (Index i = 0; i < n; ++i) {
    a.x.col(i) << unit(rng), unit(rng);
    a.h[i] = 1.2 / std::sqrt(double(n)) * factor(rng);
  }
  Particles<2> b = a;
  const auto kernel = test::make<Kernel, 2>("cubic_spline");
  auto search_a = test::make<NeighbourSearch, 2>("cell_list");
  auto search_b = test::make<NeighbourSearch, 2>("cell_list");
  const double skin = 0.2;
  WallNeighbours<2> kept(true, *search_a, *kernel, skin, walls);
  WallNeighbours<2> full(true, *search_b, *kernel, 0.0, walls);
  const int calls = 16;
  for (int call = 0; call < calls; ++call) {
    SCOPED_TRACE("call " + std::to_string(call));
    NeighbourStore<2> na, nb;
    kept.build(a, 0.0, 1.0, PairData::gradients, na);
    full.build(b, 0.0, 1.0, PairData::gradients, nb);
    for (Index i = 0; i < n; ++i)
      ASSERT_EQ(test::sorted_row(na, a.x, i), test::sorted_row(nb, b.x, i)) << "row " << i;
    internal::resize_ghosts(a, 0);
    internal::resize_ghosts(b, 0);
    for (Index i = 0; i < n; ++i) {  // moves of up to a quarter of what the skin allows
      const Vec<2> d(kick(rng), kick(rng));
      a.x.col(i) += 0.25 * 0.5 * skin * kernel->support() * a.h[i] * d;
    }
    b.x = a.x;
  }
  EXPECT_EQ(full.verlet().builds(), calls);
  EXPECT_GT(kept.verlet().builds(), 1);  // searched again on the way, not only at the start
  EXPECT_LT(kept.verlet().builds(), calls / 2);
}

// The plate filter drops exactly the pairs its definition says, on 1 and 2 threads: a pair
// whose segment crosses a plate, and a plate's ghost unless seen from its source's face through
// the plate (each ghost's source and wall found by mirroring it back). Two plates, one tilted
// and one moving (its displacement at t), h varying by a factor 3.
TEST(WallNeighbours, ThePlateFilterDropsThePairsThroughAPlate) {
  const Index n = 2000;
  const double t = 0.5;
  std::vector<Wall<2>> walls(3);
  walls[0].normal << 1, 0;  // infinite, at x = 0
  walls[1] = plate({0.55, 0.45}, {-1, 0}, 0.2, {0.1, 0.06});
  walls[2] = plate({0.3, 0.75}, {0.6, 0.8}, 0.12);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0), factor(0.5, 1.5);
  Particles<2> ps;
  ps.resize(n);
  for (Index i = 0; i < n; ++i) {
    ps.x.col(i) << unit(rng), unit(rng);
    ps.h[i] = 1.5 / std::sqrt(double(n)) * factor(rng);
  }
  const auto kernel = test::make<Kernel, 2>("cubic_spline");
  const double support = kernel->support();
  const int before = omp_get_max_threads();
  for (const int threads : {1, 2}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    omp_set_num_threads(threads);
    auto search = test::make<NeighbourSearch, 2>("cell_list");
    WallNeighbours<2> wn(true, *search, *kernel, 0.0, walls);
    internal::resize_ghosts(ps, 0);
    NeighbourStore<2> nb;
    wn.build(ps, t, 1.0, PairData::gradients, nb);
    // Each plate ghost's source and plate.
    std::vector<std::pair<Index, std::size_t>> of(std::size_t(ps.size() - n), {-1, 0});
    for (Index g = n; g < ps.size(); ++g)
      for (std::size_t w = 1; w < walls.size(); ++w) {
        const Vec<2> s = walls[w].shift(t), y = ps.x.col(g);
        const Vec<2> back = y - 2 * walls[w].distance_at(y, s) * walls[w].normal;
        for (Index i = 0; i < n; ++i)
          if ((ps.x.col(i) - back).norm() < 1e-12) of[std::size_t(g - n)] = {i, w};
      }
    Index ghost_pairs = 0, through = 0;  // through: the other pairs dropped
    for (Index i = 0; i < n; ++i) {
      const Vec<2> xi = ps.x.col(i);
      std::vector<Index> want, got;
      for (Index j = 0; j < ps.size(); ++j) {
        const Vec<2> xj = ps.x.col(j);
        if (j == i || !((xi - xj).norm() < support * 0.5 * (ps.h[i] + ps.h[j]))) continue;
        bool keep = true;
        const auto [source, w] =
            j >= n ? of[std::size_t(j - n)] : std::pair<Index, std::size_t>{-1, 0};
        if (source >= 0) {
          const Wall<2>& plate = walls[w];
          keep = (plate.distance(xi, t) > 0) == (plate.distance(ps.x.col(source), t) > 0) &&
                 plate.crossed(xi, t, xj, t);
          ++ghost_pairs;
        } else {
          for (std::size_t p = 1; p < walls.size(); ++p)
            keep = keep && !walls[p].crossed(xi, t, xj, t);
          through += !keep;
        }
        if (keep) want.push_back(j);
      }
      for (Index e = nb.offset[std::size_t(i)]; e < nb.offset[std::size_t(i) + 1]; ++e)
        got.push_back(nb.j[std::size_t(e)]);
      std::sort(got.begin(), got.end());
      ASSERT_EQ(got, want) << "row " << i;
    }
    // The test sees the filter at work (7540 pairs with a plate's ghost, 864 others dropped).
    EXPECT_GT(ghost_pairs, 5000);
    EXPECT_GT(through, 500);
  }
  omp_set_num_threads(before);
}

}  // namespace
}  // namespace cspm
