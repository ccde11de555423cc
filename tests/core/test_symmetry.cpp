// Tests of symmetry planes (core/src/symmetry.hpp, mirror_ghosts.hpp): the ghosts of a quarter
// give each kept particle exactly the pairs it has in the full field; the cut keeps the side in
// front of the planes and rejects what is not a symmetry plane; the full field mirrored back.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cspm/deck.hpp>
#include <cspm/errors.hpp>
#include <cspm_internal/neighbour_store.hpp>
#include <cspm_internal/particle_arrays.hpp>
#include <random>
#include <vector>

#include "../../core/src/mirror_ghosts.hpp"
#include "../../core/src/symmetry.hpp"
#include "support.hpp"

namespace cspm {
namespace {

Wall<2> wall(const std::string& name, const Vec<2>& point, const Vec<2>& normal) {
  Wall<2> w;
  w.name = name;
  w.point = point;
  w.normal = normal;
  return w;
}

Wall<2> plane(const std::string& name, const Vec<2>& normal) {
  Wall<2> w = wall(name, Vec<2>::Zero(), normal);
  w.symmetry = true;
  return w;
}

/// The quarter q (x, y > 0) and its images through x = 0, y = 0 and both: the full field, the
/// image k (bit 0: x, bit 1: y) of particle i at k x n + i.
Particles<2> full_of(const Particles<2>& q) {
  std::vector<Wall<2>> planes{plane("xsym", {1, 0}), plane("ysym", {0, 1})};
  Particles<2> f;
  mirrored_field(q, planes, 0, f);
  return f;
}

// A quarter of the box [-1, 1]^2 with a plate across y = 0 (x = 0.5, |y| <= 0.3), h varying by a
// factor 3: with the planes x = 0 and y = 0 its ghosts (through a plane, through both at the
// corner, a box wall's and the plate's mirrored through a plane) give every kept particle the
// neighbours it has in the full field, bit for bit (the images of an axis plane are exact), on
// every call while the particles move and the Verlet list and the ghost rows are kept or renewed.
TEST(SymmetryPlanes, TheGhostsGiveTheFullFieldsPairsBitForBit) {
  const Index n = 1200;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0), factor(0.6, 1.8), kick(-1.0, 1.0);
  Particles<2> q;
  q.resize(n);
  for (Index i = 0; i < n; ++i) {
    q.x.col(i) << 0.005 + 0.99 * unit(rng), 0.005 + 0.99 * unit(rng);
    q.h[i] = 1.3 / std::sqrt(4.0 * double(n)) * factor(rng);
  }
  Wall<2> plate = wall("plate", {0.5, 0}, {-1, 0});
  plate.half_extent = 0.3;
  plate.two_sided = true;
  const std::vector<Wall<2>> box{wall("xlo", {-1, 0}, {1, 0}), wall("xhi", {1, 0}, {-1, 0}),
                                 wall("ylo", {0, -1}, {0, 1}), wall("yhi", {0, 1}, {0, -1}), plate};
  const std::vector<Wall<2>> quarter{box[1], box[3], plate, plane("xsym", {1, 0}),
                                     plane("ysym", {0, 1})};
  const auto kernel = test::make<Kernel, 2>("cubic_spline");
  auto search_q = test::make<NeighbourSearch, 2>("cell_list");
  auto search_f = test::make<NeighbourSearch, 2>("cell_list");
  const double skin = 0.2;
  WallNeighbours<2> part(true, *search_q, *kernel, skin, quarter);
  WallNeighbours<2> full(true, *search_f, *kernel, skin, box);
  long compared = 0;
  for (int call = 0; call < 12; ++call) {
    SCOPED_TRACE("call " + std::to_string(call));
    Particles<2> f = full_of(q);
    NeighbourStore<2> nq, nf;
    part.build(q, 0.0, 1.0, PairData::gradients, nq);
    full.build(f, 0.0, 1.0, PairData::gradients, nf);
    for (Index i = 0; i < n; ++i) {
      const auto a = test::sorted_row(nq, q.x, i), b = test::sorted_row(nf, f.x, i);
      ASSERT_EQ(a, b) << "particle " << i << " at (" << q.x(0, i) << ", " << q.x(1, i) << ")";
      compared += long(a.size());
    }
    internal::resize_ghosts(q, 0);
    for (Index i = 0; i < n; ++i) {  // moves within the skin, kept in front of the planes
      q.x.col(i) += 0.1 * skin * kernel->support() * q.h[i] * Vec<2>(kick(rng), kick(rng));
      q.x.col(i) = q.x.col(i).cwiseAbs();
    }
  }
  EXPECT_GT(compared, 12 * n * 5);  // about 8 neighbours a particle
  EXPECT_GT(part.verlet().builds(), 1);
  EXPECT_LT(part.verlet().builds(), 12);  // the rows were kept on the way too
}

Particles<2> lattice(double shift) {
  Particles<2> ps;
  ps.resize(16);
  for (Index i = 0; i < 16; ++i) {
    ps.x.col(i) << double(i % 4) - 1.5 + shift, double(i / 4) - 1.5;
    ps.v.col(i) << 1.0 + double(i), 2.0;
    ps.h[i] = 1;
    ps.m[i] = 1;
    ps.id[i] = 100 + i;
  }
  return ps;
}

TEST(SymmetryPlanes, TheCutKeepsTheSideInFrontAndTheWallsThatReachIt) {
  const Deck deck = Deck::from_ini_text("[scene]\ntype = x\n", "cut.ini");
  Particles<2> ps = lattice(0);
  std::vector<Wall<2>> walls{wall("xlo", {-2, 0}, {1, 0}), wall("xhi", {2, 0}, {-1, 0}),
                             wall("ylo", {0, -2}, {0, 1}), plane("xsym", {1, 0}),
                             plane("ysym", {0, 1})};
  std::vector<std::vector<std::string>> treatments{{"a"}, {"b"}, {"c"}, {}, {}};
  const SymmetryCut cut = cut_to_symmetry(deck, ps, walls, treatments);
  EXPECT_EQ(cut.copies(), 4);
  EXPECT_EQ(cut.scene_particles, 16);
  ASSERT_EQ(ps.n_owned, 4);
  for (Index i = 0; i < 4; ++i) {
    EXPECT_GT(ps.x(0, i), 0);
    EXPECT_GT(ps.x(1, i), 0);
  }
  EXPECT_EQ(ps.id[0], 100 + 10);  // the ids of the scene kept
  EXPECT_EQ(cut.dropped_walls, (std::vector<std::string>{"xlo", "ylo"}));
  ASSERT_EQ(walls.size(), 3u);
  EXPECT_EQ(walls[0].name, "xhi");
  EXPECT_EQ(treatments, (std::vector<std::vector<std::string>>{{"b"}, {}, {}}));
}

TEST(SymmetryPlanes, WhatIsNotASymmetryPlaneIsAnErrorNamingIt) {
  const Deck deck =
      Deck::from_ini_text("[scene]\ntype = x\n[wall.tilted]\ntype = symmetry\n", "bad.ini");
  const auto error = [&](std::vector<Wall<2>> walls, Particles<2> ps) {
    std::vector<std::vector<std::string>> t(walls.size());
    try {
      cut_to_symmetry(deck, ps, walls, t);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::string e = error({plane("xsym", {1, 0})}, lattice(0.5));  // a column on x = 0
  EXPECT_NE(e.find("lies on symmetry plane 'xsym'"), std::string::npos) << e;
  EXPECT_NE(e.find("[scene] (the scene's wall 'xsym')"), std::string::npos) << e;
  e = error({plane("xsym", {1, 0}), plane("tilted", Vec<2>(1, 1).normalized())}, lattice(0));
  EXPECT_NE(e.find("bad.ini:"), std::string::npos) << e;  // the tilted one's section
  EXPECT_NE(e.find("not perpendicular to symmetry plane 'xsym'"), std::string::npos) << e;
  Wall<2> moving = plane("xsym", {1, 0});
  test::move_at(moving, Vec<2>(1, 0), 0.0);
  e = error({moving}, lattice(0));
  EXPECT_NE(e.find("must stand still"), std::string::npos) << e;
  Wall<2> finite = plane("xsym", {1, 0});
  finite.half_extent = 1;
  e = error({finite}, lattice(0));
  EXPECT_NE(e.find("must be infinite"), std::string::npos) << e;
}

TEST(SymmetryPlanes, TheFullFieldIsEveryImageWithItsNormalVelocityReversed) {
  Particles<2> q = lattice(0);
  q.require_field("tracer").setLinSpaced(16, 0, 15);
  const std::vector<Wall<2>> walls{wall("xhi", {2, 0}, {-1, 0}), plane("ysym", {0, 1})};
  Particles<2> f;
  mirrored_field(q, walls, 1000, f);
  ASSERT_EQ(f.n_owned, 32);
  for (Index i = 0; i < 16; ++i) {
    EXPECT_EQ(f.x.col(i), q.x.col(i));
    EXPECT_EQ(f.x.col(16 + i), Vec<2>(q.x(0, i), -q.x(1, i)));
    EXPECT_EQ(f.v.col(16 + i), Vec<2>(q.v(0, i), -q.v(1, i)));
    EXPECT_EQ(f.id[16 + i], q.id[i] + 1000);
    EXPECT_EQ(f.fields.at("tracer")[16 + i], q.fields.at("tracer")[i]);
  }
}

}  // namespace
}  // namespace cspm
