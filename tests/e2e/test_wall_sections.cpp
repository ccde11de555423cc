// End to end on [wall.NAME] sections: errors that name the file, line and valid walls; a
// treatment acts only on the walls that name it; new walls; mirror ghosts off per wall.
#include <gtest/gtest.h>

#include <boost/property_tree/json_parser.hpp>
#include <cspm/deck.hpp>
#include <cspm/errors.hpp>
#include <cspm/simulation.hpp>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support.hpp"

namespace cspm {
namespace {

namespace pt = boost::property_tree;

/// The fixed-wall tube (shock_tube_1d_fixed_wall.ini) closed at both ends (walls left and
/// right), 200 particles, to t = 0.3 s: the shock has reached the right wall by then.
std::string tube(const std::string& extra) {
  return "[simulation]\ndimension = 1\nt_end = 0.3\ndt = 0.001\nmirror_ghosts = on\n"
         "[scene]\ntype = shock_tube\nedges = -0.6 0 0.6\nrho = 1 0.25\np = 1 0.1795\n"
         "particles = 160 40\nequal_mass = true\ncentred = true\nends = closed\n"
         "[integrator]\ntype = ssp_rk3\n"
         "[stabilizers]\nlist = initial_smoothing artificial_viscosity\n"
         "[boundaries]\nlist = modified_equations\n"
         "[boundary.modified_equations]\nzero_normal_velocity = true\n"
         "[output]\nframes = false\n" +
         extra;
}

std::string error_of(const std::string& text) {
  const Deck deck = Deck::from_ini_text(text, "walls.ini");
  try {
    check_deck(deck);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return "";
}

/// final.csv of a run of `text` (into test::scratch_dir(name), its path into *dir if given) as
/// rows of numbers.
std::vector<std::vector<double>> final_rows(const std::string& text, const std::string& name,
                                            std::string* out_dir = nullptr) {
  const std::string dir = test::scratch_dir(name);
  if (out_dir) *out_dir = dir;
  RunOptions o;
  o.output_dir = dir;
  o.progress = false;
  o.threads = 1;
  const RunResult r = run_deck(Deck::from_ini_text(text, dir + "/deck.ini"), o);
  EXPECT_EQ(r.status, "completed") << r.message;
  return test::csv_rows(dir + "/final.csv");
}

TEST(WallSections, UnknownWallNamesTheFileLineWallsAndTheClosest) {
  const std::string e = error_of(tube("[wall.rigth]\ntreatments = none\n"));
  EXPECT_NE(e.find("walls.ini:"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown wall 'rigth'"), std::string::npos) << e;
  EXPECT_NE(e.find("(left right)"), std::string::npos) << e;
  EXPECT_NE(e.find("Did you mean 'right'?"), std::string::npos) << e;
}

TEST(WallSections, BadValuesAreErrorsNamingTheKey) {
  std::string e = error_of(tube("[wall.left]\ntreatments = modified_equation\n"));
  EXPECT_NE(e.find("treatments"), std::string::npos) << e;
  EXPECT_NE(e.find("Did you mean 'modified_equations'?"), std::string::npos) << e;
  e = error_of(tube("[wall.left]\nnormal = 0\n"));
  EXPECT_NE(e.find("nonzero"), std::string::npos) << e;
  e = error_of(tube("[wall.left]\nstart = soon\n"));
  EXPECT_NE(e.find("'soon' is not a time >= 0, 'shock' or 'never"), std::string::npos) << e;
  e = error_of(tube("[wall.left]\nspeed = 1\n"));  // not a key of a wall section
  EXPECT_NE(e.find("speed"), std::string::npos) << e;
  e = error_of(tube("[wall.extra]\npoint = 0.3\n"));  // a new wall without a normal
  EXPECT_NE(e.find("a new wall gives point and normal"), std::string::npos) << e;
  e = error_of(tube("[wall.left]\npoint = 0.3 1\n"));
  EXPECT_NE(e.find("expected 1 numbers"), std::string::npos) << e;
}

TEST(WallSections, CheckListsEveryWallWithItsTreatments) {
  const std::string text = tube(
      "[wall.right]\ntreatments = none\nstart = 0.1\nvelocity = 0.5\n"
      "[wall.stop]\npoint = 0.5\nnormal = -1\ntwo_sided = true\n");
  const std::string out = check_deck(Deck::from_ini_text(text, "walls.ini"));
  EXPECT_NE(
      out.find(
          "wall left: point (-0.6), normal (1), infinite, one-sided; constant: at rest; mirror "
          "ghosts on; probed; treatments modified_equations"),
      std::string::npos)
      << out;
  EXPECT_NE(
      out.find(
          "wall right: point (0.6), normal (-1), infinite, one-sided; constant: moves at (0.5) "
          "m/s from t = 0.1 s; mirror ghosts on; probed; treatments none"),
      std::string::npos)
      << out;
  EXPECT_NE(out.find("wall stop: point (0.5), normal (-1), infinite, two-sided"), std::string::npos)
      << out;
}

// A one-sided wall with gas behind it is an error of the deck, found by cspm check (before, the
// run's first check found it as a particle that "went through" the wall).
TEST(WallSections, GasBehindAOneSidedWallIsAnError) {
  const std::string text = tube("[wall.stop]\npoint = 0.5\nnormal = -1\n");
  try {
    (void)check_deck(Deck::from_ini_text(text, "walls.ini"));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("walls.ini:"), std::string::npos) << msg;
    EXPECT_NE(msg.find("[wall.stop]: "), std::string::npos) << msg;
    EXPECT_NE(msg.find("particles start behind wall 'stop'"), std::string::npos) << msg;
  }
}

TEST(WallSections, ATreatmentActsOnlyOnTheWallsThatNameIt) {
  // The treatment's count of replaced gradients: the left wall alone sees fewer than both walls
  // (the shock reaches the right wall by t = 0.3 s, the rarefaction the left), none sees none.
  const auto replaced = [](const std::string& extra, const std::string& name) {
    std::string dir;
    final_rows(tube(extra), name, &dir);
    pt::ptree t;
    pt::read_json(dir + "/summary.json", t);
    return t.get<double>("statistics.modified_equations_gradients_replaced");
  };
  const double both = replaced("", "walls_both");
  const double left = replaced("[wall.right]\ntreatments = none\n", "walls_left");
  const double none =
      replaced("[wall.right]\ntreatments = none\n[wall.left]\ntreatments = none\n", "walls_none");
  EXPECT_GT(left, 0);
  EXPECT_LT(left, both);
  EXPECT_EQ(none, 0);
}

TEST(WallSections, MirrorGhostsOffOnOneWallChangesOnlyWhatItReaches) {
  // No ghosts behind the right wall: the state next to it changes; with the default the runs
  // are the same bit for bit (a [wall.NAME] that changes nothing changes no result).
  const auto on = final_rows(tube(""), "ghosts_on");
  const auto same = final_rows(tube("[wall.right]\nmirror_ghosts = true\n"), "ghosts_same");
  const auto off = final_rows(tube("[wall.right]\nmirror_ghosts = false\n"), "ghosts_off");
  EXPECT_EQ(on, same);
  EXPECT_NE(on, off);
}

TEST(WallSections, ThePerWallDeckRunsWithItsTreatmentsListed) {
  const std::string path = CSPM_SOURCE_DIR "/share/decks/explosion_2d_finite_wall_per_wall.ini";
  const std::string out = check_deck(Deck::load(path));
  EXPECT_NE(out.find("wall plate: point (0.7, 0), normal (-1, 0), half extent 0.2, two-sided; "
                     "fixed; mirror ghosts on; probed; treatments modified_equations"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("wall xlo: point (-1.5, 0), normal (1, 0), infinite, one-sided; fixed; "
                     "mirror ghosts on; treatments zero_normal_velocity"),
            std::string::npos)
      << out;
  // A short run (t = 0.05 s, 50 steps): it completes with both treatments at work.
  const std::string dir = test::scratch_dir("per_wall");
  std::string log;
  const int code = test::run_command(std::string(CSPM_PROGRAM) + " run " + path + " -o " + dir +
                                         " --no-progress -q --set simulation.t_end=0.05 "
                                         "--set output.times=0.05",
                                     &log);
  ASSERT_EQ(code, 0) << log;
  pt::ptree t;
  pt::read_json(dir + "/summary.json", t);
  EXPECT_GT(t.get<double>("statistics.zero_normal_velocity_normal_velocity_corrections"), 0);
  EXPECT_GT(t.get<double>("statistics.modified_equations_gradients_replaced"), 0);
}

}  // namespace
}  // namespace cspm
