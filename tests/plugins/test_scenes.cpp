// Unit tests of the shock_tube scene: the paper's layout (320 + 80 equal masses on [-0.6, 0.6]),
// spacing instead of counts, the Riemann data, and the errors on inconsistent input.
#include <gtest/gtest.h>

#include <cspm/eos.hpp>
#include <cspm/errors.hpp>
#include <cspm/scene.hpp>

#include "support.hpp"

namespace cspm {
namespace {

const std::string kTube = "edges = -0.6 0 0.6\nrho = 1 0.25\np = 1 0.1795\n";

SceneSetup<1> build(const std::string& params) {
  auto eos = test::make<EquationOfState, 1>("ideal_gas");
  auto scene = test::make<Scene, 1>("shock_tube", params);
  return scene->build({eos.get(), 1.5});
}

TEST(SceneShockTube, PaperLayout) {
  const auto s = build(kTube + "particles = 320\nequal_mass = true\n");
  const auto& ps = s.particles;
  ASSERT_EQ(ps.size(), 400);
  EXPECT_DOUBLE_EQ(ps.x(0, 0), -0.6);
  EXPECT_NEAR(ps.x(0, 319), -0.001875, 1e-15);
  EXPECT_NEAR(ps.x(0, 320), 0.0075, 1e-15);
  EXPECT_NEAR(ps.x(0, 399), 0.6, 1e-15);
  for (Index i = 0; i < 400; ++i) EXPECT_NEAR(ps.m[i], 0.001875, 1e-15);
  EXPECT_DOUBLE_EQ(ps.u[0], 2.5);
  EXPECT_NEAR(ps.u[399], 1.795, 1e-12);
  EXPECT_NEAR(ps.h[0], 1.5 * 0.001875, 1e-15);
  EXPECT_NEAR(ps.h[399], 1.5 * 0.0075, 1e-15);
  ASSERT_TRUE(s.riemann);
  EXPECT_EQ(s.riemann->x0, 0.0);
  EXPECT_EQ(s.riemann->right.p, 0.1795);
}

TEST(SceneShockTube, SpacingAndExplicitCounts) {
  EXPECT_EQ(build(kTube + "spacing = 0.003\nequal_mass = true\n").particles.size(), 250);
  EXPECT_EQ(build(kTube + "spacing = 0.003\n").particles.size(), 400);
  EXPECT_EQ(build(kTube + "particles = 320 80\nequal_mass = true\n").particles.size(), 400);
  EXPECT_EQ(build(kTube + "particles = 10 20\n").particles.size(), 30);
  EXPECT_FALSE(build("edges = 0 1 2 3\nrho = 1 1 1\np = 1 1 1\nparticles = 5 5 5\n").riemann);
}

std::string error(const std::string& params) {
  try {
    build(params);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SceneShockTube, InconsistentInputIsAnError) {
  EXPECT_NE(error(kTube).find("exactly one of 'particles'"), std::string::npos);
  EXPECT_NE(error(kTube + "particles = 10 20\nspacing = 0.1\n").find("exactly one"),
            std::string::npos);
  EXPECT_NE(error(kTube + "particles = 320 70\nequal_mass = true\n").find("equal_mass"),
            std::string::npos);
  EXPECT_NE(error(kTube + "spacing = 0.007\n").find("whole number of particles"),
            std::string::npos);
  EXPECT_NE(error("edges = 0 1\nrho = 1 2\np = 1\nparticles = 5\n").find("expected 1 values"),
            std::string::npos);
  EXPECT_NE(error("edges = 1 0\nrho = 1\np = 1\nparticles = 5\n").find("strictly increasing"),
            std::string::npos);
}

}  // namespace
}  // namespace cspm
