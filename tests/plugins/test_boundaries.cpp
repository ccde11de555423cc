// Unit tests of walls and the three boundary treatments (METHOD.md section 3): which particles
// are boundary particles, and what each treatment does to them, for fixed and moving walls.
#include <gtest/gtest.h>

#include <cspm/boundary.hpp>
#include <cspm/wall_contact.hpp>

#include "support.hpp"

namespace cspm {
namespace {

/// A vertical wall at x = 0 in 2D, gas on the right (normal +x), optionally moving.
Wall<2> wall_2d(double vx = 0, double half_extent = INFINITY) {
  Wall<2> w;
  w.name = "w";
  w.normal = Vec<2>(1, 0);
  w.half_extent = half_extent;
  if (vx != 0) test::move_at(w, Vec<2>(vx, 0), 0.0);
  return w;
}

/// Particles of spacing 0.1 (volume 0.01) at the given positions and velocities.
Particles<2> particles(const std::vector<Vec<2>>& x, const std::vector<Vec<2>>& v) {
  Particles<2> ps;
  ps.resize(Index(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i) {
    ps.x.col(Index(i)) = x[i];
    ps.v.col(Index(i)) = v[i];
    ps.m[Index(i)] = 0.01;
    ps.rho[Index(i)] = 1;
    ps.h[Index(i)] = 0.1;
  }
  return ps;
}

TEST(Walls, BoundaryParticlesAreWithinReachOfTheWall) {
  const std::vector<Wall<2>> walls{wall_2d(0, 0.5)};
  const auto ps = particles({{0.05, 0}, {0.099, 0.2}, {0.15, 0}, {-0.02, 0}, {0.05, 0.7}},
                            std::vector<Vec<2>>(5, Vec<2>::Zero()));
  std::vector<WallContact<2>> c;
  find_wall_contacts(ps, walls, 0.0, 1.0, c);
  // Within one spacing (0.1) in front, or behind; particle 4's projection misses the finite
  // wall (|y| = 0.7 > 0.5 + 0.1).
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].particle, 0);
  EXPECT_EQ(c[1].particle, 1);
  EXPECT_EQ(c[2].particle, 3);
  EXPECT_NEAR(c[0].distance, 0.05, 1e-15);
  EXPECT_NEAR(c[0].dn, 0.1, 1e-15);
  EXPECT_NEAR(c[2].distance, -0.02, 1e-15);
}

TEST(Walls, TwoSidedFiniteWallCrossing) {
  Wall<2> w = wall_2d(0, 0.2);
  w.two_sided = true;
  EXPECT_TRUE(w.crossed(Vec<2>(-0.01, 0.1), 0, Vec<2>(0.01, 0.1), 1));
  EXPECT_FALSE(w.crossed(Vec<2>(-0.01, 0.3), 0, Vec<2>(0.01, 0.3), 1));  // past its end
  EXPECT_FALSE(w.crossed(Vec<2>(0.01, 0.1), 0, Vec<2>(0.02, 0.1), 1));
  std::vector<WallContact<2>> c;
  find_wall_contacts(particles({{-0.05, 0}}, {Vec<2>::Zero()}), {w}, 0.0, 1.0, c);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].normal, Vec<2>(-1, 0));  // the face the particle is on
  EXPECT_NEAR(c[0].distance, 0.05, 1e-15);
}

TEST(Walls, MovingWallPosition) {
  Wall<1> w;
  w.point[0] = 0.6;
  w.normal[0] = -1;
  test::move_at(w, Vec<1>(0.2), 0.4);
  EXPECT_DOUBLE_EQ(w.distance(Vec<1>(0.5), 0.3), 0.1);
  EXPECT_NEAR(w.distance(Vec<1>(0.5), 0.5), 0.12, 1e-15);
  EXPECT_EQ(w.velocity_at(0.3)[0], 0.0);
  EXPECT_EQ(w.velocity_at(0.45)[0], 0.2);
}

struct Treated {
  std::unique_ptr<BoundaryTreatment<2>> treatment;
  std::vector<Wall<2>> walls;
  StepContext<2> ctx;
  std::string name;
  std::map<std::string, double> events;  // the per-contact hook's, as the core counts them
  Treated(const std::string& name_, const std::string& params, Wall<2> wall) : name(name_) {
    treatment = test::make<BoundaryTreatment, 2>(name, params);
    walls = {wall};
    ctx.walls = &walls;
    ctx.t = 1.0;
    ctx.dt = 0.01;
  }
  /// After a step, as the core applies a treatment: its bulk hook, then its per-contact hook on
  /// each of its contacts at t + dt, the events counted as "<name>_<event>".
  void apply(Particles<2>& ps) {
    treatment->after_step(ps, ctx);
    const double reach = treatment->contact_reach();
    if (!(reach > 0)) return;
    const std::vector<std::string> names = treatment->contact_events();
    std::vector<WallContact<2>> contacts;
    find_wall_contacts(ps, walls, ctx.t + ctx.dt, reach, contacts);
    for (const auto& c : contacts) {
      const unsigned bits = treatment->after_contact(ps, c, ctx);
      for (std::size_t e = 0; e < names.size(); ++e) events[name + "_" + names[e]] += bits >> e & 1;
    }
  }
};

