// Tests of the equation-of-state plugins (plugins/eos): the ideal gas p = (gamma-1) rho u
// (METHOD.md Eq. 5), c = sqrt(gamma p / rho) (Eq. 30), its inverse and the gamma parameter.
#include <gtest/gtest.h>

#include <cmath>
#include <cspm/deck.hpp>
#include <cspm/eos.hpp>
#include <sstream>
#include <string>

#include "support.hpp"

namespace {

using cspm::EquationOfState;

template <int Dim>
void check_round_trips(double gamma) {
  std::ostringstream line;
  line.precision(17);
  line << "gamma = " << gamma;
  SCOPED_TRACE(std::to_string(Dim) + "D, " + line.str());
  const auto eos = cspm::test::make<EquationOfState, Dim>("ideal_gas", line.str());
  ASSERT_TRUE(eos->ideal_gamma().has_value());
  EXPECT_DOUBLE_EQ(*eos->ideal_gamma(), gamma);
  for (double rho : {1e-3, 0.25, 1.0, 7.5, 1e3}) {
    for (double p : {1e-4, 0.1795, 1.0, 42.0, 1e5}) {
      const double u = eos->internal_energy(rho, p);
      EXPECT_NEAR(u, p / ((gamma - 1.0) * rho), 1e-14 * u);
      EXPECT_NEAR(eos->pressure(rho, u), p, 1e-14 * p) << "rho " << rho << " p " << p;
      EXPECT_NEAR(eos->internal_energy(rho, eos->pressure(rho, u)), u, 1e-14 * u);
      const double c = std::sqrt(gamma * p / rho);
      EXPECT_NEAR(eos->sound_speed(rho, u), c, 1e-14 * c) << "rho " << rho << " p " << p;
    }
  }
}

TEST(EosIdealGas, RoundTripsAndSoundSpeed) {
  check_round_trips<1>(1.4);
  check_round_trips<2>(1.4);
  check_round_trips<3>(1.4);
  check_round_trips<1>(5.0 / 3.0);
  check_round_trips<2>(1.1);
}

// The paper's tube states (METHOD.md section 7): rho = 1, u = 2.5 gives p = 1 and rho = 0.25,
// u = 1.795 gives p = 0.1795 with gamma = 1.4.
TEST(EosIdealGas, PaperStatesWithDefaultGamma) {
  const auto eos = cspm::test::make<EquationOfState, 1>("ideal_gas");
  EXPECT_DOUBLE_EQ(*eos->ideal_gamma(), 1.4);
  EXPECT_NEAR(eos->pressure(1.0, 2.5), 1.0, 1e-15);
  EXPECT_NEAR(eos->pressure(0.25, 1.795), 0.1795, 1e-15);
  EXPECT_NEAR(eos->sound_speed(1.0, 2.5), std::sqrt(1.4), 1e-15);
  EXPECT_NEAR(eos->sound_speed(0.25, 1.795), std::sqrt(1.4 * 0.1795 / 0.25), 1e-15);
  EXPECT_NEAR(eos->internal_energy(0.25, 0.1795), 1.795, 1e-14);
}

TEST(EosIdealGas, UpdateMatchesPointwise) {
  const auto eos = cspm::test::make<EquationOfState, 2>("ideal_gas", "gamma = 1.3");
  cspm::Particles<2> ps;
  ps.resize(50);
  for (cspm::Index i = 0; i < 50; ++i) {
    ps.rho[i] = 0.1 + 0.05 * double(i);
    ps.u[i] = 3.0 - 0.04 * double(i);
    ps.p[i] = ps.c[i] = -1.0;  // sentinels
  }
  eos->update(ps, 10, 40);
  for (cspm::Index i = 0; i < 50; ++i) {
    if (i < 10 || i >= 40) {
      EXPECT_EQ(ps.p[i], -1.0) << i;  // outside [begin, end): untouched
      EXPECT_EQ(ps.c[i], -1.0) << i;
    } else {
      EXPECT_DOUBLE_EQ(ps.p[i], eos->pressure(ps.rho[i], ps.u[i])) << i;
      EXPECT_DOUBLE_EQ(ps.c[i], eos->sound_speed(ps.rho[i], ps.u[i])) << i;
      EXPECT_NEAR(ps.c[i], std::sqrt(1.3 * ps.p[i] / ps.rho[i]), 1e-14) << i;
    }
  }
}

/// The message of the InputError raised for `text` in section [eos], or "" if none.
std::string deck_error(const std::string& text) {
  cspm::test::load_plugins();
  const auto& entry = cspm::Registry::instance().lookup("eos", "ideal_gas", 1, "test");
  const auto deck = cspm::Deck::from_ini_text("[eos]\ntype = ideal_gas\n" + text, "tube.ini");
  try {
    deck.params("eos", entry.params, {"type"});
  } catch (const cspm::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(EosIdealGas, GammaValidation) {
  cspm::test::load_plugins();
  const auto& entry = cspm::Registry::instance().lookup("eos", "ideal_gas", 2, "test");
  const auto* spec = entry.params.find("gamma");
  ASSERT_NE(spec, nullptr);
  EXPECT_FALSE(spec->required());
  EXPECT_EQ(spec->expected(), "a real number > 1");

  for (const char* bad : {"gamma = 1", "gamma = 0.9", "gamma = -2"}) {
    const std::string msg = deck_error(std::string(bad) + "\n");
    SCOPED_TRACE(bad);
    ASSERT_FALSE(msg.empty()) << "accepted";
    EXPECT_NE(msg.find("tube.ini:3"), std::string::npos) << msg;  // file and line
    EXPECT_NE(msg.find("[eos] gamma"), std::string::npos) << msg;
    EXPECT_NE(msg.find("out of range"), std::string::npos) << msg;
    EXPECT_NE(msg.find("a real number > 1"), std::string::npos) << msg;
  }
  const std::string not_a_number = deck_error("gamma = fast\n");
  EXPECT_NE(not_a_number.find("'fast' is not a finite real number"), std::string::npos)
      << not_a_number;
  const std::string typo = deck_error("gama = 1.4\n");
  EXPECT_NE(typo.find("unknown key 'gama'"), std::string::npos) << typo;
  EXPECT_NE(typo.find("Did you mean 'gamma'?"), std::string::npos) << typo;

  EXPECT_EQ(deck_error("gamma = 1.0000001\n"), "");
  EXPECT_EQ(deck_error(""), "");
}

}  // namespace
