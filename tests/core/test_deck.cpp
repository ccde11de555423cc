// Deck reader and error messages: INI and XML give the same tree, --set overrides, and every
// mistake (typo, unknown plugin, missing key, non-number, out of range) is named precisely.
#include <gtest/gtest.h>

#include <cspm/deck.hpp>
#include <cspm/errors.hpp>
#include <cspm/simulation.hpp>
#include <fstream>

#include "support.hpp"

namespace cspm {
namespace {

const std::string kDeck = std::string(CSPM_SOURCE_DIR) + "/share/decks/shock_tube_1d";

/// The InputError message of f(), or "" if it did not throw one.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string check_error(const std::string& deck, const std::vector<std::string>& sets) {
  return error_of([&] { check_deck(Deck::load(deck, sets)); });
}

TEST(Deck, IniAndXmlGiveTheSameTree) {
  const Deck ini = Deck::load(kDeck + ".ini"), xml = Deck::load(kDeck + ".xml");
  EXPECT_EQ(ini.flat(), xml.flat());
  EXPECT_EQ(ini.raw("stabilizer.artificial_viscosity", "alpha"), "1");
  EXPECT_EQ(ini.raw("verify", "window"), "-0.35 0.35");  // inline comment stripped
}

TEST(Deck, BothShippedDecksAreValid) {
  EXPECT_EQ(check_error(kDeck + ".ini", {}), "");
  EXPECT_EQ(check_error(kDeck + ".xml", {}), "");
}

TEST(Deck, SetOverridesAndCreatesSections) {
  const Deck d = Deck::from_ini_text("[a]\nx = 1\n", "t.ini", {"a.x=2", "b.c.y = 3"});
  EXPECT_EQ(d.raw("a", "x"), "2");
  EXPECT_EQ(d.raw("b.c", "y"), "3");
  EXPECT_NE(d.where("a", "x").find("--set a.x=2"), std::string::npos);
  EXPECT_NE(error_of([] {
              Deck::from_ini_text("[a]\n", "t.ini", {"novalue"});
            }).find("expected section.key=value"),
            std::string::npos);
}

TEST(Deck, MisspelledKeyNamesFileLineAndClosestKey) {
  const std::string msg = error_of([] {
    ParamList p;
    p.real("alpha", 1.0, "a").min(0);
    p.real("beta", 1.0, "b");
    Deck::from_ini_text("[av]\n\nalpah = 2\n", "my.ini").params("av", p);
  });
  EXPECT_NE(msg.find("my.ini:3: [av] alpah"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key 'alpah'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("(alpha, beta)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Did you mean 'alpha'?"), std::string::npos) << msg;
}

TEST(Deck, MisspelledPluginKeyInShippedDeck) {
  const std::string msg = check_error(kDeck + ".ini", {"stabilizer.artificial_viscosity.alpah=2"});
  EXPECT_NE(msg.find("unknown key 'alpah'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Did you mean 'alpha'?"), std::string::npos) << msg;
}

TEST(Deck, UnknownPluginNameListsValidNames) {
  const std::string msg = check_error(kDeck + ".ini", {"kernel.type=cubic_splin"});
  EXPECT_NE(msg.find("unknown kernel 'cubic_splin'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Valid kernel names are: (cubic_spline, wendland_c2"), std::string::npos)
      << msg;
  EXPECT_NE(msg.find("Did you mean 'cubic_spline'?"), std::string::npos) << msg;
  const std::string st = check_error(kDeck + ".ini", {"stabilizers.list=artificial_viscosty"});
  EXPECT_NE(st.find("[stabilizers] list"), std::string::npos) << st;
  EXPECT_NE(st.find("Did you mean 'artificial_viscosity'?"), std::string::npos) << st;
}

TEST(Deck, UnknownPluginNameInXmlHasLine) {
  const std::string dir = test::scratch_dir("deck_xml_line");
  std::ofstream(dir + "/bad.xml") << "<cspm>\n<simulation>\n<dimension>1</dimension>\n"
                                     "<t_end>0.1</t_end>\n<dt>0.001</dt>\n</simulation>\n"
                                     "<scene>\n  <type>shock_tub</type>\n</scene>\n</cspm>\n";
  const std::string x = check_error(dir + "/bad.xml", {});
  EXPECT_NE(x.find("bad.xml:8: [scene] type: unknown scene 'shock_tub'"), std::string::npos) << x;
  EXPECT_NE(x.find("Did you mean 'shock_tube'?"), std::string::npos) << x;
}

TEST(Deck, MissingRequiredKey) {
  const std::string dir = test::scratch_dir("deck_missing");
  std::ofstream(dir + "/m.ini") << "[simulation]\ndimension = 1\nt_end = 0.1\ndt = 0.001\n"
                                   "[scene]\ntype = shock_tube\nrho = 1 0.25\np = 1 0.1\n"
                                   "particles = 10 10\n";
  const std::string msg = check_error(dir + "/m.ini", {});
  EXPECT_NE(msg.find("m.ini: [scene]: missing required key 'edges'"), std::string::npos) << msg;
  const std::string t = check_error(dir + "/m.ini", {"simulation.t_end="});
  EXPECT_NE(t.find("[simulation]: missing required key 't_end'"), std::string::npos) << t;
}

TEST(Deck, NonNumericAndOutOfRangeValues) {
  const std::string msg = check_error(kDeck + ".ini", {"eos.gamma=abc"});
  EXPECT_NE(msg.find("[eos] gamma"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'abc' is not a finite real number"), std::string::npos) << msg;
  const std::string r = check_error(kDeck + ".ini", {"simulation.dimension=4"});
  EXPECT_NE(r.find("[simulation] dimension"), std::string::npos) << r;
  EXPECT_NE(r.find("4 is out of range; expected an integer in [1, 3]"), std::string::npos) << r;
  const std::string b = check_error(kDeck + ".ini", {"scene.equal_mass=maybe"});
  EXPECT_NE(b.find("'maybe' is not a boolean; expected true or false"), std::string::npos) << b;
}

TEST(Deck, UnknownSectionSuggestsClosest) {
  const std::string msg = check_error(kDeck + ".ini", {"simulaton.dt=1"});
  EXPECT_NE(msg.find("unknown section [simulaton]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Did you mean [simulation]?"), std::string::npos) << msg;
  const std::string s = check_error(kDeck + ".ini", {"stabilizer.velocity_smothing.h=1"});
  EXPECT_NE(s.find("unknown section [stabilizer.velocity_smothing]"), std::string::npos) << s;
}

TEST(Deck, IniSyntaxErrors) {
  EXPECT_NE(
      error_of([] { Deck::from_ini_text("x = 1\n", "s.ini"); }).find("s.ini:1: key 'x' before"),
      std::string::npos);
  EXPECT_NE(error_of([] {
              Deck::from_ini_text("[a]\nx = 1\nx = 2\n", "s.ini");
            }).find("s.ini:3: [a] x is set twice (first on line 2)"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              Deck::from_ini_text("[a]\njunk\n", "s.ini");
            }).find("s.ini:2: expected 'key = value'"),
            std::string::npos);
  EXPECT_NE(error_of([] { Deck::load("/nonexistent/deck.ini"); }).find("cannot open the deck"),
            std::string::npos);
  EXPECT_NE(error_of([] { Deck::load(kDeck + ".ini.bak"); }).find("cannot open"),
            std::string::npos);
}

TEST(Deck, DeckNamedPluginLibraries) {
  const std::string missing = check_error(kDeck + ".ini", {"plugins.libraries=nowhere/cspm_x.so"});
  EXPECT_NE(missing.find("[plugins]"), std::string::npos) << missing;
  EXPECT_NE(missing.find("nowhere/cspm_x.so' not found"), std::string::npos) << missing;
  EXPECT_NE(missing.find("Folders searched for plugins"), std::string::npos) << missing;
  const std::string abi = check_error(
      kDeck + ".ini", {"plugins.libraries=" CSPM_FIXTURE_DIR "/cspm_fixture_bad_abi.so"});
  EXPECT_NE(abi.find("plugin ABI version 999"), std::string::npos) << abi;
  const std::string dir = check_error(kDeck + ".ini", {"plugins.paths=/nonexistent"});
  EXPECT_NE(dir.find("plugin folder '/nonexistent' does not exist"), std::string::npos) << dir;
}

TEST(Deck, ClosestMatch) {
  EXPECT_EQ(closest_match("cubic_splin", {"cubic_spline", "wendland_c2"}), "cubic_spline");
  EXPECT_EQ(closest_match("zzzz", {"cubic_spline", "wendland_c2"}), "");
}

}  // namespace
}  // namespace cspm