TEST(BoundaryZeroNormalVelocity, NormalVelocityBecomesTheWallsTangentialStays) {
  Treated r("zero_normal_velocity", "", wall_2d(0.3));
  // Wall at x = 0.3 * 1.01 = 0.303 after the step; particles just in front of it and one behind.
  auto ps = particles({{0.35, 0}, {0.29, 0}, {0.9, 0}}, {{-1, 0.5}, {-1, 0.2}, {-1, 0}});
  r.apply(ps);
  EXPECT_NEAR(ps.v(0, 0), 0.3, 1e-15);
  EXPECT_NEAR(ps.v(1, 0), 0.5, 1e-15);
  EXPECT_NEAR(ps.x(0, 1), 0.303, 1e-15);  // put back onto the wall's face
  EXPECT_EQ(ps.v(0, 2), -1.0);            // not a boundary particle
  EXPECT_EQ(r.events.at("zero_normal_velocity_particles_put_back_on_wall"), 1);
}

TEST(BoundaryZeroNormalVelocity, HeatKeepsTheStoppedKineticEnergyInTheWallsFrame) {
  for (const bool heat : {false, true}) {
    Treated r("zero_normal_velocity", heat ? "heat = true" : "", wall_2d(0.3));
    auto ps = particles({{0.35, 0}, {0.9, 0}}, {{-1, 0.5}, {-1, 0}});
    ps.u.setConstant(2.0);
    r.apply(ps);
    // Relative normal speed -1.3 stopped: (1.3)^2 / 2 = 0.845 per unit mass becomes heat (Eq.
    // B1), or is lost. In the wall's frame the particle's energy is then what it was:
    // (1.3^2 + 0.5^2) / 2 + 2 before, 0.5^2 / 2 + 2.845 after.
    EXPECT_NEAR(ps.u[0], heat ? 2.845 : 2.0, 1e-15);
    EXPECT_EQ(ps.u[1], 2.0);  // not a boundary particle
  }
}

TEST(BoundaryElasticImpact, MovingWallReflectionIsPhysical) {
  Treated r("elastic_impact", "", wall_2d(0.3));
  // Particle approaching the receding wall (relative normal speed -1.3): bounces to
  // v2 = v1 - 2((v1 - vB).n)n = (-1 + 2.6, 0.5) = (1.6, 0.5). The paper's Eq. 21 as extracted
  // (v_B with coefficient 1) would give 1.3 here.
  auto ps = particles({{0.33, 0}, {0.33, 0.2}, {0.30, 0}}, {{-1, 0.5}, {0.5, 0}, {-1, 0}});
  r.apply(ps);
  EXPECT_NEAR(ps.v(0, 0), 1.6, 1e-15);
  EXPECT_NEAR(ps.v(1, 0), 0.5, 1e-15);
  EXPECT_EQ(ps.v(0, 1), 0.5);  // faster than the wall, moving away: untouched
  // Particle 2 ended 0.003 behind the wall: mirrored to 0.003 in front, velocity reflected.
  EXPECT_NEAR(ps.x(0, 2), 0.306, 1e-15);
  EXPECT_NEAR(ps.v(0, 2), 1.6, 1e-15);
  // Relative normal speed is conserved: |v2 - vB| = |v1 - vB|.
  EXPECT_NEAR(std::abs(ps.v(0, 0) - 0.3), 1.3, 1e-15);
}

TEST(BoundaryModifiedEquations, ReplacesTheNormalNormalGradientOnly) {
  Treated r("modified_equations", "", wall_2d(0));
  r.ctx.t = 0;
  auto ps = particles({{0.04, 0}, {0.5, 0}}, {{-0.2, 0.1}, {-0.2, 0}});
  Rates<2> rates;
  rates.resize(2);
  Mat<2> g;
  g << 0.3, 0.7, -0.4, 0.9;  // g(l, k) = dv_k/dx_l
  rates.grad_v = {g, g};
  r.treatment->modify_gradients(ps, Neighbours<2>(), rates, r.ctx);
  // n = (1, 0): the xx entry becomes (v_i - v_B).n / distance = -0.2 / 0.04 = -5.
  EXPECT_NEAR(rates.grad_v[0](0, 0), -5.0, 1e-12);
  EXPECT_EQ(rates.grad_v[0](1, 1), 0.9);
  EXPECT_EQ(rates.grad_v[0](0, 1), 0.7);
  EXPECT_EQ(rates.grad_v[1], g);  // not a boundary particle
  auto spacing = test::make<BoundaryTreatment, 2>("modified_equations", "length = spacing");
  rates.grad_v = {g, g};
  spacing->modify_gradients(ps, Neighbours<2>(), rates, r.ctx);
  EXPECT_NEAR(rates.grad_v[0](0, 0), -0.2 / 0.1, 1e-12);  // the paper's dn_i = sqrt(V_i)
}

