// Conformance of every registered postprocessor beside test_conformance.cpp's (valid JSON, the
// declared columns): run alone, it changes neither the run nor the core's part of summary.json.
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <cspm/deck.hpp>
#include <cspm/json.hpp>
#include <cspm/registry.hpp>
#include <cspm/simulation.hpp>
#include <set>

#include "support.hpp"

namespace cspm {
namespace {

/// A standard scene with something for every shipped postprocessor: 1D the tube against a
/// receding wall (an exact Riemann problem, a probed, moving wall), 2D and 3D the explosion
/// against a wall and a free one (a radial reference), coarse and short.
std::vector<std::pair<std::string, std::vector<std::string>>> decks(int dim) {
  if (dim == 1) return {{"shock_tube_1d_moving_wall_0p2.ini", {}}};
  std::vector<std::string> coarse =
      dim == 2 ? std::vector<std::string>{"simulation.t_end=0.1", "scene.spacing=0.1"}
               : std::vector<std::string>{"simulation.dimension=3", "simulation.t_end=0.06",
                                          "scene.spacing=0.15", "scene.half_width=1",
                                          "scene.radius=0.4"};
  std::vector<std::string> wall = coarse;
  wall.push_back("scene.wall_x=0.5");
  return {{"explosion_2d_infinite_wall.ini", wall}, {"explosion_2d_free.ini", coarse}};
}

/// Runs the deck with `[postprocessors] list = list` into a scratch folder; returns the folder.
std::string run(const std::string& file, std::vector<std::string> sets, const std::string& list,
                const std::string& dir_name) {
  sets.push_back("postprocessors.list=" + list);
  sets.push_back("output.frames=false");
  const Deck deck = Deck::load(std::string(CSPM_SOURCE_DIR) + "/share/decks/" + file, sets);
  RunOptions opts;
  opts.output_dir = test::scratch_dir(dir_name);
  opts.progress = false;
  opts.threads = 1;
  const auto level = spdlog::get_level();
  spdlog::set_level(spdlog::level::warn);
  const RunResult res = run_deck(deck, opts);
  spdlog::set_level(level);
  EXPECT_EQ(res.status, "completed") << res.message;
  return opts.output_dir;
}

/// Every member of `core` is in `with`, the same; objects may have gained members.
void expect_extends(const Json& core, const Json& with, const std::string& path) {
  if (!core.is_object() || !with.is_object()) {
    EXPECT_EQ(core.dump(), with.dump()) << path;
    return;
  }
  for (const auto& [key, value] : core.items()) {
    // Of the run, not its results: times, and the deck (its postprocessors list differs).
    if (key == "wall_seconds" || key == "phase_seconds" || key == "deck_values" || key == "run")
      continue;
    const Json* w = with.find(key);
    if (!w) {
      ADD_FAILURE() << path + key << " is gone";
      continue;
    }
    expect_extends(value, *w, path + key + ".");
  }
}

class PostprocessorAlone : public testing::TestWithParam<test::Case> {};

// Alone, against the same deck with none: the same final.csv (observing changes nothing), the
// core's summary.json members unchanged (it only adds or extends), and its summary.json in the
// core's layout (the text is what its parsed value writes).
TEST_P(PostprocessorAlone, OnlyAddsToTheSummary) {
  const test::Case& c = GetParam();
  int k = 0;
  for (const auto& [file, sets] : decks(c.dim)) {
    SCOPED_TRACE(file);
    const std::string none = run(file, sets, "none", "none" + std::to_string(k));
    const std::string with = run(file, sets, c.name, "with" + std::to_string(k++));
    EXPECT_EQ(test::read_text(none + "/final.csv"), test::read_text(with + "/final.csv"));
    const std::string text = test::read_text(with + "/summary.json");
    const Json summary = Json::parse(text);
    EXPECT_EQ(summary.dump(), text);
    expect_extends(Json::parse(test::read_text(none + "/summary.json")), summary, "");
  }
}

INSTANTIATE_TEST_SUITE_P(Conformance, PostprocessorAlone,
                         testing::ValuesIn(test::cases("postprocessor")), test::case_name);

// A study has one column of each name: two postprocessors may not declare the same one.
TEST(PostprocessorColumns, AreUniqueAcrossPostprocessors) {
  test::load_plugins();
  std::set<std::string> seen;
  for (const std::string& name : Registry::instance().names("postprocessor"))
    for (const StudyColumn& col : Registry::instance().find("postprocessor", name)->study_columns)
      EXPECT_TRUE(seen.insert(col.name).second) << name << " declares '" << col.name << "' again";
}

}  // namespace
}  // namespace cspm
