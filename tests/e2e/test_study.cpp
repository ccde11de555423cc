// `cspm study`: a tiny study (four short tube cases) runs, writes study.csv with its columns,
// reruns from its cache, resumes after a case is deleted, and rejects bad study files clearly.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "support.hpp"

namespace cspm {
namespace {

namespace fs = std::filesystem;

const std::string kDeck = std::string(CSPM_SOURCE_DIR) + "/share/decks/shock_tube_1d.ini";

/// Two methods x two resolutions of the tube to t = 0.03 s (the no-stabilizer run goes unstable
/// before 0.03 s at 400 particles, a row like any other).
std::string tiny_study(const std::string& extra = "") {
  return "[study]\ndeck = " + kDeck +
         "\nset = simulation.t_end=0.03 | output.times=\naxes = method n\n" + extra +
         "\n[axis.method]\ncspm-av = stabilizers.list=initial_smoothing artificial_viscosity\n"
         "none = stabilizers.list=none | integrator.type=euler\n"
         "\n[axis.n]\n200 = scene.particles=160 40\n400 = scene.particles=320 80\n";
}

std::string write_study(const std::string& dir, const std::string& text) {
  const std::string path = dir + "/tiny.ini";
  std::ofstream(path) << text;
  return path;
}

int study(const std::string& args, std::string* out) {
  return test::run_command(std::string(CSPM_PROGRAM) + " study " + args + " --no-charts", out);
}

std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(test::read_text(path));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream l(line);
    for (std::string c; std::getline(l, c, ',');) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

/// study.csv without its wall_seconds column (the only one that may differ on a rerun).
std::string without_timings(const std::vector<std::vector<std::string>>& rows) {
  const auto& h = rows.at(0);
  const auto col = std::find(h.begin(), h.end(), "wall_seconds") - h.begin();
  std::string s;
  for (const auto& r : rows)
    for (std::size_t c = 0; c < r.size(); ++c)
      if (long(c) != col) s += r[c] + (c + 1 < r.size() ? "," : "\n");
  return s;
}

TEST(Study, RunsCachesAndResumes) {
  const std::string dir = test::scratch_dir("study_tiny");
  const std::string spec = write_study(dir, tiny_study());
  const std::string out_dir = dir + "/out";
  std::string out;
  ASSERT_EQ(study(spec + " -o " + out_dir + " --jobs 2", &out), 0) << out;
  EXPECT_EQ(count(out, "] ran "), 4u) << out;
  const auto rows = read_csv(out_dir + "/study.csv");
  ASSERT_EQ(rows.size(), 5u);
  const auto& h = rows[0];
  for (const char* col :
       {"case", "method", "n", "status", "unstable_time", "unstable_check", "wall_seconds", "steps",
        "particles", "l1_rho", "l1_v", "l1_p", "l1_u", "p2_p1", "p2_p1_exact"})
    EXPECT_NE(std::find(h.begin(), h.end(), col), h.end()) << col;
  ASSERT_EQ(h[1], "method");
  ASSERT_EQ(h[2], "n");
  const auto at = [&](const std::string& c) {
    return std::find(h.begin(), h.end(), c) - h.begin();
  };
  // Case order, not completion order: the first axis outermost.
  EXPECT_EQ(rows[1][1] + rows[1][2] + rows[2][2] + rows[3][1], "cspm-av200400none");
  for (int r : {1, 2}) {
    EXPECT_EQ(rows[r][at("status")], "completed");
    EXPECT_GT(std::stod(rows[r][at("l1_rho")]), 0);
    EXPECT_EQ(rows[r][at("p2_p1")], "");  // no wall: empty cell
  }
  EXPECT_EQ(rows[4][at("status")], "unstable");
  EXPECT_EQ(rows[4][at("exit_code")], "3");
  const std::string check = rows[4][at("unstable_check")];
  EXPECT_TRUE(check == "speed" || check == "p" || check == "rho" || check == "nan") << check;
  EXPECT_GT(std::stod(rows[4][at("unstable_time")]), 0.0);
  EXPECT_LT(std::stod(rows[4][at("unstable_time")]), 0.03);
  EXPECT_EQ(rows[2][at("particles")], "400");

  // Rerun: every case cached, nothing runs, the same CSV.
  const fs::path kept = fs::path(out_dir) / "cases" / rows[1][0] / "summary.json";
  const auto mtime = fs::last_write_time(kept);
  ASSERT_EQ(study(spec + " -o " + out_dir, &out), 0) << out;
  EXPECT_EQ(count(out, "] ran "), 0u) << out;
  EXPECT_NE(out.find("4 cached, 0 to run"), std::string::npos) << out;
  EXPECT_EQ(fs::last_write_time(kept), mtime);
  EXPECT_EQ(read_csv(out_dir + "/study.csv"), rows);

  // Resume: only the deleted case runs again; the numbers are the same.
  fs::remove_all(fs::path(out_dir) / "cases" / rows[3][0]);
  ASSERT_EQ(study(spec + " -o " + out_dir + " --dry-run", &out), 0) << out;
  EXPECT_NE(out.find(rows[3][0] + "  run     method=none n=200"), std::string::npos) << out;
  ASSERT_EQ(study(spec + " -o " + out_dir, &out), 0) << out;
  EXPECT_EQ(count(out, "] ran "), 1u) << out;
  EXPECT_NE(out.find("ran " + rows[3][0] + " method=none n=200"), std::string::npos) << out;
  EXPECT_EQ(without_timings(read_csv(out_dir + "/study.csv")), without_timings(rows));

  // A changed parameter is a new case (a new hash), the others stay cached.
  const std::string changed =
      write_study(dir, tiny_study("exclude = method=none") + "800 = scene.particles=640 160\n");
  ASSERT_EQ(study(changed + " -o " + out_dir + " --dry-run", &out), 0) << out;
  EXPECT_NE(out.find("3 cases, 1 to run, 2 cached"), std::string::npos) << out;
}

TEST(Study, BadStudyFilesAreClearErrors) {
  const std::string dir = test::scratch_dir("study_bad");
  std::string out;
  const auto fails = [&](const std::string& text, const std::string& expected) {
    const std::string spec = write_study(dir, text);
    EXPECT_EQ(study(spec + " -o " + dir + "/out --dry-run", &out), 2) << text;
    EXPECT_NE(out.find(expected), std::string::npos) << out;
  };
  fails(tiny_study("jobs = 2"), "tiny.ini:5: [study] jobs: unknown key of [study] 'jobs'");
  fails(tiny_study("exclude = methd=none"), "Did you mean 'method'?");
  fails(tiny_study("exclude = method=nne"),
        "unknown value of axis method 'nne'. Valid choices: (cspm-av, none)");
  fails(tiny_study() + "[charts]\nkinds = paretto\n", "Did you mean 'pareto'?");
  // The error columns are the postprocessors' study columns, from the registry.
  fails(tiny_study() + "[charts]\nerror = l1_rh\n", "Did you mean 'l1_rho'?");
  EXPECT_NE(out.find("shock_radius_error"), std::string::npos) << out;
  fails("[study]\ndeck = nowhere.ini\n", "deck 'nowhere.ini' not found");
  fails(tiny_study() + "[axis.extra]\nx = a.b=c\n", "axis 'extra' is not in [study] axes");
  fails(tiny_study() + "[output]\n", "tiny.ini:13: [output]: unknown section [output]");
  fails(tiny_study("exclude = method=none n=200") + "bad = scene.particles\n",
        "'scene.particles': expected section.key=value");
  fails(tiny_study() + "600 = kernel.type=cubic_splin\n", "case method=cspm-av n=600: --set");
  EXPECT_NE(out.find("Did you mean 'cubic_spline'?"), std::string::npos) << out;
  fails(tiny_study() + "dup = scene.particles=160 40\n", "run the same deck");
}

}  // namespace
}  // namespace cspm