TEST(BoundaryModifiedEquations, LeavesParticlesPastAFiniteWallsEndAlone) {
  Wall<2> plate = wall_2d(0, 0.2);  // |y| <= 0.2
  plate.two_sided = true;
  Treated r("modified_equations", "", plate);
  r.ctx.t = 0;
  // Both 0.01 from the plate's plane: one faces the plate, one is 0.05 past its end (a
  // boundary particle for the leak guard, which covers dn beyond the ends, but in open gas).
  auto ps = particles({{0.01, 0.1}, {0.01, 0.25}}, {{-0.2, 0}, {-0.2, 0}});
  Rates<2> rates;
  rates.resize(2);
  const Mat<2> g = Mat<2>::Identity();
  rates.grad_v = {g, g};
  r.treatment->modify_gradients(ps, Neighbours<2>(), rates, r.ctx);
  EXPECT_NEAR(rates.grad_v[0](0, 0), -0.2 / 0.01, 1e-12);
  EXPECT_EQ(rates.grad_v[1], g);
  EXPECT_EQ(r.treatment->statistics().at("modified_equations_gradients_replaced"), 1);
}

TEST(BoundaryModifiedEquations, ZeroNormalGuardOnlyStopsParticlesAboutToCross) {
  Treated r("modified_equations", "zero_normal_velocity = true", wall_2d(0));
  r.ctx.t = 0;
  // dt = 0.01: particle 0 would travel 0.02 > 0.01 to the wall; particle 1 is 0.05 away.
  auto ps = particles({{0.01, 0}, {0.05, 0}}, {{-2, 0.1}, {-2, 0}});
  r.apply(ps);
  EXPECT_EQ(ps.v(0, 0), 0.0);
  EXPECT_EQ(ps.v(1, 0), 0.1);
  EXPECT_EQ(ps.v(0, 1), -2.0);
}

}  // namespace
}  // namespace cspm

namespace cspm {
namespace {

TEST(BoundaryImpact, RestitutionAndFrictionActOnTheRelativeVelocity) {
  // Wall at x = 0.303 after the step, moving at vx = 0.3. Particle 0 approaches at relative
  // normal speed -1.3 with a tangential velocity 0.5; particle 1 crossed the wall by 0.013.
  Treated r("impact", "restitution = 0.5\nfriction = 0.1", wall_2d(0.3));
  auto ps = particles({{0.35, 0}, {0.29, 0}, {0.9, 0}}, {{-1, 0.5}, {-1, 0.05}, {-1, 0}});
  r.apply(ps);
  // Normal: -e x (-1.3) = 0.65 relative, 0.95 absolute. Tangential: loses mu (1 + e) 1.3 =
  // 0.195 (particle 0), or all of it when that is more (particle 1: 0.05 < 0.195).
  EXPECT_NEAR(ps.v(0, 0), 0.3 + 0.65, 1e-14);
  EXPECT_NEAR(ps.v(1, 0), 0.5 - 0.195, 1e-14);
  EXPECT_NEAR(ps.v(1, 1), 0.0, 1e-15);
  EXPECT_NEAR(ps.x(0, 1), 0.303 + 0.5 * 0.013, 1e-14);  // put back at e x its depth
  EXPECT_EQ(ps.v.col(2), Vec<2>(-1, 0));                // far from the wall: untouched
  EXPECT_EQ(ps.flags[0] & kFlagBoundary, kFlagBoundary);
}

TEST(BoundaryImpact, ElasticImpactIsImpactWithEOneMuZeroBitForBit) {
  Treated a("impact", "", wall_2d(0.3)), b("elastic_impact", "", wall_2d(0.3));
  auto pa = particles({{0.35, 0.1}, {0.29, 0}, {0.31, 0}}, {{-1, 0.5}, {-0.7, 0.2}, {0.4, 0}});
  auto pb = pa;
  a.apply(pa);
  b.apply(pb);
  EXPECT_EQ(pa.v, pb.v);
  EXPECT_EQ(pa.x, pb.x);
  EXPECT_EQ(a.events.at("impact_impacts"), b.events.at("elastic_impact_impacts"));
}

}  // namespace
}  // namespace cspm
