// The postprocessor family in decks: an unknown name in [postprocessors] list is an error naming
// the file, the key, the valid names and the closest one; an explicit list gets only its outputs;
// exact_riemann's exact.csv is the exact solution, written only with a valid comparison.
#include <gtest/gtest.h>

#include <algorithm>
#include <boost/property_tree/json_parser.hpp>
#include <cspm/deck.hpp>
#include <cspm/errors.hpp>
#include <cspm/exact/riemann.hpp>
#include <cspm/json.hpp>
#include <cspm/postprocessor.hpp>
#include <cspm/registry.hpp>
#include <cspm/simulation.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support.hpp"

namespace cspm {
namespace {

namespace fs = std::filesystem;
namespace pt = boost::property_tree;

const std::string kDecks = std::string(CSPM_SOURCE_DIR) + "/share/decks/";

/// A copy of shipped deck `deck` in a scratch folder with `extra` appended; returns its path.
std::string deck_with(const std::string& deck, const std::string& extra, const std::string& dir) {
  const std::string path = dir + "/" + deck;
  std::ofstream(path) << test::read_text(kDecks + deck) << "\n" << extra;
  return path;
}

std::string check_error(const std::string& path) {
  try {
    check_deck(Deck::load(path));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/// Runs `path` into dir/out and returns its summary.json.
pt::ptree run(const std::string& path, const std::string& dir) {
  std::string out;
  const int code = test::run_command(std::string(CSPM_PROGRAM) + " run " + path + " -o " + dir +
                                         "/out --no-progress -q --set output.frames=false",
                                     &out);
  EXPECT_EQ(code, 0) << out;
  pt::ptree t;
  pt::read_json(dir + "/out/summary.json", t);
  return t;
}

TEST(Postprocessors, UnknownNameNamesFileKeyValidNamesAndClosest) {
  test::load_plugins();
  const std::string dir = test::scratch_dir("unknown");
  const std::string path = deck_with("shock_tube_1d_fixed_wall.ini",
                                     "[postprocessors]\nlist = exact_riemann wall_presure\n", dir);
  const std::string msg = check_error(path);
  const std::string text = test::read_text(path);
  const int lines = int(std::count(text.begin(), text.end(), '\n'));  // the list: the last line
  EXPECT_NE(msg.find(path + ":" + std::to_string(lines) + ": [postprocessors] list"),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("unknown postprocessor 'wall_presure'"), std::string::npos) << msg;
  std::string valid;
  for (const auto& n : Registry::instance().names("postprocessor"))
    valid += (valid.empty() ? "" : ", ") + n;
  EXPECT_NE(msg.find("Valid postprocessor names are: (" + valid + ")"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Did you mean 'wall_pressure'?"), std::string::npos) << msg;
}

TEST(Postprocessors, ANameListedTwiceIsAnError) {
  test::load_plugins();
  const std::string dir = test::scratch_dir("twice");
  const std::string path =
      deck_with("shock_tube_1d_fixed_wall.ini",
                "[postprocessors]\nlist = wall_work exact_riemann wall_work\n", dir);
  const std::string msg = check_error(path);
  EXPECT_NE(msg.find("[postprocessors] list"), std::string::npos) << msg;
  EXPECT_NE(msg.find("postprocessor 'wall_work' is listed twice"), std::string::npos) << msg;
}

TEST(Postprocessors, ParametersAreCheckedInTheirOwnSection) {
  const std::string dir = test::scratch_dir("params");
  const std::string msg = check_error(
      deck_with("shock_tube_1d_fixed_wall.ini", "[postprocessor.wall_pressure]\nfoo = 1\n", dir));
  EXPECT_NE(msg.find("[postprocessor.wall_pressure] foo: unknown key 'foo'"), std::string::npos)
      << msg;
  const std::string typo =
      check_error(deck_with("shock_tube_1d_fixed_wall.ini", "[postprocessor.wall_presure]\n", dir));
  EXPECT_NE(typo.find("unknown section [postprocessor.wall_presure]"), std::string::npos) << typo;
}

// The tube with a fixed wall runs the scene's default list: the reflection probe, the wall
// pressure probe and the exact comparison. Named explicitly, only the named ones write.
TEST(Postprocessors, AnExplicitListGetsOnlyItsOutputs) {
  const std::string deck = "shock_tube_1d_fixed_wall.ini";
  {
    const std::string dir = test::scratch_dir("default");
    const pt::ptree s = run(kDecks + deck, dir);
    EXPECT_TRUE(s.get_child_optional("reflection_probe"));
    EXPECT_TRUE(s.get_child_optional("wall_pressure_probe"));
    EXPECT_TRUE(s.get_child_optional("exact_riemann"));
    EXPECT_TRUE(fs::exists(dir + "/out/wall_pressure.csv"));
  }
  {
    const std::string dir = test::scratch_dir("wall_pressure");
    const pt::ptree s = run(deck_with(deck, "[postprocessors]\nlist = wall_pressure\n", dir), dir);
    EXPECT_FALSE(s.get_child_optional("reflection_probe"));
    EXPECT_TRUE(s.get_child_optional("wall_pressure_probe"));
    EXPECT_FALSE(s.get_child_optional("exact_riemann"));
    EXPECT_TRUE(fs::exists(dir + "/out/wall_pressure.csv"));
  }
  {
    const std::string dir = test::scratch_dir("exact_riemann");
    const pt::ptree s = run(deck_with(deck, "[postprocessors]\nlist = exact_riemann\n", dir), dir);
    EXPECT_FALSE(s.get_child_optional("reflection_probe"));
    EXPECT_FALSE(s.get_child_optional("wall_pressure_probe"));
    EXPECT_TRUE(s.get_child_optional("exact_riemann"));
    EXPECT_FALSE(fs::exists(dir + "/out/wall_pressure.csv"));
  }
  for (const char* none : {"list = none\n", "list =\n"}) {
    const std::string dir = test::scratch_dir("none");
    const pt::ptree s = run(deck_with(deck, std::string("[postprocessors]\n") + none, dir), dir);
    for (const char* part : {"reflection_probe", "wall_pressure_probe", "exact_riemann"})
      EXPECT_FALSE(s.get_child_optional(part)) << none << part;
    EXPECT_FALSE(fs::exists(dir + "/out/wall_pressure.csv")) << none;
    EXPECT_TRUE(fs::exists(dir + "/out/final.csv")) << none;
  }
}

// The wall work extends the core's conservation.energy, and only when it runs.
TEST(Postprocessors, WallWorkExtendsTheEnergyBalance) {
  const std::string deck = "shock_tube_1d_moving_wall_0p2.ini";
  const std::string dir = test::scratch_dir("wall_work");
  const pt::ptree with = run(kDecks + deck, dir);
  EXPECT_TRUE(with.get_child_optional("conservation.energy.wall_work"));
  EXPECT_TRUE(with.get_child_optional("conservation.energy.relative_drift_net_of_wall_work"));
  const pt::ptree without =
      run(deck_with(deck, "[postprocessors]\nlist = wall_pressure\n", dir), dir);
  EXPECT_FALSE(without.get_child_optional("conservation.energy.wall_work"));
  EXPECT_TRUE(without.get_child_optional("conservation.energy.relative_drift"));
}

// exact.csv (for share/scripts/plot_run.py): x,rho,v,p,u of the exact Riemann solution at t_final
// on 2001 points across the tube, written when the comparison in summary.json is valid and not
// otherwise (so that a plot can trust summary.json about it).
TEST(Postprocessors, ExactRiemannWritesTheExactSolution) {
  const std::string dir = test::scratch_dir("exact_csv");
  const pt::ptree s = run(kDecks + "shock_tube_1d.ini", dir);  // rho 1 | 0.25, p 1 | 0.1795
  ASSERT_TRUE(s.get<bool>("exact_riemann.valid"));
  const double t = s.get<double>("t_final");
  const exact::RiemannSolver solver({1, 0, 1}, {0.25, 0, 0.1795}, 1.4);
  std::istringstream in(test::read_text(dir + "/out/exact.csv"));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "x,rho,v,p,u");
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
    ASSERT_EQ(row.size(), 5u) << line;
    rows.push_back(row);
  }
  ASSERT_EQ(rows.size(), 2001u);
  EXPECT_LT(rows.front()[0], -0.59);  // the tube's ends, beyond the window -0.35 0.35
  EXPECT_GT(rows.back()[0], 0.59);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto& r = rows[k];
    if (k) {
      EXPECT_GT(r[0], rows[k - 1][0]);
    }
    const exact::GasState e = solver.sample(r[0] / t);  // the diaphragm at x = 0
    EXPECT_DOUBLE_EQ(r[1], e.rho) << r[0];
    EXPECT_DOUBLE_EQ(r[2], e.v) << r[0];
    EXPECT_DOUBLE_EQ(r[3], e.p) << r[0];
    EXPECT_DOUBLE_EQ(r[4], solver.internal_energy(e)) << r[0];
  }
  EXPECT_EQ(rows.front()[1], 1.0);  // undisturbed left and right states
  EXPECT_EQ(rows.back()[1], 0.25);

  // By t = 0.5 the waves have reached the ends: with the automatic window, no comparison and
  // no exact.csv.
  const std::string late = test::scratch_dir("exact_csv_invalid");
  std::string out;
  ASSERT_EQ(test::run_command(std::string(CSPM_PROGRAM) + " run " + kDecks +
                                  "shock_tube_1d.ini -o " + late +
                                  " -q --no-progress --set output.frames=false --set "
                                  "simulation.t_end=0.5 --set verify.window=",
                              &out),
            0)
      << out;
  pt::ptree u;
  pt::read_json(late + "/summary.json", u);
  EXPECT_FALSE(u.get<bool>("exact_riemann.valid"));
  EXPECT_FALSE(fs::exists(late + "/exact.csv"));
}

TEST(ShockRadius, BandsMustBeAscending) {
  const auto make = [](const std::string& bands) {
    test::make<Postprocessor, 2>("shock_radius", "bands = " + bands);
  };
  EXPECT_NO_THROW(make("0.15 0.5 0.9"));
  EXPECT_THROW(make("0.5 0.15"), InputError);
  EXPECT_THROW(make("0.5 0.5"), InputError);
}

// shock_radius's study column takes every ray the run has: x, y and the diagonal in 2D, and z
// too in 3D (a 2D summary has no shock_radius_z, which must not make the cell empty). The last
// output time counts (the first one's error here is 0).
TEST(ShockRadiusColumn, TakesEveryRayOfTheRun) {
  test::load_plugins();
  const auto& columns = Registry::instance().find("postprocessor", "shock_radius")->study_columns;
  const auto column = std::find_if(columns.begin(), columns.end(), [](const StudyColumn& c) {
    return c.name == "shock_radius_error";
  });
  ASSERT_NE(column, columns.end());
  // A summary whose last sample has reference 1 and the rays (x, y, [z,] diagonal) given.
  const auto error = [&](const std::vector<double>& rays) {
    std::string last = R"({"t": 0.2, "shock_radius_reference": 1.0)";
    const char* keys[] = {"x", "y", "z", "diagonal"};
    for (std::size_t k = 0; k < rays.size(); ++k) {
      const char* key = keys[k + 1 == rays.size() ? 3 : k];
      last += std::string(", \"shock_radius_") + key + "\": " + std::to_string(rays[k]);
    }
    const std::string first = R"({"t": 0.1, "shock_radius_reference": 2.0, "shock_radius_x": 2.0})";
    return column->value(
        Json::parse(R"({"radial_probe": {"times": [)" + first + ", " + last + "}]}}"));
  };
  // 1e-12: the rounding of the differences (1.1 - 1 is 0.1 + 9e-17).
  EXPECT_NEAR(error({1.1, 0.95, 1.0}), 0.1, 1e-12);         // 2D
  EXPECT_NEAR(error({1.1, 0.95, 1.25, 1.0}), 0.25, 1e-12);  // 3D: z is the worst
  EXPECT_NEAR(error({1.0, 1.0, 1.0, 0.7}), 0.3, 1e-12);     // 3D: the diagonal
  EXPECT_TRUE(std::isnan(column->value(Json::parse("{}"))));
}

}  // namespace
}  // namespace cspm
